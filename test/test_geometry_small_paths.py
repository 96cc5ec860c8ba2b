"""The plain-Python fast paths for small inputs give the vectorised code's results bit for bit.

``convex_hull`` hands inputs of at most ``_SMALL_INPUT_POINTS`` points to ``hull_small``, and
``DiameterFunction`` hulls of at most ``_SMALL_HULL_VERTICES`` vertices to ``diameter_small``.
Each test computes the same thing both ways (the threshold set to 0 forces the vectorised path)
on degenerate and random inputs, and requires identical arrays, signs of zero included.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import diameter, hull, shapes
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.hull import convex_hull

grid_points = st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=1,
                       max_size=40)


def hull_both_ways(points, monkeypatch):
    """(result of the small path, result of the vectorised path): an array or the error text."""
    out = []
    for threshold in (hull._SMALL_INPUT_POINTS, 0):
        monkeypatch.setattr(hull, '_SMALL_INPUT_POINTS', threshold)
        try:
            out.append(convex_hull(points))
        except InputError as exc:
            out.append(str(exc))
    return out


def assert_identical(a, b):
    if isinstance(a, str) or isinstance(b, str):
        assert a == b
        return
    assert a.dtype == b.dtype and a.shape == b.shape
    assert np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b))


@settings(max_examples=150)
@given(grid_points, st.sampled_from([1.0, 1e-3, -1.0]), st.booleans())
def test_small_hull_equals_vectorised_hull_on_grids(points, scale, jitter):
    """Grids have repeats, collinear runs and zero-area inputs; a 1e-14 jitter sits at the
    collinearity tolerance."""
    pts = np.array(points, dtype=float) * scale
    if jitter:
        pts[::3, 1] += 1e-14
    with pytest.MonkeyPatch.context() as monkeypatch:
        small, vectorised = hull_both_ways(pts, monkeypatch)
    assert_identical(small, vectorised)


@pytest.mark.parametrize('seed', range(40))
def test_small_hull_equals_vectorised_hull_on_random_outlines(seed, monkeypatch):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, hull._SMALL_INPUT_POINTS + 1))
    for pts in (rng.random((n, 2)),
                shapes.random_convex_polygon(n, rng, 0.03).astype(np.float32).astype(float),
                np.concatenate([rng.random((n // 2 + 1, 2))] * 2)[:n] * -0.0):
        small, vectorised = hull_both_ways(pts, monkeypatch)
        assert_identical(small, vectorised)


def test_small_hull_equals_vectorised_hull_with_few_passes(monkeypatch):
    """With the pass limit at 0 and 1 both paths run the sequential fallback loop."""
    rng = np.random.default_rng(7)
    for passes in (0, 1):
        monkeypatch.setattr(hull, '_MAX_VECTOR_PASSES', passes)
        for _ in range(20):
            pts = rng.integers(-4, 5, size=(30, 2)).astype(float)
            small, vectorised = hull_both_ways(pts, monkeypatch)
            assert_identical(small, vectorised)


def diameter_both_ways(h, monkeypatch):
    out = []
    for threshold in (diameter._SMALL_HULL_VERTICES, 0):
        monkeypatch.setattr(diameter, '_SMALL_HULL_VERTICES', threshold)
        out.append(DiameterFunction(h))
    return out


@pytest.mark.parametrize('seed', range(30))
def test_small_diameter_equals_vectorised_diameter(seed, monkeypatch):
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(3, diameter._SMALL_HULL_VERTICES + 1))
    hulls = [shapes.random_convex_polygon(n, rng),
             convex_hull(shapes.random_convex_polygon(n, rng, 0.03).astype(np.float32)),
             shapes.regular_polygon(min(n, 12), 0.02, float(rng.random())),
             shapes.rectangle(2.0, 1.0), shapes.triangle_345(), convex_hull(shapes.l_shape())]
    phi = np.linspace(-7.0, 7.0, 101)
    for h in hulls:
        small, vectorised = diameter_both_ways(h, monkeypatch)
        for name in ('breakpoints', 'pairs', 'chords', '_piece_ends', '_is_minimum', '_minima',
                     '_maxima'):
            assert_identical(getattr(small, name), getattr(vectorised, name))
        assert small.perimeter == vectorised.perimeter
        assert_identical(small(phi), vectorised(phi))
