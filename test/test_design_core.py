"""The cell designer's core (planning/design): orientation classes and grasp quality (Rao 1993,
Secs. 1.4.2-1.4.3), valid diameter functions (Thm 3) and their recovery (App. A.3, Eq. A.6),
polygons with a given d (central symmetrisation; Thm 5, Figs. 2.3-2.4; Thm 6, Fig. 2.5) and
Lemma 2 on random (n, p)-gons.

Parts are drawn at random rotations, offsets and scales; "the same d" is checked twice: on a
dense sample of orientations and by the recognition planner's exact Theorem 4 groups.
"""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.gp_diameter import gp_diameter_function, MonotoneRun
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import pie
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.planning.design.consistent_parts import (
    central_symmetrisation, quadrilateral_to_octagon, reversed_edges, triangle_to_hexagon)
from orienter_nodes.planning.design.diameter_data import (
    breakpoint_values, recover_values, slope_jumps, validity)
from orienter_nodes.planning.design.orientation_classes import (
    classify, grasp_qualities, optimal_grasp_orientations, orientation_classes,
    OrientationClass as C, polygon_runs)
from orienter_nodes.planning.recognition.twins import edge_data, true_twin_groups
from orienter_nodes.planning.step_ramp import squeeze_function

SEEDS = range(12)
DENSE = np.linspace(0.0, math.pi, 2001)


def placed(points, rng):
    """``points`` turned, moved and scaled at random (a part as the cell may see it)."""
    t = rng.uniform(0.0, 2.0 * math.pi)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    return rng.uniform(0.01, 5.0) * np.asarray(points) @ rot.T + rng.uniform(-3.0, 3.0, 2)


def random_part(rng, n=None):
    return placed(shapes.random_convex_polygon(n or int(rng.integers(3, 13)), rng), rng)


def assert_same_d(p, q):
    """p and q have one diameter function: sampled, and as Theorem 4's exact group."""
    dp, dq = DiameterFunction(convex_hull(p)), DiameterFunction(convex_hull(q))
    scale = dp(DENSE).max()
    assert np.max(np.abs(dp(DENSE) - dq(DENSE))) <= 1e-9 * scale
    groups = true_twin_groups(['p', 'q'], [convex_hull(p), convex_hull(q)])
    assert [g.parts for g in groups] == [('p', 'q')]


# ------------------------------------------------------------ Secs. 1.4.2-1.4.3: classes
@pytest.mark.parametrize('seed', SEEDS)
def test_polygon_classes_follow_d_and_its_rotation(seed):
    rng = np.random.default_rng(seed)
    hull = convex_hull(random_part(rng))
    d = DiameterFunction(hull)
    regions = orientation_classes(polygon_runs(d))
    kinds = {r.kind for r in regions}
    assert kinds <= {C.STABLE, C.UNSTABLE_EQUILIBRIUM, C.UNSTABLE}      # no ramps (Fig. 1.5)
    step = 1e-6
    for r in regions:
        if r.is_point:
            left, right = d(r.start - step) - d(r.start), d(r.start + step) - d(r.start)
            sign = {C.STABLE: 1.0, C.UNSTABLE_EQUILIBRIUM: -1.0}[r.kind]
            assert sign * left > 0 and sign * right > 0
        else:
            change = np.diff(d(np.linspace(r.start, r.end, 7)[1:-1]))
            assert np.all(change > 0.0) or np.all(change < 0.0)        # monotone: unstable
    stable = sorted(r.start % math.pi for r in regions if r.kind is C.STABLE)
    np.testing.assert_allclose(stable, d.minima(), atol=1e-12)
    # Turning the part by rho turns its classes by -rho (d_turned(phi) = d(phi + rho)).
    rho = rng.uniform(0.0, math.pi)
    turned = hull @ np.array([[math.cos(rho), math.sin(rho)], [-math.sin(rho), math.cos(rho)]])
    regions_turned = orientation_classes(polygon_runs(DiameterFunction(turned)))
    for phi in rng.uniform(0.0, math.pi, 50):
        assert classify(regions_turned, phi - rho) is classify(regions, phi)


def test_right_triangle_legs_are_unstable():
    """Sec. 1.4.4, Lemma 1: a leg of a right triangle flush, the opposite vertex over its end,
    is unilaterally unstable: no equilibrium; the hypotenuse flush is the one stable class."""
    hull = convex_hull(shapes.triangle_345())
    d = DiameterFunction(hull)
    regions = orientation_classes(polygon_runs(d))
    edges = np.roll(hull, -1, axis=0) - hull
    flush = np.mod(-np.arctan2(edges[:, 1], edges[:, 0]), math.pi)
    length = np.hypot(edges[:, 0], edges[:, 1])
    kinds = [classify(regions, phi, tol=1e-9) for phi in flush]
    assert kinds[int(np.argmax(length))] is C.STABLE
    assert sorted(k.value for k in kinds) == ['stable', 'unstable', 'unstable']


def test_pie_classes_and_quality_e14():
    """The pie of Rao 1993, Figs. 3.6, 3.9 (radius 5, half-angle 20 deg): a 40-deg ramp with
    the apex against the arc, two steps, stable side-flush orientations of d = R sin 40 deg,
    20 deg from the maximum between the steps."""
    runs = gp_diameter_function(gp_convex_hull(pie(5.0, math.radians(20.0)))).monotone_runs()
    regions = orientation_classes(runs)
    count = {k: sum(r.kind is k for r in regions if r.is_point) for k in C}
    assert count[C.STABLE] == 2 and count[C.UNSTABLE_EQUILIBRIUM] == 1
    assert count[C.SEMIUNSTABLE] == 2 and count[C.SEMISTABLE] == 0
    neutral = [r for r in regions if r.kind is C.NEUTRAL]
    assert len(neutral) == 1
    assert math.degrees(neutral[0].end - neutral[0].start) == pytest.approx(40.0)
    for q in grasp_qualities(runs):
        assert math.degrees(q.quality) == pytest.approx(20.0)


@pytest.mark.parametrize('seed', SEEDS)
def test_pie_quality_is_its_half_angle(seed):
    """For a thin pie (half-angle a < 30 deg) the runs are a ramp of 2a, falls of 90 - 2a and
    rises of a, so both stable orientations have quality a."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(math.radians(5.0), math.radians(28.0))
    part = pie(rng.uniform(0.01, 2.0), a)
    turned = GPPart.from_bulges(placed(part.vertices, rng), part.bulges)
    d = gp_diameter_function(gp_convex_hull(turned))
    qualities = grasp_qualities(d.monotone_runs())
    assert len(qualities) == 2
    for q in qualities:
        assert q.quality == pytest.approx(a, abs=1e-9)
        assert classify(orientation_classes(d.monotone_runs()), q.orientation) is C.STABLE


def test_semistable_rows_of_the_sign_table():
    """A fall into a flat region and a flat region into a rise are semistable (Sec. 1.4.2)."""
    runs = [MonotoneRun(0.0, 1.0, -1), MonotoneRun(1.0, 2.0, 0), MonotoneRun(2.0, math.pi, 1)]
    regions = orientation_classes(runs)
    assert [classify(regions, phi) for phi in (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)] == [
        C.UNSTABLE_EQUILIBRIUM, C.UNSTABLE, C.SEMISTABLE, C.NEUTRAL, C.SEMISTABLE, C.UNSTABLE]
    assert grasp_qualities(runs) == []


@pytest.mark.parametrize('seed', SEEDS)
def test_quality_is_distance_to_nearest_maximum(seed):
    rng = np.random.default_rng(seed)
    d = DiameterFunction(convex_hull(random_part(rng)))
    maxima = d.maxima()
    for q in grasp_qualities(polygon_runs(d)):
        gap = np.abs((maxima - q.orientation + 0.5 * math.pi) % math.pi - 0.5 * math.pi)
        assert q.quality == pytest.approx(gap.min(), abs=1e-12)


@pytest.mark.parametrize('k', range(3, 9))
def test_optimal_grasp_orientations_are_two_pi_over_t(k):
    """Sec. 1.4.3: there are 2 pi / T optimal grasp orientations, T the period of Gamma."""
    rng = np.random.default_rng(k)
    for outline in (shapes.regular_polygon(k), shapes.random_convex_polygon(k, rng)):
        part = placed(outline, rng)
        gamma, d = squeeze_function(GPPart.from_bulges(part))
        best = optimal_grasp_orientations(polygon_runs(d), tol=1e-9)
        assert len(best) == round(2.0 * math.pi / gamma.period)
        spacing = np.diff(np.append(best, best[0] + 2.0 * math.pi))
        np.testing.assert_allclose(spacing, gamma.period, atol=1e-9)


# ------------------------------------------------------------ Thm 3, Lemma 3, Eq. A.6
@pytest.mark.parametrize('seed', SEEDS)
def test_polygon_diameter_functions_are_valid(seed):
    rng = np.random.default_rng(seed)
    for part in (random_part(rng), random_part(rng).astype(np.float32).astype(np.float64)):
        hull = convex_hull(part)
        b, v = breakpoint_values(DiameterFunction(hull))
        assert validity(b, v).valid
        # Lemma 3: the slope jumps are PARTIALS, the edge lengths flush at each breakpoint.
        np.testing.assert_allclose(np.sort(slope_jumps(b, v)),
                                   np.sort(edge_data(hull).partials), rtol=1e-9)


@pytest.mark.parametrize('seed', SEEDS)
def test_spiked_or_nonpositive_functions_are_invalid(seed):
    rng = np.random.default_rng(seed)
    b, v = breakpoint_values(DiameterFunction(convex_hull(random_part(rng, n=8))))
    gaps = np.diff(np.append(b, b[0] + math.pi))
    narrow = np.flatnonzero((gaps < 0.45 * math.pi) & (np.roll(gaps, 1) < 0.45 * math.pi))
    j = int(rng.choice(narrow))
    spiked = v.copy()
    spiked[j] = 2.0 * max(v[j - 1] / math.cos(gaps[j - 1]),
                          v[(j + 1) % len(v)] / math.cos(gaps[j]))
    verdict = validity(b, spiked)
    assert not verdict.valid and any('maxima' in r for r in verdict.reasons)
    lowered = v.copy()
    lowered[j] = -lowered[j]
    assert not validity(b, lowered).valid
    with pytest.raises(InputError):
        central_symmetrisation(b, spiked)


@pytest.mark.parametrize('seed', SEEDS)
def test_a6_recovers_d_from_angles_and_partials(seed):
    rng = np.random.default_rng(seed)
    hull = convex_hull(random_part(rng))
    d = DiameterFunction(hull)
    data = edge_data(hull)
    flush = np.mod(-data.angles, math.pi)            # an edge at angle gamma is flush at -gamma
    flush[flush > math.pi - 1e-12] = 0.0
    order = np.argsort(flush)
    values = recover_values(flush[order], data.partials[order])
    np.testing.assert_allclose(values, d(flush[order]), rtol=0.0, atol=1e-9 * d(DENSE).max())


# ------------------------------------------------------------ Thm 3 "if", Thm 5, Thm 6
@pytest.mark.parametrize('seed', SEEDS)
def test_central_symmetrisation_has_exactly_the_given_d(seed):
    rng = np.random.default_rng(seed)
    part = random_part(rng)
    b, v = breakpoint_values(DiameterFunction(convex_hull(part)))
    built = central_symmetrisation(b, v)
    np.testing.assert_allclose(built, -built[np.r_[len(b):2 * len(b), 0:len(b)]], atol=1e-9)
    assert_same_d(part, built)
    b2, v2 = breakpoint_values(DiameterFunction(convex_hull(built)))
    np.testing.assert_allclose(b2, b, atol=1e-12)
    np.testing.assert_allclose(v2, v, rtol=1e-9)


@pytest.mark.parametrize('seed', SEEDS)
def test_e4_triangle_and_hexagon_bdecgf(seed):
    rng = np.random.default_rng(seed)
    triangle = random_part(rng, n=3)
    hexagon = triangle_to_hexagon(triangle, rng.uniform(0.01, 0.99))
    assert len(convex_hull(hexagon)) == 6
    assert_same_d(triangle, hexagon)


@pytest.mark.parametrize('seed', SEEDS)
def test_quadrilateral_and_octagon(seed):
    rng = np.random.default_rng(seed)
    quad = random_part(rng, n=4)
    built = [quadrilateral_to_octagon(quad, 0.5, 0.5)]
    for x, y in rng.uniform(0.05, 0.95, (6, 2)):
        try:
            built.append(quadrilateral_to_octagon(quad, x, y))
        except InputError:
            continue                        # p or q outside (0, 1) for this draw
    for octagon in built:
        assert len(convex_hull(octagon)) == 8
        assert_same_d(quad, octagon)


def test_e5_two_minimal_hexagons():
    """Rao 1993, Thm 6, Fig. 2.5 (our reading of its two unlabelled vertices): Q is P with the
    zero-sum edges (1, -1), (3, 2), (-4, -1) reversed; both minimal, not congruent, one d."""
    p = np.array([(-4, 9), (-1, 1), (0, 0), (3, 2), (7, 7), (0, 10)], dtype=float)
    q = np.array([(-3, 8), (0, 0), (4, 1), (8, 6), (7, 7), (0, 10)], dtype=float)
    edges = np.roll(convex_hull(p), -1, axis=0) - convex_hull(p)
    triangle = [i for i, e in enumerate(edges.tolist()) if e in ([1, -1], [3, 2], [-4, -1])]
    assert len(triangle) == 3
    built = reversed_edges(convex_hull(p), triangle)
    hull_q = convex_hull(q)
    assert len(built) == 6
    np.testing.assert_allclose(np.sort(built - built.mean(0), axis=0),
                               np.sort(hull_q - hull_q.mean(0), axis=0), atol=1e-12)
    rng = np.random.default_rng(5)
    pp, qq = np.split(placed(np.vstack((p, q)), rng), 2)       # one placement for both
    for part in (pp, qq):
        assert len(DiameterFunction(convex_hull(part)).breakpoints) == 6    # no parallel edges
    assert_same_d(pp, qq)
    dist = [np.sort(np.hypot(*(h[:, None] - h[None]).transpose(2, 0, 1)).ravel())
            for h in (p, q)]
    assert np.max(np.abs(dist[0] - dist[1])) > 0.1                          # not congruent


def test_constructions_refuse_bad_input():
    tri = shapes.triangle_345()
    for x in (0.0, 1.0, float('nan')):
        with pytest.raises(InputError):
            triangle_to_hexagon(tri, x)
    with pytest.raises(InputError):
        triangle_to_hexagon(np.zeros((3, 2)), 0.5)
    with pytest.raises(InputError):
        recover_values([0.0, 0.0, 1.0], [1.0, 1.0, 1.0])
    with pytest.raises(InputError):
        reversed_edges(tri, [0])                          # one edge does not sum to zero


# ------------------------------------------------------------ Lemma 2
def random_np_gon(n, p, rng):
    """A random convex polygon with n sides of which p pairs are parallel: n - p distinct
    directions mod pi, p of them used in both senses, closed by lengthening the two edges whose
    directions bracket the missing vector."""
    while True:
        theta = np.sort(rng.uniform(0.0, math.pi, n - p))
        paired = rng.permutation(n - p) < p
        sense = rng.integers(0, 2, n - p) * math.pi
        direction = np.concatenate((theta + np.where(paired, 0.0, sense),
                                    theta[paired] + math.pi)) % (2.0 * math.pi)
        order = np.argsort(direction)
        direction = direction[order]
        if np.max(np.diff(np.append(direction, direction[0] + 2 * math.pi))) >= math.pi - 0.1:
            continue                                      # the directions must span the plane
        unit = np.stack((np.cos(direction), np.sin(direction)), 1)
        length = rng.uniform(0.5, 1.5, n)
        missing = -(length[:, None] * unit).sum(0)
        angle = math.atan2(missing[1], missing[0]) % (2.0 * math.pi)
        k = int(np.searchsorted(direction, angle)) % n
        i = (k - 1) % n
        length[[i, k]] += np.linalg.solve(unit[[i, k]].T, missing)
        vertices = np.cumsum(length[:, None] * unit, axis=0)
        return placed(vertices, rng)


@pytest.mark.parametrize('seed', SEEDS)
def test_lemma2_on_random_np_gons(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 13))
    p = int(rng.integers(0, n // 2 + 1))
    if n == 3:
        p = 0                                             # a triangle has no parallel sides
    hull = convex_hull(random_np_gon(n, p, rng))
    assert len(hull) == n
    d = DiameterFunction(hull)
    assert len(d.minima()) + len(d.kinks()) == n - p
