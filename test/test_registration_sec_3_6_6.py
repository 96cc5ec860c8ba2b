"""The dissertation's registration-mark experiment (Rao 1993, Sec. 3.6.6, Figs. 3.29-3.33)."""

import math

import numpy as np
import pytest

from orienter_nodes.planning.mark_placement import distance_functions
from orienter_nodes.planning.registration import diagram_vertices, place_registration_mark

# Rao 1993, Sec. 3.6.6: (X, Y, theta), T p = R(theta) p + (X, Y).
T123 = np.array([[0.5, 0.5, 0.0], [-0.5, 0.5, math.pi / 2],
                 [-0.25, -11.0, math.pi / 4 - math.pi / 36]])
T1234 = np.vstack([T123, [-2.0, 25.0, math.pi]])
PRINTED_TRIPLE_POINTS = [(-10.298, -8.197), (4.789, 5.126)]


def disc(centre, radius, sides=256):
    t = 2 * math.pi * np.arange(sides) / sides
    return np.stack([centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t)], axis=1)


def ascent_rate(poses, point):
    """max over unit directions u of min_ij grad d_ij . u (> 0: M can still grow there)."""
    f = distance_functions(poses)
    values = f(np.array([point]))[0]
    active = values <= values.min() * (1 + 1e-6)
    c = f.coefficients[active]
    grads = 2 * c[:, :1] * np.asarray(point) + c[:, 1:3]
    t = np.linspace(0, 2 * math.pi, 7200, endpoint=False)
    u = np.stack([np.cos(t), np.sin(t)], axis=1)
    return float((u @ grads.T).min(axis=1).max())


def test_distance_functions_match_the_printed_table():
    # Printed (rounded) rows: constant, x, y, x^2 + y^2 coefficients.
    printed = {(0, 1): (1, 2, 2, 2), (0, 2): (132.8, -14.4, 6.3, 0.5),
               (1, 2): (132.3, 8.6, -17.4, 0.7)}
    f = distance_functions(T123)
    for (i, j), coeffs in zip(f.pairs, f.coefficients):
        a, d, e, c0 = coeffs
        assert (c0, d, e, a) == pytest.approx(printed[(int(i), int(j))], abs=0.05)


def test_three_circles_meet_at_the_printed_points():
    points, values = diagram_vertices(T123)
    assert points == pytest.approx(np.array(PRINTED_TRIPLE_POINTS), abs=1e-3)
    assert values == pytest.approx([310.49, 119.25], abs=0.01)   # M at the printed points


def test_three_pose_triple_points_are_not_local_maxima_erratum():
    """Sec. 3.6.6 calls both triple points local maxima of M; the functions say otherwise.

    All three gradients lie in an open half-plane, so M grows along a direction, and the exact
    placement on a small square around each point finds more than M there.
    """
    f = distance_functions(T123)
    for (x, y), m in zip(*diagram_vertices(T123)):
        assert ascent_rate(T123, (x, y)) > 1.0
        square = [(x - 0.1, y - 0.1), (x + 0.1, y - 0.1), (x + 0.1, y + 0.1), (x - 0.1, y + 0.1)]
        best = place_registration_mark(square, T123)
        assert best.min_squared_separation > m + 0.1
        assert f.envelope([best.point])[0] == pytest.approx(best.min_squared_separation)


def test_three_pose_triple_point_is_the_optimum_of_a_part_in_its_descent_cone():
    """A part cornered at the triple point and lying where M falls has its mark there."""
    x, y = diagram_vertices(T123)[0][1]
    f = distance_functions(T123)
    values = f(np.array([[x, y]]))[0]
    grads = 2 * f.coefficients[:, :1] * np.array([x, y]) + f.coefficients[:, 1:3]
    down = -grads.sum(axis=0) / np.linalg.norm(grads.sum(axis=0))
    side = np.array([-down[1], down[0]])
    tri = [(x, y), tuple(np.array([x, y]) + 0.3 * down + 0.05 * side),
           tuple(np.array([x, y]) + 0.3 * down - 0.05 * side)]
    best = place_registration_mark(tri, T123)
    assert best.point == pytest.approx((4.789, 5.126), abs=1e-3)
    assert best.min_squared_separation == pytest.approx(values.min())


def test_four_poses_bad_and_good_marks():
    f = distance_functions(T1234)
    m00, mgood = f.envelope([(0.0, 0.0), (6.15, 6.83)])
    assert m00 == pytest.approx(1.0, abs=1e-12)
    assert mgood == pytest.approx(126.4, abs=0.05)


@pytest.mark.parametrize('region', ['disc', 'square'])
def test_four_pose_optimum_is_at_least_as_good_as_the_printed_mark(region):
    """Sec. 3.6.7: the key lies in the disc of radius 10 about (6.15, 6.83); Fig. 3.33: [0, 10]^2.

    The 256-gon inscribed in the disc stands for the disc.
    """
    part = disc((6.15, 6.83), 10.0) if region == 'disc' else [(0, 0), (10, 0), (10, 10), (0, 10)]
    best = place_registration_mark(part, T1234)
    printed = distance_functions(T1234).envelope([(6.15, 6.83)])[0]
    assert best.min_squared_separation >= printed
    # The optimum is the local maximum a local search finds from (6.15, 6.83) (Sec. 3.6.6).
    assert best.point == pytest.approx((6.27, 6.96), abs=0.01)
    assert best.min_squared_separation == pytest.approx(127.56, abs=0.01)
    assert best.min_separation == pytest.approx(math.sqrt(best.min_squared_separation))
    assert ascent_rate(T1234, best.point) < 0          # a strict local maximum of M


def test_bad_mark_images_nearly_coincide_and_good_ones_do_not():
    """Images C and D: the (0, 0) mark's images of T1 and T2 are 1 apart, the good ones >= 11."""
    from orienter_nodes.geometry.transforms import transform_points

    def min_gap(point):
        img = transform_points(T1234, point)
        gaps = np.hypot(*(img[:, None, :] - img[None, :, :]).transpose(2, 0, 1))
        return gaps[np.triu_indices(4, 1)].min()

    assert min_gap((0.0, 0.0)) == pytest.approx(1.0)
    assert min_gap((6.15, 6.83)) > 11.0
