"""Test helper: squeeze trials against the analytic model (start poses, end errors).

The squeeze function Gamma and the diameter function d (Rao 1993, Sec. 1.4.1) are the oracle
the simulated gripper is checked against (tests, benchmarks): a squeeze from relative
orientation phi0 should end at Gamma(phi0) and read d(Gamma(phi0)).  Near an unstable
equilibrium the squeeze torque vanishes, so how close a start may be and still end as predicted
is what ``GripperConfig.angular_accuracy`` states.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.hull import maximum_width
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.sim.config import GripperConfig

MIN_THICKNESS = 0.002
"""m: random parts thinner than this are drawn again (slivers)."""
MIN_BARRIER = 2e-6
"""m: a minimum of d shallower than this (two collision slops) is not resolved by contacts."""


def random_part(rng: np.random.Generator, config: GripperConfig) -> np.ndarray:
    """A random convex part, 2-5 cm across, 3-12 vertices, not a sliver."""
    return shapes.random_part(rng, max(MIN_THICKNESS, config.min_part_width))


def nearly_round_part(rng: np.random.Generator, size: float, n: int = 10) -> np.ndarray:
    """A nearly round convex n-gon ``size`` m across: a regular one with its vertices moved by
    up to 15% of their spacing along the circle and 3% of the radius."""
    t = (np.arange(n) + rng.uniform(-0.15, 0.15, n)) * 2.0 * math.pi / n
    r = 1.0 + rng.uniform(-0.03, 0.03, n)
    outline = np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
    return outline * (size / maximum_width(outline))


def random_start(rng: np.random.Generator, squeeze: SqueezeFunction, margin: float) -> float:
    """A uniformly random relative orientation at least ``margin`` (rad) from every unstable
    equilibrium of ``squeeze``."""
    while True:
        phi0 = float(rng.uniform(0.0, 2.0 * math.pi))
        if np.abs(wrap_signed(squeeze.unstable_orientations - phi0)).min() >= margin:
            return phi0


def start_near_unstable(rng: np.random.Generator, squeeze: SqueezeFunction,
                        margin: float) -> float:
    """A relative orientation exactly ``margin`` (rad) to a random side of a random unstable
    equilibrium of ``squeeze``: the hardest start a plan with that step margin allows."""
    unstable = np.asarray(squeeze.unstable_orientations)
    side = 1.0 if rng.random() < 0.5 else -1.0
    return float(unstable[rng.integers(len(unstable))] + side * margin) % (2.0 * math.pi)


def squeeze_error(squeeze: SqueezeFunction, phi0: float, relative_orientation: float,
                  width: float) -> tuple[float, float]:
    """(|angle error| rad, relative width error) of a squeeze from ``phi0`` that ended at
    ``relative_orientation`` reading ``width``, against Gamma(phi0) and d(Gamma(phi0))."""
    expected = float(squeeze(phi0))
    d = float(squeeze.diameter(expected))
    return (abs(float(wrap_signed(relative_orientation - expected))), abs(width - d) / d)


def barrier(squeeze: SqueezeFunction, phi: float) -> float:
    """Least rise (m) of d from the stable orientation ``phi`` to its neighbouring unstable
    ones: how deep the minimum a squeeze ends in is (contacts resolve only micrometres)."""
    unstable = np.asarray(squeeze.unstable_orientations)
    gaps = wrap_signed(unstable - phi)
    left = unstable[np.argmax(np.where(gaps < 0, gaps, -np.inf))]
    right = unstable[np.argmin(np.where(gaps > 0, gaps, np.inf))]
    return min(float(squeeze.diameter(left)), float(squeeze.diameter(right))) - float(
        squeeze.diameter(phi))


def draw_resolvable(draw: Callable[[], np.ndarray], start: Callable[[SqueezeFunction], float],
                    min_barrier: float = MIN_BARRIER
                    ) -> tuple[np.ndarray, SqueezeFunction, float, int]:
    """(outline, squeeze function, start phi0, redraws): parts from ``draw()`` started at
    ``start(squeeze)``, drawn again until the minimum Gamma(phi0) is ``min_barrier`` deep."""
    redraws = 0
    while True:
        outline = draw()
        squeeze = SqueezeFunction.from_outline(outline)
        phi0 = start(squeeze)
        if barrier(squeeze, float(squeeze(phi0))) >= min_barrier:
            return outline, squeeze, phi0, redraws
        redraws += 1
