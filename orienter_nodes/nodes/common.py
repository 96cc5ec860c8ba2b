"""Glue shared by every node: parameter declaration, guarded service callbacks, main().

Nodes stay thin: they declare parameters (with descriptors), convert messages to core types
(``conversions``), call the ROS-free core and convert back. The pieces every node needs live here
once.
"""

from __future__ import annotations

from dataclasses import dataclass
import functools
import math
import pathlib
import sys
import threading
import traceback
from typing import Any, Callable, Iterable

import numpy as np
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_float


@dataclass(frozen=True)
class Param:
    """One declared parameter: name, default (its type fixes the parameter type), description."""

    name: str
    default: Any
    description: str
    low: float | None = None
    high: float | None = None
    read_only: bool = False

    def descriptor(self) -> ParameterDescriptor:
        desc = ParameterDescriptor(description=self.description, read_only=self.read_only)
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


def declare_parameters(node: Node, params: Iterable[Param]) -> dict[str, Any]:
    """Declare every parameter with its descriptor and return {name: current value}."""
    values = {}
    for p in params:
        values[p.name] = node.declare_parameter(p.name, p.default, p.descriptor()).value
    return values


class ServiceHandler:
    """Base of a service module's handler: the node (for logging), its parameter values and,
    once created, its ``service``.

    Subclasses implement ``handle(self, request, response)``, decorated with ``@guarded(fail)``,
    and ``close()`` when they hold something to release when the node goes.
    """

    def __init__(self, node: Node, params: dict[str, Any]) -> None:
        self.node = node
        self.params = params
        self.service = None

    def get_logger(self):
        return self.node.get_logger()

    def close(self) -> None:
        """Release what the handler holds (nothing here)."""


def guarded(fill_failure: Callable[[Any, str], Any]):
    """Wrap a service callback so that no request can crash the node.

    ``InputError`` (a request the core cannot act on) becomes ``success: false`` with its
    message; any other exception is logged with its traceback and reported as an internal error,
    and the node keeps serving.
    """
    def wrap(callback):
        @functools.wraps(callback)
        def inner(self, request, response):
            try:
                return callback(self, request, response)
            except InputError as exc:
                self.get_logger().warning(f'refused request: {exc}')
                return fill_failure(response, str(exc))
            except Exception as exc:  # noqa: B902 - a node must never die on one request
                self.get_logger().error(
                    f'internal error on request: {exc}\n{traceback.format_exc()}')
                return fill_failure(response, f'internal error: {type(exc).__name__}: {exc}')
        return inner
    return wrap


def fail(response, message: str):
    """Fill the common ``success`` / ``message`` fields of a refused response."""
    response.success = False
    response.message = message
    return response


def wait_future(future, timeout: float, what: str, error: type = InputError, hint: str = ''):
    """Block this (worker) thread until ``future`` is done and return its result; never spins.

    Raises ``error`` ('<what> did not complete within <timeout> s<hint>') when it is not done in
    time; the executor's other threads complete the future.
    """
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        raise error(f'{what} did not complete within {timeout:g} s{hint}')
    return future.result()


def check_finite(value: float, name: str, low: float = -math.inf, high: float = math.inf) -> float:
    """Raise InputError unless ``low <= value <= high`` and finite."""
    if not math.isfinite(value):
        raise InputError(f'{name} must be a finite number, got {value}')
    if not low <= value <= high:
        raise InputError(f'{name} must lie in [{low:g}, {high:g}], got {value:g}')
    return value


MAX_ANGLE = 1e6
"""Largest |angle| (rad) a request may give.  An angle is used modulo 2 pi, and a float64 near
1e6 is spaced 1.2e-10 rad apart, about the core's ANGLE_TOL (1e-9 rad); far beyond, the angle
has no meaningful value modulo 2 pi (1e30 rad is spaced 1.4e14 rad apart)."""


def check_angle(value: float, name: str) -> float:
    """An angle (rad) of a request, within ``MAX_ANGLE`` and wrapped into [0, 2 pi)."""
    return wrap_float(check_finite(value, f'{name} (rad)', -MAX_ANGLE, MAX_ANGLE))


PART_LIMITS = (
    Param('min_part_width', 1e-3,
          'Thinnest part (m) a plan is made for: the minimum width of its convex hull (the '
          'minimum of its diameter function), what parallel jaws can still hold. The same '
          "default as the gripper's min_part_width (config/gripper.yaml).", 0.0, 0.1),
    Param('max_coordinate', 100.0,
          'Largest |x| or |y| (m) of an outline point, pose or gripper centre in a plan '
          "request: the workspace, far beyond any cell's reach; there float32 outlines "
          '(geometry_msgs/Point32) still resolve 8 um.', 1e-3, 1e6),
)
"""Bounds every plan service applies to the parts and poses it is given (planner_node declares
them once for all its services; the recognition parameters include them)."""


def check_coordinates(points: np.ndarray, what: str, bound: float) -> None:
    """InputError naming the first finite coordinate of ``points`` ((n, 2), m) beyond
    ``bound`` (the ``max_coordinate`` parameter); non-finite values are left to the core."""
    with np.errstate(invalid='ignore'):
        beyond = np.flatnonzero(np.any(np.abs(points) > bound, axis=1)
                                & np.all(np.isfinite(points), axis=1))
    if len(beyond):
        i = int(beyond[0])
        raise InputError(f'point {i} of the {what}, ({points[i, 0]:.6g}, {points[i, 1]:.6g}) m, '
                         f'lies outside the workspace: every coordinate must be within '
                         f'{bound:g} m of the origin (parameter max_coordinate)')


def parse_node_args(argv, prog: str, doc: str | None, params: Iterable[Param] = ()):
    """``--help`` for a node executable: its docstring and parameters; ROS arguments pass through.

    Anything after ``--ros-args`` goes to rclpy; any other argument than ``-h/--help`` is an
    error with a usage line, so a typo does not start a node that ignores it.
    """
    import argparse
    import textwrap
    from rclpy.utilities import remove_ros_args

    lines = [f'  {p.name} (default {p.default!r}): {p.description}' for p in params]
    epilog = ('parameters (config/*.yaml as "node_name: ros__parameters:", or '
              '--ros-args -p name:=value):\n'
              + '\n'.join(textwrap.fill(line, 99, subsequent_indent='      ') for line in lines)
              if lines else None)
    summary = (doc or '').strip().split('\n\n')[0]
    parser = argparse.ArgumentParser(
        prog=prog, description=summary, epilog=epilog,
        usage=f'{prog} [-h] [--ros-args ROS_ARGS ...]',
        formatter_class=argparse.RawDescriptionHelpFormatter)
    return parser.parse_args(remove_ros_args(list(argv))[1:])


def spin_node(node_factory: Callable[[], Node], args=None, executor_factory=None, *,
              doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """Create a node, spin it until Ctrl-C / SIGTERM, then shut down cleanly. Returns an exit code.

    ``executor_factory`` (e.g. ``lambda: MultiThreadedExecutor(num_threads=4)``) is for nodes whose
    callbacks wait on other callbacks; the default is a single-threaded executor. ``doc`` and
    ``params`` make the executable's ``--help``.
    """
    argv = args if args is not None else sys.argv
    parse_node_args(argv, pathlib.Path(argv[0]).name if argv else 'node', doc, params)
    rclpy.init(args=argv)
    node = None
    executor = executor_factory() if executor_factory is not None else \
        rclpy.executors.SingleThreadedExecutor()
    try:
        node = node_factory()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # rclpy's RCLError (a RuntimeError): SIGINT shut the context down while the executor
        # was building its wait set, the same clean shutdown reported late. Anything raised
        # while the context is still valid is a real error.
        if rclpy.ok():
            raise
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main_of(name: str, node_factory: Callable[[], Node], args=None, executor_factory=None, *,
            doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """``spin_node`` for an executable whose node refuses bad parameters with ``InputError``:
    the reason goes to stderr as '<name>: cannot start: ...' and the exit code is 2."""
    try:
        return spin_node(node_factory, args, executor_factory, doc=doc, params=params)
    except InputError as exc:
        print(f'{name}: cannot start: {exc}', file=sys.stderr)
        return 2
