"""The simulated two-axis gripper against the analytic App. B model.

Physics decides the simulated grasp: the first pair squeezes and centres, then the second pair
at ``axis_angle`` squeezes and centres while the first holds.  ``planning.two_axis`` is the
independent oracle (Rao 1993, App. B: the first pair holds, the second slides the part until its
extent across the second pair is centred).  On random convex parts from random starts at least
2 degrees from every unstable equilibrium, the simulated final pose must be the model's (within
1 degree and 0.1 mm) in at least 99% of the grasps, and be one of the model's finite pose set.

"The first pair holds" needs a stable orientation that a slab of its width can hold: the width
d must rise by more than the contact compliance (micrometres of overlap under the second pair's
wedging forces) toward both neighbouring unstable orientations.  Grasps whose first squeeze ends
in a minimum shallower than ``MIN_BARRIER`` are therefore redrawn (and counted): there the
physics may turn the part over the barrier, which the model does not describe.
"""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.shapes import default_part_set
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.two_axis import grasp_two_axis, jaw_normal, two_axis_poses
from orienter_nodes.sim import GripperSim
from sim_trials import barrier, random_part, random_start

TRIALS = 200
SEED = 5
ANGLE_TOL = math.radians(1.0)
POSITION_TOL = 1e-4          # m
WIDTH_RTOL = 0.005
REQUIRED_RATE = 0.99
START_OFFSET = 0.003         # m, the part's centroid starts this far from the centre at most
MIN_BARRIER = 1e-4           # m, least rise of d from the first squeeze's stable orientation
START_MARGIN = math.radians(2.0)    # rad, starts this far from every unstable equilibrium


def _place_near_centre(sim, outline, psi, rng):
    c, s = math.cos(psi), math.sin(psi)
    centroid = outline.mean(axis=0)
    offset = rng.uniform(-START_OFFSET, START_OFFSET, 2)
    x = offset[0] - (c * centroid[0] - s * centroid[1])
    y = offset[1] - (s * centroid[0] + c * centroid[1])
    sim.place_part(outline, (x, y, psi))


def _extent(outline, pose, angle):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    pts = outline @ np.array([[c, s], [-s, c]]) + pose[:2]
    return float(np.ptp(pts @ jaw_normal(angle)))


def test_random_two_axis_grasps_end_where_the_app_b_model_says():
    rng = np.random.default_rng(SEED)
    sim = GripperSim()
    good, worst, failures, shallow = 0, [0.0, 0.0, 0.0], [], 0
    for trial in range(TRIALS):
        while True:
            outline = random_part(rng, sim.config)
            squeeze = SqueezeFunction.from_outline(outline)
            phi0 = random_start(rng, squeeze, START_MARGIN)
            if barrier(squeeze, float(squeeze(phi0))) >= MIN_BARRIER:
                break
            shallow += 1
        beta = float(rng.uniform(0.0, 2 * math.pi))
        alpha = float(rng.uniform(0.3, math.pi - 0.3))
        psi0 = beta + phi0
        _place_near_centre(sim, outline, psi0, rng)
        result = sim.grasp_two_axis(beta, alpha)
        model = grasp_two_axis(outline, psi0, beta, alpha)[0]
        angle_error = abs(float(wrap_signed(result.pose.psi - model[2])))
        position_error = math.hypot(result.pose.x - model[0], result.pose.y - model[1])
        width_error = max(
            abs(result.first_width - _extent(outline, model, beta)) / result.first_width,
            abs(result.second_width - _extent(outline, model, beta + alpha))
            / result.second_width)
        ok = (result.settled and angle_error <= ANGLE_TOL and position_error <= POSITION_TOL
              and width_error <= WIDTH_RTOL)
        if ok:
            # ... and the pose is one of the finite set the model lists (at most 4n).
            poses = two_axis_poses(outline, beta, alpha).pose_array()
            near = np.hypot(*(poses[:, :2] - (result.pose.x, result.pose.y)).T)
            turn = np.abs(wrap_signed(poses[:, 2] - result.pose.psi))
            ok = bool(np.any((near <= POSITION_TOL) & (turn <= ANGLE_TOL)))
        good += ok
        if not ok:
            failures.append((trial, len(squeeze.hull), math.degrees(angle_error),
                             position_error, width_error, result.settled))
        worst = [max(worst[0], math.degrees(angle_error)), max(worst[1], position_error),
                 max(worst[2], width_error)]
    print(f'\ntwo-axis sim vs App. B model, {TRIALS} grasps: {good} agree; worst '
          f'{worst[0]:.3f} deg, {worst[1] * 1e6:.1f} um, width {worst[2]:.2e}; {shallow} '
          f'draws redrawn (barrier < {MIN_BARRIER * 1e3:g} mm)')
    assert good >= REQUIRED_RATE * TRIALS, failures


def test_after_a_two_axis_grasp_the_gripper_squeezes_as_a_single_pair_again():
    sim = GripperSim()
    outline = default_part_set()['l_shape']
    squeeze = SqueezeFunction.from_outline(outline)
    sim.place_part(outline, (0.0, 0.0, 0.4))
    sim.grasp_two_axis(0.3, math.pi / 2)
    assert sim.second.low.space is not None          # both pairs hold the part
    psi = sim.part_pose().psi
    result = sim.squeeze(1.1)                        # releases both pairs, then squeezes
    assert sim.second.low.space is None              # the second pair left the world
    expected = float(squeeze(float(wrap_signed(psi - 1.1, 2 * math.pi))))
    assert abs(float(wrap_signed(result.relative_orientation - expected))) <= ANGLE_TOL
    assert result.width == pytest.approx(float(squeeze.diameter(expected)), rel=WIDTH_RTOL)


@pytest.mark.parametrize('beta, alpha, needle', [
    (0.0, 0.0, 'parallel'),
    (0.0, math.pi, 'parallel'),
    (math.nan, 1.0, 'finite'),
    (0.0, math.inf, 'finite'),
])
def test_bad_two_axis_requests_are_refused(beta, alpha, needle):
    sim = GripperSim()
    sim.place_part(default_part_set()['square'], (0.0, 0.0, 0.2))
    with pytest.raises(InputError, match=needle):
        sim.start_two_axis(beta, alpha)


def test_a_two_axis_grasp_needs_a_part():
    with pytest.raises(InputError, match='no part'):
        GripperSim().start_two_axis(0.0, 1.0)
