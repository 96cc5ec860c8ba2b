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

from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.sim import GripperConfig, GripperSim
from sim_trials import (draw_resolvable, MIN_BARRIER, random_part,
                                       random_start, squeeze_error, start_near_unstable)

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]

TRIALS = 500
SEED = 20240603
UNSTABLE_MARGIN = math.radians(2.0)     # initial orientation this far from unstable equilibria
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
REQUIRED_RATE = 0.99
CONFIGS = {'core default': GripperConfig(),
           'config/gripper.yaml': GripperConfig.from_params_file(
               REPO_ROOT / 'config' / 'gripper.yaml')}


@pytest.mark.slow
@pytest.mark.parametrize('config_name', CONFIGS)
def test_one_squeeze_ends_where_the_squeeze_function_says(config_name):
    rng = np.random.default_rng(SEED)
    sim = GripperSim(CONFIGS[config_name])
    rows = {}          # hull size -> [trials, angle ok, width ok, worst angle, worst width]
    angle_ok = width_ok = 0
    unsettled = 0
    for _ in range(TRIALS):
        outline = random_part(rng, sim.config)
        squeeze = SqueezeFunction.from_outline(outline)
        phi0 = random_start(rng, squeeze, UNSTABLE_MARGIN)
        beta = float(rng.uniform(0.0, 2.0 * math.pi))
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(outline, (offset[0], offset[1], beta + phi0))
        result = sim.squeeze(beta)
        sim.release()
        angle_error, width_error = squeeze_error(squeeze, phi0, result.relative_orientation,
                                                 result.width)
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


@pytest.mark.slow
def test_squeezes_starting_the_angular_accuracy_from_an_unstable_equilibrium_end_as_predicted():
    """``angular_accuracy`` is how close to an unstable equilibrium a squeeze of the cell's
    gripper may start and still end at Gamma(phi0): the margin a plan's steps must keep.

    Parts whose predicted minimum is shallower than MIN_BARRIER are drawn again (and counted):
    no contact resolves them, whatever the start.
    """
    config = CONFIGS['config/gripper.yaml']
    margin = config.angular_accuracy
    rng = np.random.default_rng(SEED + 1)
    sim = GripperSim(config)
    good, shallow, trials = 0, 0, 200
    for _ in range(trials):
        outline, squeeze, phi0, redraws = draw_resolvable(
            lambda: random_part(rng, config), lambda s: start_near_unstable(rng, s, margin))
        shallow += redraws
        beta = float(rng.uniform(0.0, 2.0 * math.pi))
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(outline, (offset[0], offset[1], beta + phi0))
        result = sim.squeeze(beta)
        sim.release()
        angle_error, width_error = squeeze_error(squeeze, phi0, result.relative_orientation,
                                                 result.width)
        good += result.settled and angle_error <= ANGLE_TOL and width_error <= WIDTH_RTOL
    print(f'\n{trials} squeezes from {math.degrees(margin):.2f} deg off an unstable '
          f'equilibrium: {good} as predicted; {shallow} draws redrawn (barrier < '
          f'{MIN_BARRIER * 1e6:g} um)')
    assert good >= REQUIRED_RATE * trials
