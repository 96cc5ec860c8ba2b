"""Diameter function (Rao 1993, Sec. 1.4.1): exactness, period, Cauchy, symmetrization, counts.

Counts: minima and kinks of an obtuse triangle and n - p = m + k (Sec. 2.1.2, Lemma 2).
"""

import math

import numpy as np
import pytest
from hypothesis import given, reject, settings, strategies as st

from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.diameter import DiameterFunction, transition_orientations
from orienter_nodes.geometry.hull import convex_hull

polygons = st.builds(
    lambda n, seed: shapes.random_convex_polygon(n, np.random.default_rng(seed)),
    st.integers(3, 12), st.integers(0, 2**32 - 1))
grid_hulls = st.lists(st.tuples(st.integers(-6, 6), st.integers(-6, 6)), min_size=3,
                      max_size=12).filter(lambda p: len({(x, y) for x, y in p}) >= 3)


def brute_width(vertices, phi):
    """y-extent of R(phi) v (docs/conventions.md), by direct projection of every vertex."""
    v = np.asarray(vertices, dtype=float)
    y = np.sin(phi)[:, None] * v[None, :, 0] + np.cos(phi)[:, None] * v[None, :, 1]
    return y.max(axis=1) - y.min(axis=1)


def grid_hull(points):
    """The hull of a grid draw; degenerate draws (no hull) are discarded, not counted as passes."""
    try:
        return convex_hull(points)
    except ValueError:
        reject()


def symmetrization(hull):
    """(P + (-P)) / 2: the zonogon with edges +-e_j / 2 sorted by direction.

    It has the ANGLES and PARTIALS of P, hence the same d (Rao 1993, Sec. 2.1.2, Thm 4).
    """
    e = np.roll(hull, -1, axis=0) - hull
    edges = np.concatenate([e, -e]) / 2.0
    edges = edges[np.argsort(np.arctan2(edges[:, 1], edges[:, 0]))]
    return np.cumsum(edges, axis=0)


PHI = np.random.default_rng(0).uniform(-10.0, 10.0, 400)


@settings(max_examples=60)
@given(polygons)
def test_exact_pieces_equal_brute_force_projection(poly):
    d = DiameterFunction(convex_hull(poly))
    np.testing.assert_allclose(d(PHI), brute_width(poly, PHI), rtol=0, atol=1e-12)


@settings(max_examples=60)
@given(grid_hulls)
def test_exact_pieces_on_degenerate_grid_polygons(points):
    d = DiameterFunction(grid_hull(points))
    np.testing.assert_allclose(d(PHI), brute_width(points, PHI), rtol=0, atol=1e-11)


@settings(max_examples=60)
@given(polygons)
def test_period_pi(poly):
    d = DiameterFunction(convex_hull(poly))
    np.testing.assert_allclose(d(PHI + math.pi), d(PHI), rtol=0, atol=1e-12)


@settings(max_examples=40)
@given(polygons)
def test_cauchy_integral_is_perimeter(poly):
    d = DiameterFunction(convex_hull(poly))
    phi = np.linspace(0.0, math.pi, 20001)
    integral = np.trapezoid(d(phi), phi)
    e = np.diff(np.vstack([poly, poly[:1]]), axis=0)
    assert integral == pytest.approx(np.hypot(*e.T).sum(), rel=1e-6)
    assert d.perimeter == pytest.approx(np.hypot(*e.T).sum(), rel=1e-12)


@settings(max_examples=60)
@given(polygons)
def test_central_symmetrization_and_reflection_have_the_same_d(poly):
    hull = convex_hull(poly)
    d = DiameterFunction(hull)
    np.testing.assert_allclose(DiameterFunction(convex_hull(symmetrization(hull)))(PHI), d(PHI),
                               rtol=0, atol=1e-12)
    np.testing.assert_allclose(DiameterFunction(convex_hull(-hull))(PHI), d(PHI), rtol=0,
                               atol=1e-12)


def local_extrema_by_dense_scan(d, samples=200_000):
    """Independent oracle for counts: strict local extrema of brute-force samples over [0, pi)."""
    phi = np.linspace(0.0, math.pi, samples, endpoint=False)
    y = brute_width(d.hull, phi)
    left, right = np.roll(y, 1), np.roll(y, -1)
    return phi[(y < left) & (y <= right)], phi[(y > left) & (y >= right)]


@settings(max_examples=25)
@given(polygons)
def test_extrema_alternate_and_match_a_dense_scan(poly):
    d = DiameterFunction(convex_hull(poly))
    mins, maxs = d.minima(), d.maxima()
    assert len(mins) == len(maxs), 'as many minima as maxima'
    assert len(mins) >= 1 and len(mins) <= len(poly), 'at least one, at most n minima'
    both = np.sort(np.concatenate([mins, maxs]))
    kinds = np.isin(both, mins)
    assert np.all(kinds[1:] != kinds[:-1]), 'minima and maxima alternate'
    scan_min, scan_max = local_extrema_by_dense_scan(d)
    assert len(scan_min) == len(mins) and len(scan_max) == len(maxs)
    np.testing.assert_allclose(scan_min, mins, atol=1e-4)
    np.testing.assert_allclose(scan_max, maxs, atol=1e-4)
    # minima are breakpoints (Rao 1993, Sec. 2.1.1, Thm 3) and d' changes sign there
    assert np.all(np.isin(mins, d.breakpoints))
    assert np.all(d.derivative(mins) > 0) and np.all(d.derivative(mins - 1e-6) < 0)


def parallel_pairs(hull):
    e = np.roll(hull, -1, axis=0) - hull
    g = np.mod(np.arctan2(e[:, 1], e[:, 0]), math.pi)
    g = np.where(g > math.pi - 1e-9, 0.0, g)
    return sum(1 for i in range(len(g)) for j in range(i + 1, len(g)) if abs(g[i] - g[j]) < 1e-9)


def test_obtuse_triangle_one_minimum_two_kinks():
    """Rao 1993, Sec. 2.1.2: an obtuse triangle has one minimum (long side flush), two kinks."""
    tri = np.array([(0.0, 0.0), (4.0, 0.0), (5.0, 1.0)])   # obtuse at (4, 0); long side 0 -> 2
    d = DiameterFunction(convex_hull(tri))
    assert len(d.minima()) == 1 and len(d.kinks()) == 2
    long_side = math.atan2(1.0, 5.0)                        # edge direction gamma
    assert d.minima()[0] == pytest.approx(math.pi - long_side)   # flush at phi = -gamma mod pi
    assert d(d.minima()[0]) == pytest.approx(4.0 * 1.0 / math.hypot(5.0, 1.0))


def test_right_triangle_legs_are_kinks_not_minima():
    """3-4-5 triangle: a leg flush has the opposite vertex over its end (Rao 1993, Sec. 1.4.4)."""
    d = DiameterFunction(convex_hull(shapes.triangle_345(1.0)))
    assert len(d.minima()) == 1 and len(d.kinks()) == 2
    assert d(d.minima()[0]) == pytest.approx(12.0 / 5.0)


@pytest.mark.parametrize('name, outline, n_minus_p', [
    ('parallelogram', [(0, 0), (3, 0), (4, 2), (1, 2)], 2),
    ('rectangle', shapes.rectangle(2.0, 1.0), 2),
    ('triangle', [(0, 0), (3, 0), (1, 2)], 3),
    ('trapezium', [(0, 0), (5, 0), (3, 2), (1, 2)], 3),
    ('(5,2)-gon', [(0, 0), (2, 0), (3, 1), (3, 1.5), (1.5, 1.5)], 3),
    ('(6,3)-gon', shapes.regular_polygon(6), 3),
    ('regular pentagon', shapes.regular_polygon(5), 5),
])
def test_lemma2_minima_plus_kinks(name, outline, n_minus_p):
    """Rao 1993, Sec. 2.1.2, Lemma 2: an (n, p)-gon has m + k = n - p."""
    hull = convex_hull(outline)
    d = DiameterFunction(hull)
    assert len(hull) - parallel_pairs(hull) == n_minus_p
    assert len(d.minima()) + len(d.kinks()) == n_minus_p


@settings(max_examples=60)
@given(grid_hulls)
def test_lemma2_on_grid_polygons(points):
    hull = grid_hull(points)
    d = DiameterFunction(hull)
    assert len(d.minima()) + len(d.kinks()) == len(hull) - parallel_pairs(hull)


@pytest.mark.parametrize('n', [3, 4, 7, 12, 64, 256])
def test_random_convex_polygon_has_exactly_n_vertices(n):
    poly = shapes.random_convex_polygon(n, np.random.default_rng(n), radius=2.0)
    assert len(convex_hull(poly)) == n
    assert np.hypot(*(poly - poly.mean(axis=0)).T).max() == pytest.approx(2.0)


def test_default_part_set():
    parts = shapes.default_part_set(0.05)
    assert list(parts) == ['rectangle_2to1', 'triangle_345', 'l_shape', 'isosceles_trapezoid',
                           'regular_triangle', 'square', 'regular_pentagon', 'regular_hexagon',
                           'random_12gon']
    hull_sizes = {name: len(convex_hull(p)) for name, p in parts.items()}
    assert hull_sizes == {'rectangle_2to1': 4, 'triangle_345': 3, 'l_shape': 5,
                          'isosceles_trapezoid': 4, 'regular_triangle': 3, 'square': 4,
                          'regular_pentagon': 5, 'regular_hexagon': 6, 'random_12gon': 12}
    for outline in parts.values():
        assert 0.02 <= np.ptp(outline, axis=0).max() <= 0.05
    again = shapes.default_part_set(0.05)['random_12gon']
    np.testing.assert_array_equal(parts['random_12gon'], again)


# ------------------------------------------------------------------ within a length tolerance
def placed(outline, theta, offset, float32=True):
    """The outline rotated by theta and moved by ``offset``, rounded as a Point32 outline."""
    c, s = math.cos(theta), math.sin(theta)
    v = np.asarray(outline, dtype=float) @ np.array([[c, s], [-s, c]]) + np.asarray(offset)
    return v.astype(np.float32).astype(float) if float32 else v


def sequential_breakpoints(gamma, tol):
    """``transition_orientations``'s rule written out member by member (the oracle)."""
    phi = np.mod(-gamma, math.pi)
    phi[phi > math.pi - 1e-9] = 0.0
    order = np.lexsort((tol, phi))
    phi, tol = phi[order].tolist(), tol[order].tolist()
    groups, rep = [[0]], 0
    for i in range(1, len(phi)):
        if (phi[i] - phi[i - 1] > max(1e-9, tol[i] + tol[i - 1])
                or phi[i] - phi[rep] > max(1e-9, tol[rep] + tol[i])):
            groups.append([])
            rep = i
        groups[-1].append(i)
    if len(groups) > 1 and all(phi[0] + math.pi - phi[i] <= max(1e-9, tol[0] + tol[i])
                               for i in groups[-1]):
        groups[0] += groups.pop()
    return [phi[g[0]] for g in groups]


@settings(max_examples=300)
@given(st.lists(st.floats(-4.0, 4.0), min_size=3, max_size=40),
       st.lists(st.sampled_from([0.0, 1e-6, 1e-4, 1e-3]), min_size=40, max_size=40),
       st.lists(st.floats(-3e-3, 3e-3), min_size=40, max_size=40))
def test_breakpoints_follow_the_merging_rule(directions, tolerances, jitter):
    """Clusters of nearly parallel directions (each direction repeated with a jitter)."""
    gamma = np.concatenate([directions, np.asarray(directions) + jitter[:len(directions)]])
    tol = np.asarray(tolerances[:len(directions)] * 2)
    breakpoints, breakpoint_tol, edge = transition_orientations(gamma, tol)
    np.testing.assert_array_equal(breakpoints, sequential_breakpoints(gamma, tol))
    assert len(breakpoint_tol) == len(breakpoints)
    assert set(edge.tolist()) == set(range(len(breakpoints)))
    assert np.all(breakpoint_tol[edge] >= tol), 'each member within its breakpoint tolerance'


@pytest.mark.parametrize('k', range(3, 25))
def test_rounded_regular_polygons_keep_their_extrema(k):
    """At any pose and rounded to float32, a regular k-gon's d has the k (k odd) or k / 2
    minima of the exact one, as many maxima, and no two extrema closer than 1e-4 rad."""
    rng = np.random.default_rng(k)
    exact = DiameterFunction(convex_hull(shapes.regular_polygon(k, 0.02)))
    for _ in range(20):
        outline = placed(shapes.regular_polygon(k, 0.02), rng.uniform(0, 2 * math.pi),
                         rng.uniform(-1.0, 1.0, 2))
        d = DiameterFunction(convex_hull(outline), length_tol=1e-6)
        assert len(d.minima()) == len(exact.minima()) == len(d.maxima())
        both = np.sort(np.concatenate([d.minima(), d.maxima()]))
        assert np.diff(np.append(both, both[0] + math.pi)).min() > 1e-4
        assert len(d.breakpoints) == len(exact.breakpoints)


def test_right_angle_under_rounding_stays_a_kink():
    """The legs of a 3-4-5 triangle are kinks (the opposite vertex over the leg's end, Rao
    1993, Sec. 1.4.4); rounding turns that slope into +-1e-7, which the length tolerance reads
    as zero again."""
    rng = np.random.default_rng(5)
    for _ in range(50):
        outline = placed(shapes.triangle_345(0.008), rng.uniform(0, 2 * math.pi),
                         rng.uniform(-1.0, 1.0, 2))
        d = DiameterFunction(convex_hull(outline), length_tol=1e-6)
        assert len(d.minima()) == 1 and len(d.kinks()) == 2


def test_short_edge_does_not_merge_distinct_directions():
    """A chamfer far below the length tolerance joins one neighbour's breakpoint; the square's
    two directions stay two breakpoints and its two minima stay."""
    s = shapes.regular_polygon(4, 0.02, math.pi / 4)
    for cut in (1e-9, 1e-8, 1e-7):
        chamfered = np.array([s[0] + [0.0, cut], s[0] - [cut, 0.0], s[1], s[2], s[3]])
        d = DiameterFunction(convex_hull(chamfered), length_tol=1e-6)
        assert len(d.breakpoints) == 2 and len(d.minima()) == 2
