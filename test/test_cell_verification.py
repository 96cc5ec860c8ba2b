"""The outline check: the part is verified exactly when it lies as the plan predicts."""

import math

import numpy as np

from orienter_nodes.cell.verification import (check_camera_pose, check_final_pose, centred,
                                              outline_distance)
from orienter_nodes.geometry.shapes import l_shape, rectangle, regular_polygon


def test_a_part_at_the_predicted_orientation_matches_from_any_frame():
    rng = np.random.default_rng(8)
    for outline, period in ((rectangle(0.04, 0.02), math.pi),
                            (regular_polygon(5, 0.02), math.pi / 5),
                            (l_shape(0.04, 0.03, 0.01), math.pi)):
        for _ in range(10):
            frame = rng.uniform(0, 2 * math.pi)     # the planned outline's own frame
            c, s = math.cos(frame), math.sin(frame)
            planned = outline @ np.array([[c, s], [-s, c]]) + rng.uniform(-1, 1, 2)
            last, phi = rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi)
            k = int(rng.integers(4))
            actual_psi = last + phi + k * period + frame
            check = check_final_pose(outline.astype(np.float32), actual_psi, planned, last,
                                     [phi], period, 1e-6)
            assert check.verified, check
            wrong = check_final_pose(outline, actual_psi + 0.3 * period, planned, last, [phi],
                                     period, 1e-4)
            assert not wrong.verified and wrong.distance > 1e-4


def test_the_outline_distance_is_a_metric_on_centred_hulls():
    a = centred(rectangle(0.04, 0.02), 0.0)
    b = centred(rectangle(0.04, 0.022), 0.0)
    assert outline_distance(a, a) == 0.0
    assert abs(outline_distance(a, b) - 0.001) < 1e-12
    assert outline_distance(a, b) == outline_distance(b, a)


def test_the_camera_check_accepts_exactly_the_predicted_orientations_mod_the_period():
    rng = np.random.default_rng(11)
    for period in (2 * math.pi, math.pi, math.pi / 2, math.pi / 5):
        for _ in range(20):
            last, phi = rng.uniform(-10, 10), rng.uniform(0, 2 * math.pi)
            k = int(rng.integers(-3, 4))
            seen = np.float32(last + phi + k * period + 2 * math.pi * rng.integers(-2, 3))
            check = check_camera_pose(float(seen), last, [phi], period, 1e-4)
            assert check.verified and check.distance <= 1e-4, check
            assert 0.0 <= check.orientation < 2 * math.pi
            off = check_camera_pose(float(seen) + 0.4 * period, last, [phi], period, 1e-4)
            assert not off.verified
            assert abs(off.distance - 0.4 * period) < 1e-4
