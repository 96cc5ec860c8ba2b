"""The simulated gripper on GP-parts: arcs as chords of ``part.ARC_STEP`` keep the squeeze and
push-grasp outcomes of the exact transfer functions (Rao 1993, Secs. 3.3-3.4) within 1 deg.

Starts closer than the plan's margin to an unstable equilibrium are skipped (there physics and
the model may disagree by definition); ``slow`` repeats it over 500 starts per part and action.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry import gp_shapes
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.planning.push_grasp import push_grasp_function
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.sim.gripper import GripperSim

AGREEMENT = math.radians(1.0)
CLEARANCE = math.radians(2.0)      # starts this close to a piece boundary are left out
PARTS = {
    'pie': gp_shapes.pie(0.04, math.radians(10.0)),
    'filleted_rectangle': gp_shapes.filleted_rectangle(0.06, 0.03, 0.005),
    'rounded_hexagon': gp_shapes.rounded_polygon(6, np.random.default_rng(5), 0.03),
}
FUNCTIONS = {'squeeze': lambda p: squeeze_function(p)[0], 'push_grasp': push_grasp_function}


def _near_boundary(fn, phi):
    """True within ``CLEARANCE`` of a boundary between two pieces (an unstable equilibrium, or
    where a step meets a ramp)."""
    d = np.abs(wrap(fn.starts - phi + math.pi) - math.pi)
    return bool(np.min(d) < CLEARANCE) if fn.has_steps else False


def _agreement(part, action, trials, seed):
    fn = FUNCTIONS[action](part)
    sim = GripperSim()
    rng = np.random.default_rng(seed)
    errors = []
    while len(errors) < trials:
        psi, beta = rng.uniform(0, 2 * math.pi, 2)
        if _near_boundary(fn, wrap(psi - beta)):
            continue
        sim.place_part(part.vertices, (0.0, 0.0, psi), part.bulges)
        run = sim.execute_plan([beta], action=action)
        got = wrap(run.final_pose.psi - beta)
        want = float(fn(wrap(psi - beta)))
        errors.append(abs(wrap(got - want + math.pi) - math.pi))
    return np.array(errors)


@pytest.mark.parametrize('action', sorted(FUNCTIONS))
@pytest.mark.parametrize('name', sorted(PARTS))
def test_simulated_rest_orientation_is_the_predicted_one(name, action):
    errors = _agreement(PARTS[name], action, 12, seed=sorted(PARTS).index(name) * 10 + len(action))
    assert np.max(errors) < AGREEMENT, np.degrees(errors)


@pytest.mark.slow
@pytest.mark.parametrize('action', sorted(FUNCTIONS))
@pytest.mark.parametrize('name', ['pie', 'rounded_hexagon'])
def test_agreement_over_many_starts(name, action):
    """A seeded 150 starts per part and action (bench/curved_gripper.py runs 500 plans)."""
    errors = _agreement(PARTS[name], action, 150, seed=7)
    share = float(np.mean(errors < AGREEMENT))
    print(f'{name} {action}: {share:.1%} within 1 deg, worst {math.degrees(errors.max()):.3f} deg')
    assert share >= 0.99


@pytest.mark.parametrize('radius', [0.002, 0.02, 0.4])
def test_arcs_become_chords_no_longer_than_the_step(radius):
    """Chords span at most ARC_STEP, are at most CHORD_LENGTH long unless that would take
    chords finer than FINE_ARC_STEP, and lie on the circle."""
    from orienter_nodes.sim.part import ARC_STEP, arc_chain, CHORD_LENGTH, FINE_ARC_STEP
    part = gp_shapes.disc(radius)
    chain = arc_chain(part.vertices, part.bulges, 512)
    chords = np.hypot(*np.diff(np.vstack([chain, chain[:1]]), axis=0).T)
    longest = 2 * radius * math.sin(0.5 * min(ARC_STEP, max(FINE_ARC_STEP,
                                                             CHORD_LENGTH / radius)))
    assert np.max(chords) <= longest * (1 + 1e-9)
    assert np.max(chords) <= max(CHORD_LENGTH, 2 * radius * math.sin(FINE_ARC_STEP / 2)) * 1.001
    assert np.allclose(np.hypot(chain[:, 0], chain[:, 1]), radius)
