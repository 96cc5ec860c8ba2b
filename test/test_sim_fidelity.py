"""Fidelity of the simulated gripper against the analytic squeeze model.

Physics alone decides the simulated outcome; the squeeze function Gamma (Rao 1993, Sec. 1.4.1,
Thm 2 and Fact 1) and the diameter function d (Rao 1993, Sec. 1.4.1) are the independent
oracle.  On random convex parts of a few centimetres, each squeezed once from an initial
orientation at least 2 degrees from every unstable equilibrium, at least 99% of the squeezes
must end within 1 degree of Gamma(phi0) and read a jaw width within 0.5% of d(Gamma(phi0)).

The acceptance must hold for the core default (single squeezes) and for what the gripper node
uses by default, config/gripper.yaml, whose modified grasp (Rao 1993, App. A.1) makes each
squeeze three: beta, beta - delta, beta.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.sim import GripperConfig, GripperSim
from orienter_nodes.sim.part import _minimum_width

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]

TRIALS = 500
SEED = 20240603
UNSTABLE_MARGIN = math.radians(2.0)     # initial orientation this far from unstable equilibria
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
REQUIRED_RATE = 0.99
MIN_THICKNESS = 0.002                   # m: parts thinner than this are redrawn (slivers)
CONFIGS = {'core default': GripperConfig(),
           'config/gripper.yaml': GripperConfig.from_params_file(
               REPO_ROOT / 'config' / 'gripper.yaml')}


def _draw_part(rng: np.random.Generator, config: GripperConfig) -> np.ndarray:
    """A random convex part, 2-5 cm across, 3-12 vertices, not a sliver."""
    while True:
        outline = random_convex_polygon(int(rng.integers(3, 13)), rng,
                                        float(rng.uniform(0.01, 0.025)))
        if _minimum_width(outline) >= max(MIN_THICKNESS, config.min_part_width):
            return outline


def _initial_orientation(rng: np.random.Generator, squeeze: SqueezeFunction) -> float:
    while True:
        phi0 = float(rng.uniform(0.0, 2.0 * math.pi))
        gaps = np.abs(wrap_signed(squeeze.unstable_orientations - phi0))
        if gaps.min() >= UNSTABLE_MARGIN:
            return phi0


@pytest.mark.slow
@pytest.mark.parametrize('config_name', CONFIGS)
def test_one_squeeze_ends_where_the_squeeze_function_says(config_name):
    rng = np.random.default_rng(SEED)
    sim = GripperSim(CONFIGS[config_name])
    rows = {}          # hull size -> [trials, angle ok, width ok, worst angle, worst width]
    angle_ok = width_ok = 0
    unsettled = 0
    for _ in range(TRIALS):
        outline = _draw_part(rng, sim.config)
        squeeze = SqueezeFunction.from_outline(outline)
        phi0 = _initial_orientation(rng, squeeze)
        beta = float(rng.uniform(0.0, 2.0 * math.pi))
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(outline, (offset[0], offset[1], beta + phi0))
        result = sim.squeeze(beta)
        sim.release()
        expected = float(squeeze(phi0))
        angle_error = abs(float(wrap_signed(result.relative_orientation - expected)))
        width_error = abs(result.width - float(squeeze.diameter(expected))) / float(
            squeeze.diameter(expected))
        unsettled += not result.settled
        row = rows.setdefault(len(squeeze.hull), [0, 0, 0, 0.0, 0.0])
        row[0] += 1
        row[1] += angle_error <= ANGLE_TOL
        row[2] += width_error <= WIDTH_RTOL
        row[3] = max(row[3], math.degrees(angle_error))
        row[4] = max(row[4], width_error)
        angle_ok += angle_error <= ANGLE_TOL
        width_ok += width_error <= WIDTH_RTOL

    print(f'\nfidelity, {TRIALS} squeezes of random convex parts (seed {SEED}), {config_name} '
          f'(modified_grasp_delta {sim.config.modified_grasp_delta:.4g} rad)')
    print('| hull vertices | trials | orientation within 1 deg | width within 0.5% '
          '| worst angle error (deg) | worst width error |')
    print('|---|---|---|---|---|---|')
    for n in sorted(rows):
        t, a, w, ea, ew = rows[n]
        print(f'| {n} | {t} | {a / t:.1%} | {w / t:.1%} | {ea:.3f} | {ew:.2e} |')
    print(f'| all | {TRIALS} | {angle_ok / TRIALS:.1%} | {width_ok / TRIALS:.1%} | | |')
    print(f'unsettled squeezes (max_squeeze_time ran out): {unsettled}')
    assert angle_ok / TRIALS >= REQUIRED_RATE
    assert width_ok / TRIALS >= REQUIRED_RATE
