"""Node parameters: declared with descriptors, read-only unless dynamic, kept current.

``Param`` describes one parameter (type by its default, range, description, whether it may change
while the node runs); ``declare_parameters`` declares a node's list and returns its
``LiveParameters``; ``unknown_parameters`` finds the names a node was given but does not declare.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Iterable

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node


@dataclass(frozen=True)
class Param:
    """One declared parameter: name, default (its type fixes the parameter type), description,
    range [low, high] and whether it may change while the node runs.

    A parameter is read-only (``set_parameters`` refuses it, naming it) unless it is ``dynamic``:
    then the node reads it at each use from the dictionary ``declare_parameters`` returned, so a
    new value, checked against the type and range by rclpy, is honoured at once.
    """

    name: str
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    dynamic: bool = False

    @property
    def type_name(self) -> str:
        return {bool: 'bool', int: 'integer', float: 'double', str: 'string'}.get(
            type(self.default), type(self.default).__name__)

    def help_line(self) -> str:
        """``name (type, default, range, read-only or dynamic): description`` for ``--help``."""
        facts = [self.type_name, f'default {self.default!r}']
        if self.low is not None and self.high is not None and not isinstance(self.default, bool):
            facts.append(f'range [{self.low:g}, {self.high:g}]')
        facts.append('dynamic' if self.dynamic else 'read-only')
        return f"  {self.name} ({', '.join(facts)}): {self.description}"

    def descriptor(self) -> ParameterDescriptor:
        desc = ParameterDescriptor(description=self.description, read_only=not self.dynamic)
        if self.low is not None and self.high is not None:
            if isinstance(self.default, bool):
                pass
            elif isinstance(self.default, int):
                desc.integer_range = [IntegerRange(
                    from_value=int(self.low), to_value=int(self.high), step=1)]
            elif isinstance(self.default, float):
                desc.floating_point_range = [FloatingPointRange(
                    from_value=float(self.low), to_value=float(self.high), step=0.0)]
        return desc


class LiveParameters(dict):
    """{name: value} of a node's declared parameters, kept current: a dynamic parameter set
    while the node runs is written here once rclpy has accepted it, and the callbacks given to
    ``on_change`` are told the names that changed (e.g. to drop plans made with old values)."""

    def __init__(self, values=()) -> None:
        super().__init__(values)
        self._listeners: list[Callable[[set[str]], None]] = []

    def on_change(self, callback: Callable[[set[str]], None]) -> None:
        self._listeners.append(callback)

    def changed(self, values: dict[str, Any]) -> None:
        self.update(values)
        for callback in self._listeners:
            callback(set(values))


def declare_parameters(node: Node, params: Iterable[Param]) -> LiveParameters:
    """Declare every parameter with its descriptor and return its ``LiveParameters``.

    An integer given for a double parameter (``contact_friction: 1`` in a params file, or
    ``-p name:=1``) is taken as that double, at start and at run time, instead of failing on the
    type as rclpy does.
    """
    from rclpy.parameter import Parameter
    params = list(params)
    doubles = {p.name for p in params if isinstance(p.default, float)}
    overrides = getattr(node, '_parameter_overrides', {})
    for name in doubles & set(overrides):
        if overrides[name].type_ == Parameter.Type.INTEGER:
            overrides[name] = Parameter(name, Parameter.Type.DOUBLE, float(overrides[name].value))

    def as_doubles(changes):
        return [Parameter(c.name, Parameter.Type.DOUBLE, float(c.value))
                if c.name in doubles and c.type_ == Parameter.Type.INTEGER else c
                for c in changes]
    node.add_pre_set_parameters_callback(as_doubles)
    values = LiveParameters()
    for p in params:
        values[p.name] = node.declare_parameter(p.name, p.default, p.descriptor()).value
    dynamic = {p.name for p in params if p.dynamic}
    if dynamic:
        node.add_post_set_parameters_callback(lambda changes: values.changed(
            {c.name: c.value for c in changes if c.name in dynamic}))
    return values


def unknown_parameters(node: Node) -> list[str]:
    """Names given to ``node`` (params file, ``-p``) that it does not declare: misspellings,
    which rclpy would otherwise ignore without a word."""
    declared = set(node._parameters)
    return sorted(set(getattr(node, '_parameter_overrides', {})) - declared)
