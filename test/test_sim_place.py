"""Placing a part: the requested pose is the part frame's, and the gripper reports it back.

The pose (x, y, psi) puts the part frame's origin at (x, y) and turns the outline by psi about
that origin: a part-frame point v lies at R(psi) v + (x, y) (``vision.render.pose_points``), for
any outline, whether the origin lies inside the part or not.
"""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.sim import GripperConfig, GripperSim
from orienter_nodes.vision.render import pose_points
from support import star_polygon

SQUARE = np.array([(0.03, 0.03), (0.05, 0.03), (0.05, 0.05), (0.03, 0.05)])   # origin outside
POSITION_TOL = 1e-4         # m
ANGLE_TOL = math.radians(0.1)


def _placed_vertices(sim):
    """World positions of the placed part's collision vertices, and the same in its frame."""
    body, shape = sim._part, sim._part_shape
    local = np.array([tuple(v) for v in shape.get_vertices()])
    return np.array([tuple(body.local_to_world(tuple(v))) for v in local]), local


def _assert_reads_back(pose, requested):
    assert math.hypot(pose.x - requested[0], pose.y - requested[1]) <= POSITION_TOL
    assert abs(float(wrap_signed(pose.psi - requested[2]))) <= ANGLE_TOL


@pytest.mark.parametrize('seed', range(6))
def test_random_parts_land_at_the_requested_part_frame_pose(seed):
    rng = np.random.default_rng(seed)
    sim = GripperSim()
    for _ in range(20):
        outline = star_polygon(rng, int(rng.integers(3, 12))) * rng.uniform(0.006, 0.02)
        if seed % 2:                                  # move the origin out of the part
            outline = outline + rng.uniform(0.02, 0.035, 2) * rng.choice([-1, 1], 2)
        requested = (*rng.uniform(-0.02, 0.02, 2), float(rng.uniform(-2 * math.pi, 4 * math.pi)))
        pose = sim.place_part(outline, requested)
        placed, local = _placed_vertices(sim)
        assert np.abs(placed - pose_points(local, requested)).max() <= 1e-9
        _assert_reads_back(pose, requested)
        _assert_reads_back(sim.part_pose(), requested)


def test_the_square_turns_about_its_frame_origin_not_its_centroid():
    sim = GripperSim()
    pose = sim.place_part(SQUARE, (-0.04, -0.04, math.pi / 2))
    _assert_reads_back(pose, (-0.04, -0.04, math.pi / 2))
    placed, _ = _placed_vertices(sim)
    assert placed.min(axis=0) == pytest.approx((-0.09, -0.01), abs=1e-12)
    assert placed.max(axis=0) == pytest.approx((-0.07, 0.01), abs=1e-12)


@pytest.mark.parametrize('beyond, accepted', [(-1e-4, True), (1e-4, False)])
def test_the_reach_check_uses_the_outline_as_placed(beyond, accepted):
    """The jaws reach jaw_length / 2 - open_margin; open jaws clear the part by open_margin."""
    cfg = GripperConfig()
    reach = cfg.jaw_length / 2 - 2 * cfg.open_margin + beyond     # farthest placed vertex
    x = 0.05 - math.sqrt(reach ** 2 - 0.01 ** 2)                  # placed: x - 0.05 .. x - 0.03
    sim = GripperSim(cfg)
    if accepted:
        sim.place_part(SQUARE, (x, -0.04, math.pi / 2))
        placed, _ = _placed_vertices(sim)
        assert np.hypot(*placed.T).max() == pytest.approx(reach, abs=1e-12)
    else:
        with pytest.raises(InputError, match='reach'):
            sim.place_part(SQUARE, (x, -0.04, math.pi / 2))
