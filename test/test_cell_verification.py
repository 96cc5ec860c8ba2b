"""The outline check: the part is verified exactly when it lies as the plan predicts."""

import math

import numpy as np

from orienter_nodes.cell.verification import check_final_pose, outline_distance, centred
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
