"""GP-parts (segments and arcs with DXF bulges): validation, centre of mass, the exact hull and
the diameter and radius functions with their flat regions (Rao 1993, Secs. 3.3-3.4)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.gp_diameter import gp_diameter_function, radius_function
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import (cut_disc, disc, pie, reuleaux_polygon,
                                              rounded_polygon)
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.shapes import random_convex_polygon
from support import star_polygon

PIE = pie(5.0, math.radians(20.0))


def _sampled_extent(part, phi, per_turn=40000):
    """y-extent of R(phi) x over densely sampled outline points, and the sampling's bound."""
    pts = part.sample(per_turn)
    u = np.stack([np.sin(phi), np.cos(phi)], axis=1)
    proj = pts @ u.T
    radius = max([arc.radius for _, arc in part.arcs()] + [0.0])
    return proj.max(axis=0) - proj.min(axis=0), 2 * radius * (1 - math.cos(math.pi / per_turn))


@pytest.mark.parametrize('points, bulges, words', [
    ([(0, 0), (1, 0), (0, 1)], [0, 0], 'one bulge per vertex'),
    ([(0, 0), (1, 0), (math.nan, 1)], None, 'finite'),
    ([(0, 0), (1, 0), (1, 0), (0, 1)], None, 'repeats a vertex'),
    ([(0, 0), (1, 0), (2, 0)], None, 'no area'),
    ([(0, 0), (1, 0), (0, 1)], [0, 2e3, 0], 'at most'),
    ([(0, 0), (1, 0)], [0, 0], 'at least 3'),
    ([[0, 0, 0]], None, '(n, 2)'),
    ('abc', None, 'points'),
])
def test_bad_outlines_are_refused_with_a_reason(points, bulges, words):
    with pytest.raises(InputError, match=words.replace('(', r'\(').replace(')', r'\)')):
        GPPart.from_bulges(points, bulges)


def test_too_many_features_are_refused():
    t = np.linspace(0, 2 * math.pi, 40, endpoint=False)
    with pytest.raises(InputError, match='at most 30'):
        GPPart.from_bulges(np.stack([np.cos(t), np.sin(t)], 1), max_features=30)


def test_a_clockwise_outline_is_the_same_part():
    cw = GPPart.from_bulges(PIE.vertices[::-1], -np.roll(PIE.bulges[::-1], -1))
    assert cw.area() == pytest.approx(PIE.area())
    assert cw.area() > 0
    phi = np.linspace(0, math.pi, 101)
    assert np.allclose(gp_diameter_function(gp_convex_hull(cw))(phi),
                       gp_diameter_function(gp_convex_hull(PIE))(phi), atol=1e-12)


def test_centre_of_mass_of_known_shapes():
    a = math.radians(20.0)
    assert PIE.area() == pytest.approx(25.0 * a)
    assert PIE.centre_of_mass() == pytest.approx([0.0, 2 * 5.0 * math.sin(a) / (3 * a)])
    assert disc(2.0, (1.0, -3.0)).centre_of_mass() == pytest.approx([1.0, -3.0])
    assert disc(2.0).area() == pytest.approx(4 * math.pi)
    # A 2 x 2 square with a half disc on its right side: centroid on the x axis.
    stadium = GPPart.from_bulges([(-1, -1), (1, -1), (1, 1), (-1, 1)], [0, 1, 0, 0])
    half = 0.5 * math.pi
    assert stadium.area() == pytest.approx(4 + half)
    assert stadium.centre_of_mass() == pytest.approx([half * (1 + 4 / (3 * math.pi))
                                                       / (4 + half), 0.0])
    # An inward half disc on the bottom edge, centroid (0, -1 + 4 / (3 pi)), is removed.
    notched = GPPart.from_bulges([(-1, -1), (1, -1), (1, 1), (-1, 1)], [-1, 0, 0, 0])
    assert notched.area() == pytest.approx(4 - half)
    assert notched.centre_of_mass() == pytest.approx(
        [0.0, -half * (-1 + 4 / (3 * math.pi)) / (4 - half)])


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), angle=st.floats(0, 2 * math.pi),
       dx=st.floats(-100, 100), scale=st.floats(0.01, 100))
def test_centre_of_mass_moves_with_the_part(seed, angle, dx, scale):
    part = rounded_polygon(7, np.random.default_rng(seed))
    moved = part.transformed(angle, (dx, -dx), scale)
    c, s = math.cos(angle), math.sin(angle)
    expected = scale * np.array([[c, -s], [s, c]]) @ part.centre_of_mass() + (dx, -dx)
    assert moved.centre_of_mass() == pytest.approx(expected, abs=1e-9 * (scale + abs(dx)))
    assert moved.area() == pytest.approx(scale ** 2 * part.area())


def test_hull_of_a_polygon_is_its_vertex_hull():
    rng = np.random.default_rng(3)
    for n in (3, 5, 12):
        v = random_convex_polygon(n, rng)
        hull = gp_convex_hull(GPPart.from_bulges(v))
        assert np.all(hull.radii == 0.0)
        assert len(hull.centres) == len(convex_hull(v))
        assert {tuple(p) for p in np.round(hull.centres, 12)} == \
            {tuple(p) for p in np.round(convex_hull(v), 12)}


def test_hull_ignores_inward_arcs_and_keeps_outward_ones():
    notched = GPPart.from_bulges([(-1, -1), (1, -1), (1, 1), (-1, 1)], [-0.8, 0.3, 0, 0])
    hull = gp_convex_hull(notched)
    assert sorted(hull.radii.tolist())[-1] > 0                      # the outward arc
    outward_only = GPPart.from_bulges([(-1, -1), (1, -1), (1, 1), (-1, 1)], [0, 0.3, 0, 0])
    assert hull.outline().area() == pytest.approx(outward_only.area(), rel=1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), kind=st.sampled_from(['rounded', 'cut']))
def test_diameter_function_is_the_sampled_extent(seed, kind):
    rng = np.random.default_rng(seed)
    part = rounded_polygon(6, rng) if kind == 'rounded' else cut_disc(3, rng)
    d = gp_diameter_function(gp_convex_hull(part))
    phi = rng.uniform(0, 2 * math.pi, 300)
    sampled, bound = _sampled_extent(part, phi)
    assert np.all(d(phi) >= sampled - 1e-12)
    assert np.all(d(phi) <= sampled + bound + 1e-12)
    assert np.allclose(d(phi + math.pi), d(phi), atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_hull_of_a_non_convex_curved_part_is_its_sampled_extent(seed):
    """Star-shaped outlines with arcs bowing out and in: only outward arcs and vertices can be
    on the hull, and d is the extent of the whole outline."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 12))
    part = GPPart.from_bulges(star_polygon(rng, n), rng.uniform(-0.15, 0.15, n))
    d = gp_diameter_function(gp_convex_hull(part))
    phi = rng.uniform(0, 2 * math.pi, 300)
    sampled, bound = _sampled_extent(part, phi)
    assert np.all(d(phi) >= sampled - 1e-12)
    assert np.all(d(phi) <= sampled + bound + 1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_diameter_of_a_polygon_is_the_polygon_planners(seed):
    v = random_convex_polygon(8, np.random.default_rng(seed))
    d = gp_diameter_function(gp_convex_hull(GPPart.from_bulges(v)))
    ref = DiameterFunction(convex_hull(v))
    phi = np.random.default_rng(seed).uniform(0, math.pi, 200)
    assert np.allclose(d(phi), ref(phi), atol=1e-12)
    minima, maxima, flats = d.extrema()
    assert np.allclose(minima, ref.minima(), atol=1e-9)
    assert np.allclose(maxima, ref.maxima(), atol=1e-9)
    assert flats == []


def test_cauchy_formula_holds_for_curved_parts():
    """The integral of d over [0, pi) is the hull's perimeter (Rao 1993, Sec. 1.4.1)."""
    rng = np.random.default_rng(11)
    for part in (PIE, rounded_polygon(9, rng), cut_disc(4, rng)):
        outline = gp_convex_hull(part).outline()
        perimeter = 0.0
        for i, p in enumerate(outline.vertices):
            q = outline.vertices[(i + 1) % len(outline.vertices)]
            chord = math.dist(p, q)
            b = outline.bulges[i]
            theta = 4 * math.atan(b)
            perimeter += chord if b == 0 else abs(theta) * chord / (2 * math.sin(abs(theta) / 2))
        phi = np.linspace(0, math.pi, 200001)
        d = gp_diameter_function(gp_convex_hull(part))(phi)
        integral = float(np.sum(0.5 * (d[1:] + d[:-1]) * np.diff(phi)))
        assert integral == pytest.approx(perimeter, rel=1e-8)


def test_fig_3_6_pie_diameter_function():
    """Rao 1993, Figs. 3.6, 3.9: d at the fixed points R sin 40 deg = 3.2139, the maximum
    between the steps 2 R sin 20 deg = 3.4202, a flat region of 40 deg at d = R = 5."""
    d = gp_diameter_function(gp_convex_hull(PIE))
    minima, maxima, flats = d.extrema()
    assert len(minima) == 2 and len(maxima) == 1 and len(flats) == 1
    assert d(minima) == pytest.approx([3.2139, 3.2139], abs=5e-5)
    assert d(maxima[0]) == pytest.approx(3.4202, abs=5e-5)
    start, end = flats[0]
    assert math.degrees(end - start) == pytest.approx(40.0)
    assert d(np.linspace(start, end, 50)) == pytest.approx(np.full(50, 5.0))
    # The fixed points are 50 deg from the flat region's ends and 20 deg from the maximum.
    gaps = sorted(min(g, 180 - g) for g in (math.degrees(m - x) % 180 for m in minima
                                            for x in (start, end, maxima[0])))
    assert gaps[:4] == pytest.approx([20.0, 20.0, 50.0, 50.0])


def test_fig_3_20_pie_radius_function():
    """Rao 1993, Figs. 3.19-3.21, c.o.m. (0, 2.5): maxima of r at 0, 142.12, 217.88 deg;
    minima at 70, 290 deg (r = 2.5 sin 20 deg) and 180 deg (r = 2.5)."""
    r = radius_function(gp_convex_hull(PIE), (0.0, 2.5))
    minima, maxima, flats = r.extrema()
    assert np.degrees(maxima) == pytest.approx([0.0, 142.12, 217.88], abs=5e-3)
    assert np.degrees(minima) == pytest.approx([70.0, 180.0, 290.0])
    assert r(minima) == pytest.approx([2.5 * math.sin(math.radians(20)), 2.5,
                                       2.5 * math.sin(math.radians(20))])
    assert r(maxima[1]) == pytest.approx(2.785, abs=5e-4)
    assert flats == []


def test_lens_has_its_minimum_inside_a_piece():
    """Two arcs of radius R whose centres are 2 a apart (Situation A): both contacts tangent,
    r_h + r_l = 2 R > d = 2 (R - a) at the thinnest orientation, a local minimum (Lemma 18)
    that is no breakpoint; the maxima are the two corners, vertex against vertex."""
    big, a = 1.0, 0.6
    half = math.sqrt(big ** 2 - a ** 2)
    bulge = math.tan(math.asin(half / big) / 2)            # included angle 2 asin(half / R)
    lens = GPPart.from_bulges([(-half, 0.0), (half, 0.0)], [bulge, bulge])
    d = gp_diameter_function(gp_convex_hull(lens))
    minima, maxima, flats = d.extrema()
    assert flats == []
    assert d(minima) == pytest.approx([2 * (big - a)])
    assert d(maxima) == pytest.approx([2 * half])
    assert d.radius_sum(minima[0]) == pytest.approx(2 * big)
    assert d.radius_sum(maxima[0]) == 0.0
    assert not np.any(np.isclose(d.breakpoints, minima[0]))


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), kind=st.sampled_from(['rounded', 'cut']))
def test_lemma_19_radius_sums_classify_the_extrema(seed, kind):
    """At a maximum inside a piece r_h + r_l < d, at a minimum inside a piece r_h + r_l > d,
    on a flat region r_h + r_l = d (Rao 1993, Lemma 19); a minimum at a breakpoint has a segment
    flush (Situation C)."""
    rng = np.random.default_rng(seed)
    part = rounded_polygon(6, rng) if kind == 'rounded' else cut_disc(3, rng)
    d = gp_diameter_function(gp_convex_hull(part))
    minima, maxima, flats = d.extrema()
    for phi in maxima:
        assert d.radius_sum(phi) < d(phi)
    for phi in minima:
        at_breakpoint = np.min(np.abs(np.angle(np.exp(2j * (d.breakpoints - phi))))) < 1e-9
        assert at_breakpoint or d.radius_sum(phi) > d(phi)
    for start, end in flats:
        mid = 0.5 * (start + end)
        assert d.radius_sum(mid) == pytest.approx(d(mid))


@pytest.mark.parametrize('part', [disc(0.3, (2.0, 1.0)), reuleaux_polygon(3, 2.0),
                                  reuleaux_polygon(7)])
def test_constant_width_parts_have_one_flat_region(part):
    d = gp_diameter_function(gp_convex_hull(part))
    runs = d.monotone_runs()
    assert [run.slope for run in runs] == [0]
    minima, maxima, flats = d.extrema()
    assert len(minima) == len(maxima) == 0
    assert [end - start for start, end in flats] == pytest.approx([math.pi])
    phi = np.linspace(0, math.pi, 37)
    assert np.ptp(d(phi)) < 1e-12


def test_radius_function_refuses_a_bad_centre_of_mass():
    with pytest.raises(InputError, match='centre of mass'):
        radius_function(gp_convex_hull(PIE), (math.inf, 0.0))


def test_sampling_is_on_the_outline():
    pts = PIE.sample(720)
    radius = np.hypot(pts[:, 0], pts[:, 1])
    on_arc = pts[radius > 1e-9]
    assert len(pts) > 20
    assert np.all(radius <= 5.0 + 1e-12)
    assert np.sum(np.isclose(radius, 5.0)) >= 20
    assert len(on_arc) == len(pts) - 1
