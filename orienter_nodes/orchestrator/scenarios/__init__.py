"""Scenarios the orchestrator can run; ``cell.yaml``'s ``scenarios:`` list names them.

A scenario module exposes ``DESCRIPTION`` and ``run(ctx: ScenarioContext) -> ScenarioResult``;
it talks to the cell only through ROS interfaces (``ctx.node`` is the orchestrator's client node).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import importlib
import math
import pathlib
from typing import Callable

import numpy as np

SCENARIOS = {
    'cell': 'orienter_nodes.orchestrator.scenarios.cell',
    'orientation': 'orienter_nodes.orchestrator.scenarios.orientation',
    'catalogue': 'orienter_nodes.orchestrator.scenarios.catalogue',
    'gripper': 'orienter_nodes.orchestrator.scenarios.gripper',
    'registration': 'orienter_nodes.orchestrator.scenarios.registration',
    'recognition': 'orienter_nodes.orchestrator.scenarios.recognition',
    'swarm': 'orienter_nodes.orchestrator.scenarios.swarm',
    'friction': 'orienter_nodes.orchestrator.scenarios.friction',
}


@dataclass
class ScenarioContext:
    """What a scenario gets: the client node, the running cell, the config, a seeded RNG."""

    node: object
    cell: object
    config: object
    rng: np.random.Generator
    out_dir: pathlib.Path
    log: Callable[[str], None]
    plots: bool = True


@dataclass
class ScenarioResult:
    """Outcome of one scenario: ok or not, and the report lines."""

    name: str
    ok: bool
    lines: list[str] = field(default_factory=list)
    summary: str = ''


def min_margin_text(margins) -> str:
    """The smallest finite step margin of a plan in degrees ('any' for a one-squeeze plan, whose
    only margin is inf): how far the gripper's rotations may err and the plan still holds."""
    finite = [m for m in margins if math.isfinite(m)]
    return f'{math.degrees(min(finite)):.2f}°' if finite else 'any'


def gripper_friction(ctx: ScenarioContext, gripper_node: str) -> float:
    """The Coulomb coefficient jaw/part of the gripper node ``gripper_node``: its
    ``contact_friction`` parameter, which plan requests carry as their ``friction_coefficient``
    (Rao 1993, Sec. 3.5).  Raises ``ParameterUnavailable`` or ``CallTimeout`` when the gripper
    cannot be asked."""
    from orienter_nodes.orchestrator.ros_client import get_parameter, ParameterUnavailable
    mu = get_parameter(ctx.node, gripper_node, 'contact_friction')
    if (isinstance(mu, bool) or not isinstance(mu, (int, float)) or not math.isfinite(mu)
            or mu < 0.0):
        raise ParameterUnavailable(f'{gripper_node} reported contact_friction {mu!r}, not a '
                                   'coefficient >= 0')
    return float(mu)


def load(name: str):
    """Import a scenario module by its registered name."""
    if name not in SCENARIOS:
        raise KeyError(f"unknown scenario '{name}'; known: {', '.join(SCENARIOS)}")
    return importlib.import_module(SCENARIOS[name])
