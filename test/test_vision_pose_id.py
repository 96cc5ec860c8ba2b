"""Pose identification from the mark in synthetic frames: the pure pipeline, render to pose."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.geometry.transforms import transform_points
from orienter_nodes.planning.registration import place_registration_mark, poses_from_two_axis_grasp
from orienter_nodes.vision.pose_id import (
    check_mark, identify_from_image, identify_pose, PoseNotIdentified)
from orienter_nodes.vision.render import CameraModel, RenderSettings, render_part

CAM, SETTINGS = CameraModel(), RenderSettings()
PART = random_convex_polygon(9, np.random.default_rng(11), radius=0.03)


def pose_set(rng, k):
    """k poses near the camera centre, as one grasp leaves them (Rao 1993, App. B)."""
    return np.column_stack([rng.uniform(-0.004, 0.004, (k, 2)),
                            (np.arange(k) + rng.uniform(0, 0.5, k)) * 2 * math.pi / k])


def success_rate(poses, mark, frames, seed):
    rng = np.random.default_rng(seed)
    right, margins = 0, []
    for _ in range(frames):
        truth = int(rng.integers(len(poses)))
        img = render_part(PART, poses[truth], mark, camera=CAM, settings=SETTINGS, rng=rng)
        _, ident = identify_from_image(img, CAM, poses, mark, SETTINGS.mark_threshold)
        right += ident.index == truth
        margins.append(ident.margin)
        if ident.index == truth:
            assert ident.pose == tuple(poses[truth])
    return right / frames, np.array(margins)


@pytest.mark.slow
@pytest.mark.parametrize('source', ['two-axis grasp', 'random'])
def test_identification_with_the_optimal_mark_200_frames(source):
    if source == 'two-axis grasp':
        poses = poses_from_two_axis_grasp(PART, 0.3, math.pi / 2, centre=(0.002, -0.001))
    else:
        poses = pose_set(np.random.default_rng(4), 6)
    mark = place_registration_mark(PART, poses).point
    rate, margins = success_rate(poses, mark, 200, seed=5)
    assert rate >= 0.99
    assert np.median(margins) > 5 * CAM.pixel_size


def test_a_bad_mark_is_misidentified():
    """Two poses whose mark images are a quarter pixel apart cannot be told apart reliably."""
    poses = np.array([[0.0, 0.0, 0.0], [0.25 * CAM.pixel_size, 0.0, 0.0], [0.0, 0.0, 2.0]])
    rate, _ = success_rate(poses, (0.0, 0.0), 60, seed=6)
    assert rate < 0.9


def test_identify_pose_margin_and_refusals():
    poses = np.array([[0, 0, 0], [0.01, 0, 0], [0, 0.03, 1.0]])
    expected = transform_points(poses, (0.002, 0.001))
    ident = identify_pose(expected[1] + [0.001, 0], poses, (0.002, 0.001))
    assert ident.index == 1
    assert ident.distance == pytest.approx(0.001) and ident.margin == pytest.approx(0.010)
    with pytest.raises(PoseNotIdentified, match='nearest expected'):
        identify_pose((1.0, 1.0), poses, (0.002, 0.001), max_residual=0.005)
    with pytest.raises(InputError, match='poses'):
        identify_pose((0, 0), [], (0, 0))
    with pytest.raises(InputError, match='observed mark'):
        identify_pose((0, float('nan')), poses, (0, 0))


def test_a_mark_the_camera_cannot_see_is_refused_naming_the_bound():
    poses = np.array([[0, 0, 0], [0.01, 0, 0], [0, 0.03, 1.0]])
    check_mark((0.002, 0.001), poses, CAM)
    for mark in ((1e305, 0.0), (0.0, -0.33), (1.0, 1.0)):
        with pytest.raises(InputError, match='field_of_view = 0.32 m'):
            check_mark(mark, poses, CAM)
    with pytest.raises(InputError, match=r'poses\[1\].*y in \[-0.12, 0.12\] m'):
        check_mark((0.0, 0.1), np.array([[0, 0, 0], [0, 0.05, 0]]), CAM)
    moved = CameraModel(centre=(1.0, 0.0))                  # the field follows the camera
    check_mark((0.0, 0.1), np.array([[1.0, 0.0, 0.0]]), moved)
    with pytest.raises(InputError, match='x in \\[0.84, 1.16\\] m'):
        check_mark((0.0, 0.0), np.array([[0.0, 0.0, 0.0]]), moved)
