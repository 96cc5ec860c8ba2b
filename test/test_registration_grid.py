"""Exact placement against dense grid search on random polygons and pose sets (Rao 1993,
Sec. 3.6)."""

import math

import numpy as np
from hypothesis import given, settings, strategies as st

from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.mark_placement import distance_functions, points_in_polygon
from orienter_nodes.planning.registration import place_registration_mark
from support import random_poses, star_polygon, zoom_grid_search

GRID = 121
ZOOM_ROUNDS = 3


def grid_search(poly, poses):
    """Dense grid over the part, then ZOOM_ROUNDS finer grids around the best point."""
    return zoom_grid_search(distance_functions(poses).envelope, poly,
                            lambda pts: points_in_polygon(pts, poly), GRID, ZOOM_ROUNDS)


def distance_to_polygon(p, poly):
    a, b = poly, np.roll(poly, -1, axis=0)
    ab = b - a
    t = np.clip(((p - a) * ab).sum(axis=1) / (ab * ab).sum(axis=1), 0, 1)
    return float(np.hypot(*(a + t[:, None] * ab - p).T).min())


def check(poly, poses):
    result = place_registration_mark(poly, poses)
    grid_val, _ = grid_search(poly, poses)
    m = result.min_squared_separation
    assert m >= grid_val - 1e-9 * max(1.0, grid_val)
    p = np.array(result.point)
    assert points_in_polygon(p[None], poly)[0] or distance_to_polygon(p, poly) < 1e-9
    assert distance_functions(poses).envelope([p])[0] == m
    return result, grid_val


@settings(max_examples=60)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 12), k=st.integers(2, 6))
def test_beats_grid_search_on_star_polygons(seed, n, k):
    rng = np.random.default_rng(seed)
    check(star_polygon(rng, n), random_poses(rng, k))


@settings(max_examples=40)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 20), k=st.integers(2, 8))
def test_beats_grid_search_on_convex_polygons(seed, n, k):
    rng = np.random.default_rng(seed)
    check(random_convex_polygon(n, rng), random_poses(rng, k))


def test_is_not_just_the_grid_optimum():
    """The exact optimum is found to machine precision, not to the grid's resolution."""
    rng = np.random.default_rng(7)
    gaps = []
    for _ in range(5):
        result, grid_val = check(random_convex_polygon(10, rng), random_poses(rng, 5))
        gaps.append(result.min_squared_separation - grid_val)
    assert min(gaps) >= -1e-9 and max(gaps) < 1e-3


def test_symmetric_pose_sets_with_equal_rotations_and_lines():
    """Poses 90 degrees apart about one centre: many functions share A, so f = g are lines."""
    poses = np.array([[0, 0, q * math.pi / 2] for q in range(4)])
    square = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float) + [0.2, 0.1]
    result, _ = check(square, poses)
    # Pure rotations about the origin: the best point is the vertex farthest from it (Sec. 3.6).
    assert result.point == (1.2, 1.1)


def test_pure_translations_make_every_point_equal():
    poses = np.array([[0, 0, 1.0], [3, 0, 1.0], [0, 4, 1.0]])
    result, grid_val = check(np.array([(0, 0), (1, 0), (0, 1)], dtype=float), poses)
    assert result.min_squared_separation == grid_val == 9.0
