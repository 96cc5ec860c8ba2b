"""Printed marks: exact placement over the outline eroded by the mark radius (Rao 1993,
Sec. 3.6)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.mark_placement import distance_functions, points_in_polygon
from orienter_nodes.planning.registration import place_registration_mark
from support import random_poses, star_polygon, zoom_grid_search

GRID = 101
ZOOM_ROUNDS = 3
FEASIBLE_RTOL = 1e-8
"""The returned centre may sit this far (relative to the part size) inside the inset band."""


def edge_distance(points, poly):
    """Brute-force distance of each point to the polygon's edges (independent of the core)."""
    out = np.full(len(points), np.inf)
    for a, b in zip(poly, np.roll(poly, -1, axis=0)):
        ab = b - a
        t = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        out = np.minimum(out, np.hypot(*(a + t[:, None] * ab - points).T))
    return out


def feasible(points, poly, inset):
    return points_in_polygon(points, poly) & (edge_distance(points, poly) >= inset)


def grid_search(poly, poses, inset):
    """Dense grid restricted to the eroded part, then finer zooms around the best point."""
    return zoom_grid_search(distance_functions(poses).envelope, poly,
                            lambda pts: feasible(pts, poly, inset), GRID, ZOOM_ROUNDS)


def check(poly, poses, inset):
    grid_val, grid_pt = grid_search(poly, poses, inset)
    if grid_pt is None:            # the grid found no feasible point: too thin, maybe empty
        try:
            result = place_registration_mark(poly, poses, inset=inset)
        except InputError as exc:
            assert 'does not fit' in str(exc)
            return None
    else:
        result = place_registration_mark(poly, poses, inset=inset)
    p = np.array(result.point)
    size = float(np.ptp(poly, axis=0).max())
    assert points_in_polygon(p[None], poly)[0]
    assert edge_distance(p[None], poly)[0] >= inset - FEASIBLE_RTOL * size
    m = result.min_squared_separation
    assert m >= grid_val - 1e-9 * max(1.0, abs(grid_val))
    assert distance_functions(poses).envelope([p])[0] == m
    return result, grid_val


@settings(max_examples=50)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 12), k=st.integers(2, 6),
       share=st.floats(0.02, 0.3))
def test_beats_restricted_grid_search_on_star_polygons(seed, n, k, share):
    rng = np.random.default_rng(seed)
    check(star_polygon(rng, n, r_min=0.4), random_poses(rng, k), share * 0.5)


@settings(max_examples=40)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 20), k=st.integers(2, 8),
       share=st.floats(0.02, 0.4))
def test_beats_restricted_grid_search_on_convex_polygons(seed, n, k, share):
    rng = np.random.default_rng(seed)
    poly = random_convex_polygon(n, rng)
    check(poly, random_poses(rng, k), share * 0.5 * float(np.ptp(poly, axis=0).min()))


L_SHAPE = np.array([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)], dtype=float)


def test_mark_clears_a_reflex_corner_by_the_inset():
    """Pure rotations about the reflex corner of an L: the mark stays >= inset from it."""
    poses = np.array([[0, 0, 0.0], [0, 0, 2.0], [0, 0, 4.0]])
    shifted = L_SHAPE - (1.0, 1.0)          # the reflex vertex at the rotation centre
    result, _ = check(shifted, poses, 0.3)
    assert np.hypot(*result.point) >= 0.3 - 1e-9


def arc_case(seed):
    """Star polygon, poses and inset drawn as in the search that found optima on reflex arcs."""
    rng = np.random.default_rng(seed)
    n, k, inset = int(rng.integers(4, 10)), int(rng.integers(3, 6)), float(rng.uniform(0.05, 0.2))
    return star_polygon(rng, n, r_min=0.4), random_poses(rng, k), inset


@pytest.mark.parametrize('seed', [13, 197, 826])
def test_optima_on_reflex_arcs_need_the_arc_crossings(seed, monkeypatch):
    """These optima lie where two distance functions cross on an arc around a reflex vertex:
    the exact answer beats the grid, and without the arc candidates the grid wins."""
    poly, poses, inset = arc_case(seed)
    result, grid_val = check(poly, poses, inset)
    size = float(np.ptp(poly, axis=0).max())
    assert abs(edge_distance(np.array([result.point]), poly)[0] - inset) < 1e-9 * size
    from orienter_nodes.planning import registration
    monkeypatch.setattr(registration, '_circle_candidates', lambda *args: np.empty((0, 2)))
    without = place_registration_mark(poly, poses, inset=inset).min_squared_separation
    assert without < grid_val - 1e-6 * grid_val


def test_mark_stays_off_the_vertex_it_would_sit_on():
    poses = np.array([[0, 0, q * math.pi / 2] for q in range(4)])
    square = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float) + [0.2, 0.1]
    assert place_registration_mark(square, poses).point == (1.2, 1.1)     # a vertex
    result, _ = check(square, poses, 0.25)
    assert result.point == pytest.approx((0.95, 0.85), abs=1e-12)       # the eroded corner


def test_zero_inset_is_the_point_mark():
    rng = np.random.default_rng(3)
    poly, poses = star_polygon(rng, 9, r_min=0.4), random_poses(rng, 5)
    a = place_registration_mark(poly, poses)
    b = place_registration_mark(poly, poses, inset=0.0)
    assert a.point == b.point and a.min_separation == b.min_separation


def test_rod_is_shortened_by_the_inset():
    poses = np.array([[0, 0, 0.0], [0, 0, math.pi / 3], [0.1, 0, math.pi]])
    rod = np.array([(0.0, 0.0), (1.0, 0.0)])
    result = place_registration_mark(rod, poses, inset=0.2)
    assert 0.2 - 1e-12 <= result.point[0] <= 0.8 + 1e-12 and result.point[1] == 0.0
    with pytest.raises(InputError, match='twice'):
        place_registration_mark(rod, poses, inset=0.5)


def test_refusals():
    poses = np.array([[0, 0, 0.0], [0, 0, 1.0]])
    square = np.array([(0, 0), (1, 0), (1, 1), (0, 1)], dtype=float)
    with pytest.raises(InputError, match='does not fit'):
        place_registration_mark(square, poses, inset=0.51)
    for bad in (-0.1, math.nan, math.inf, '0.1'):
        with pytest.raises(InputError, match='inset'):
            place_registration_mark(square, poses, inset=bad)
    assert place_registration_mark(square, poses, inset=0.5).point == pytest.approx((0.5, 0.5))
