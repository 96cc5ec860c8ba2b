"""Final poses after one two-axis grasp (Rao 1993, App. B, Fig. B.1)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import random_convex_polygon, rectangle, regular_polygon
from orienter_nodes.planning.registration import place_registration_mark, poses_from_two_axis_grasp
from orienter_nodes.planning.two_axis import grasp_two_axis, jaw_normal, two_axis_poses


def extent_midpoint(points, pose, normal):
    c, s = math.cos(pose[2]), math.sin(pose[2])
    world = points @ np.array([[c, s], [-s, c]]) + pose[:2]
    proj = world @ normal
    return 0.5 * (proj.max() + proj.min()), proj.max() - proj.min()


def width(points, angle):
    return extent_midpoint(points, (0.0, 0.0, 0.0), jaw_normal(angle))[1]


@settings(max_examples=40)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 14),
       beta=st.floats(0, 2 * math.pi), alpha=st.floats(0.2, math.pi - 0.2))
def test_pose_bound_centring_and_stability(seed, n, beta, alpha):
    rng = np.random.default_rng(seed)
    part = random_convex_polygon(n, rng)
    centre = rng.normal(size=2)
    grasp = two_axis_poses(part, beta, alpha, centre=centre)
    poses = grasp.pose_array()
    assert len(poses) >= 1, 'a grasp ends in at least one pose'
    assert len(poses) <= 4 * n                                 # App. B bound
    assert len(poses) <= 2 * n                                 # this model: one per step
    assert sum(p.fraction for p in grasp.poses) == pytest.approx(1.0)
    psi = poses[:, 2]
    assert np.all(np.diff(psi) > 0) and psi[0] >= 0 and psi[-1] < 2 * math.pi
    edges = np.roll(part, -1, axis=0) - part
    for pose in poses:
        for normal in (jaw_normal(beta), jaw_normal(beta + alpha)):
            mid, _ = extent_midpoint(part, pose, normal)
            assert mid == pytest.approx(centre @ normal, abs=1e-9)
        # An edge lies flush with the first jaws: the width across them is a strict local min.
        phi = pose[2] - beta
        w0 = width(part, -phi)
        assert w0 < width(part, -phi + 1e-4) and w0 < width(part, -phi - 1e-4)
        rotated = edges @ np.array([[math.cos(pose[2]), math.sin(pose[2])],
                                    [-math.sin(pose[2]), math.cos(pose[2])]])
        assert np.min(np.abs(rotated @ jaw_normal(beta))) < 1e-9 * np.abs(edges).max()


@settings(max_examples=20)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 10))
def test_every_initial_orientation_ends_in_a_listed_pose(seed, n):
    rng = np.random.default_rng(seed)
    part = random_convex_polygon(n, rng)
    beta, alpha = rng.uniform(0, 2 * math.pi), rng.uniform(0.3, 2.8)
    grasp = two_axis_poses(part, beta, alpha)
    psi0 = rng.uniform(0, 2 * math.pi, 200)
    finals = grasp_two_axis(part, psi0, beta, alpha)
    listed = grasp.pose_array()
    for p0, final in zip(psi0, finals):
        k = grasp.index_of(final[2])
        assert final == pytest.approx(listed[k], abs=1e-9)
        pose = grasp.poses[k]
        offset = (p0 - pose.basin_start) % (2 * math.pi)
        assert offset < pose.basin_end - pose.basin_start + 1e-9


def test_rectangle_has_four_centred_poses():
    grasp = two_axis_poses(rectangle(2.0, 1.0), 0.0, math.pi / 2, centre=(0.3, -0.2))
    poses = grasp.pose_array()
    assert poses[:, 2] == pytest.approx([0, math.pi / 2, math.pi, 3 * math.pi / 2], abs=1e-9)
    assert poses[:, :2] == pytest.approx(np.tile([0.3, -0.2], (4, 1)), abs=1e-12)


def test_square_poses_are_four_distinct_orientations():
    """Rotational symmetry gives congruent outlines but distinct poses for the mark."""
    grasp = two_axis_poses(regular_polygon(4, 1.0, phase=0.3), 0.0, math.pi / 2)
    assert len(grasp.poses) == 4
    assert [p.fraction for p in grasp.poses] == pytest.approx([0.25] * 4)


def test_poses_feed_the_mark_placement():
    part = random_convex_polygon(8, np.random.default_rng(5), radius=0.03)
    poses = poses_from_two_axis_grasp(part, 0.4, math.pi / 2, centre=(0.01, 0.02))
    result = place_registration_mark(part, poses, sensor_accuracy=0.001)
    assert len(result.poses) == len(poses) and result.min_separation > 0.001


def test_parallel_axes_are_refused():
    with pytest.raises(InputError, match='parallel'):
        two_axis_poses(rectangle(2.0, 1.0), 0.0, math.pi)
    with pytest.raises(InputError, match='finite'):
        two_axis_poses(rectangle(2.0, 1.0), float('nan'), 1.0)
    with pytest.raises(InputError):
        two_axis_poses([(0, 0), (1, 1)], 0.0, 1.0)
