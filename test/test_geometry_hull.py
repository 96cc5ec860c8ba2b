"""Convex hull: correctness against a reference monotone chain, every refusal and its reason."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.hull import convex_hull, minimum_width, polygon_area


def reference_hull(points):
    """Textbook Andrew monotone chain in pure Python, strict turns (exact on integer input)."""
    pts = sorted(set(map(tuple, points)))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    return half(pts)[:-1] + half(pts[::-1])[:-1]


def assert_convex_ccw(hull):
    e = np.roll(hull, -1, axis=0) - hull
    turns = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
    assert np.all(turns > 0), 'every vertex turns strictly left'


grid_points = st.lists(st.tuples(st.integers(-8, 8), st.integers(-8, 8)), min_size=3, max_size=40)


@given(grid_points)
def test_hull_matches_reference_on_integer_points(points):
    expected = reference_hull(points)
    if len(expected) < 3:
        with pytest.raises(InputError):
            convex_hull(points)
        return
    hull = convex_hull(points)
    assert_convex_ccw(hull)
    assert sorted(map(tuple, hull.tolist())) == sorted(expected)
    assert tuple(hull[0]) == min(expected)


@pytest.mark.parametrize('n_points', [100, 5000, 100_000])
def test_hull_of_random_cloud_contains_every_point(n_points):
    pts = np.random.default_rng(n_points).normal(size=(n_points, 2))
    hull = convex_hull(pts)
    assert_convex_ccw(hull)
    e = np.roll(hull, -1, axis=0) - hull
    rel = pts[:, None, :] - hull[None, :, :]
    cross = e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0]
    assert cross.min() >= -1e-12
    hull_set = {tuple(p) for p in hull.tolist()}
    assert hull_set <= {tuple(p) for p in pts.tolist()}, 'hull vertices are input points'


def test_non_convex_outline_gives_its_hull():
    hull = convex_hull(shapes.l_shape(3.0, 3.0, 1.0))
    assert len(hull) == 5
    assert polygon_area(hull) == pytest.approx(9.0 - 0.5 * 2.0 * 2.0)


def test_collinear_and_repeated_vertices_are_removed():
    square = [(0, 0), (1, 0), (2, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2), (0, 1), (0, 0)]
    hull = convex_hull(square)
    assert sorted(map(tuple, hull.tolist())) == [(0, 0), (0, 2), (2, 0), (2, 2)]


def test_nearly_doubled_corner_keeps_one_copy():
    pts = np.array([(0, 0), (1, 0), (1, 1), (1 + 1e-12, 1 + 1e-12), (0, 1)], dtype=float)
    assert len(convex_hull(pts)) == 4


def test_hull_is_scale_free():
    pts = np.random.default_rng(3).random((200, 2))
    assert len(convex_hull(pts * 1e-4)) == len(convex_hull(pts)) == len(convex_hull(pts * 1e4))


@pytest.mark.parametrize('points, reason', [
    ([(0, 0), (1, float('nan')), (0, 1)], 'not finite'),
    ([(0, 0), (1, float('inf')), (0, 1)], 'not finite'),
    ([0.0, 1.0, 2.0], 'shape (n, 2)'),
    ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], 'shape (n, 2)'),
    ([(0, 0), (1,), (0, 1)], 'could not be read as numbers'),
    ([('a', 'b'), (1, 0), (0, 1)], 'could not be read as numbers'),
    ([], 'shape (n, 2)'),
    (np.zeros((0, 2)), 'only 0 point(s)'),
    ([(0, 0), (1, 1)], 'only 2 point(s)'),
    ([(0, 0), (1, 1), (0, 0), (1, 1)], 'only 2 distinct'),
    ([(0, 0), (0, 0), (0, 0)], 'only 1 distinct'),
    ([(0, 0), (1, 1), (2, 2), (3, 3)], 'lie on one line'),
    ([(0, 0), (1, 1e-13), (2, 0), (3, -1e-13)], 'lie on one line'),
])
def test_convex_hull_refusals(points, reason):
    with pytest.raises(InputError) as info:
        convex_hull(points)
    assert reason in str(info.value)


def test_too_many_points_is_refused_before_any_work():
    with pytest.raises(InputError, match='at most 10 are allowed'):
        convex_hull(np.zeros((11, 2)), max_points=10)


def test_too_many_hull_vertices_is_refused():
    with pytest.raises(InputError, match='has 40 vertices; at most 32'):
        convex_hull(shapes.regular_polygon(40), max_vertices=32)
    assert len(convex_hull(shapes.regular_polygon(32), max_vertices=32)) == 32


@pytest.mark.parametrize('kw', [{'max_points': 2}, {'max_vertices': 'many'}])
def test_bad_bounds_are_refused(kw):
    with pytest.raises(InputError, match='must be an integer >= 3'):
        convex_hull(shapes.regular_polygon(5), **kw)


def brute_force_width(hull):
    """Smallest, over the edges, of the farthest vertex's distance from the edge's line."""
    edges = np.roll(hull, -1, axis=0) - hull
    rel = hull[None, :, :] - hull[:, None, :]
    heights = (edges[:, None, 0] * rel[..., 1] - edges[:, None, 1] * rel[..., 0]) \
        / np.hypot(edges[:, 0], edges[:, 1])[:, None]
    return float(heights.max(axis=1).min())


@given(st.integers(0, 2 ** 32 - 1), st.integers(3, 60), st.floats(1e-4, 1e3))
def test_minimum_width_is_the_narrowest_edge_flush_slab(seed, n, scale):
    rng = np.random.default_rng(seed)
    aspect = np.array([1.0, rng.uniform(1e-3, 1.0)])
    hull = convex_hull(rng.normal(size=(n, 2)) * aspect * scale)
    assert minimum_width(hull) == pytest.approx(brute_force_width(hull), rel=1e-9)


def test_minimum_width_of_known_shapes():
    assert minimum_width(convex_hull(shapes.rectangle(0.04, 0.02))) == pytest.approx(0.02)
    assert minimum_width(convex_hull(shapes.triangle_345(1.0))) == pytest.approx(2.4)
    assert minimum_width(convex_hull(shapes.regular_polygon(6, 1.0))) == pytest.approx(
        np.sqrt(3))


@pytest.mark.parametrize('points, width', [
    (((0.0, 0.0), (0.03, 0.0), (0.03, 1e-9), (0.0, 1e-9)), 1e-9),               # a sliver
    (np.asarray(((0.0, 0.0), (0.1, 0.07), (0.3, 0.21), (0.2, 0.14)), np.float32), 7e-9),
])
def test_parts_thinner_than_min_width_are_refused_naming_both_widths(points, width):
    """Collinear points that float32 rounding makes barely non-collinear have a hull, but not
    one parallel jaws can hold."""
    hull = convex_hull(np.asarray(points, dtype=np.float64))
    assert minimum_width(hull) == pytest.approx(width, rel=0.1)
    with pytest.raises(InputError, match=r'only \S+ m wide .* minimum part width 0.001 m'):
        convex_hull(np.asarray(points, dtype=np.float64), min_width=1e-3)


def test_min_width_accepts_parts_at_the_limit():
    rect = shapes.rectangle(0.04, 0.001)
    assert len(convex_hull(rect, min_width=0.001 * (1 - 1e-12))) == 4
    with pytest.raises(InputError, match='minimum part width'):
        convex_hull(rect, min_width=0.0011)
