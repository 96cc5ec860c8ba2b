"""The compiled planner (``planning.fast_plan`` / ``_squeeze_kernel``) against the reference.

``plan_outline`` must give the reference pipeline's plan (convex_hull -> SqueezeFunction ->
plan_orientation) on every input, and the reference's worded ``InputError`` wherever the kernel
declines.  The kernel's transcendental functions are libm's, not numpy's, so floats agree to
round-off, not bit for bit: angles are compared modulo 2 pi within 1e-9 rad (an angle of
2 pi - 1e-15 from one side is 0.0 from the other), everything discrete exactly.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.hull import convex_hull, MAX_VERTICES, minimum_width
from orienter_nodes.geometry.tolerances import ANGLE_TOL, DEFAULT_LENGTH_TOL, FLOAT32_RTOL
from orienter_nodes.planning import _squeeze_kernel
from orienter_nodes.planning.fast_plan import KERNEL_MAX_POINTS, plan_outline, reference_plan
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.squeeze import SqueezeFunction

TWO_PI = 2 * math.pi
ANGLE_ATOL = 1e-9
FLOAT32_SYMMETRY_TOL = 1e-5      # the planner node's default symmetry_tolerance

grid_outlines = st.lists(st.tuples(st.integers(-5, 5), st.integers(-5, 5)), min_size=3,
                         max_size=40)


def as_float32(points):
    """An outline as it arrives in a geometry_msgs/Polygon (Point32: float32)."""
    return np.asarray(points, dtype=np.float32).astype(np.float64)


def both_ways(points, **kw):
    """(kernel answer, reference answer): each (plan, hull vertices) or the InputError text.

    Up to ``KERNEL_MAX_POINTS`` points the compiled kernel must answer exactly where the
    reference plans (``plan_outline`` would hide a kernel that declines by falling back).
    """
    pts = np.asarray(points, dtype=np.float64)
    xs, ys = pts[:, 0].tolist(), pts[:, 1].tolist()
    out = []
    for planner in (lambda: plan_outline(xs, ys, **kw), lambda: reference_plan(pts, **kw)):
        try:
            out.append(planner())
        except InputError as exc:
            out.append(str(exc))
    if len(xs) <= KERNEL_MAX_POINTS:
        answered = _squeeze_kernel.plan(xs, ys, kw.get('symmetry_tol', ANGLE_TOL),
                                        kw.get('angle_tolerance', 0.0), MAX_VERTICES,
                                        kw.get('length_tol', 0.0), kw.get('coordinate_rtol', 0.0),
                                        kw.get('min_width', 0.0))
        assert (answered is not None) == (not isinstance(out[1], str)), \
            'the kernel answers exactly where the reference plans'
    return out


def assert_angles_close(a, b, period: float = TWO_PI):
    """Equal angles modulo ``period`` (a part with symmetry period T has the same steps every T,
    so two planners may name a step by different, equivalent intervals)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    assert a.shape == b.shape
    gap = np.abs(np.remainder(a - b + period / 2, period) - period / 2)
    assert (gap <= ANGLE_ATOL).all(), (a, b)


def assert_same_angle_sets(a, b):
    """The same orientations modulo 2 pi, in any order (one planner may list 2 pi - 1e-16 last
    where the other lists 0 first)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    assert a.shape == b.shape
    gap = np.abs(np.remainder(a[:, None] - b[None, :] + math.pi, TWO_PI) - math.pi)
    assert (gap.min(axis=1) <= ANGLE_ATOL).all() and (gap.min(axis=0) <= ANGLE_ATOL).all(), (a, b)


def assert_same_plan(fast, reference):
    if isinstance(fast, str) or isinstance(reference, str):
        assert fast == reference
        return
    (plan, hull_vertices), (expected, expected_vertices) = fast, reference
    assert hull_vertices == expected_vertices
    assert plan.length == expected.length
    assert plan.period == pytest.approx(expected.period, abs=1e-12)
    assert_angles_close(plan.gripper_angles, expected.gripper_angles)
    assert_same_angle_sets(plan.final_orientations, expected.final_orientations)
    assert plan.final_width == pytest.approx(expected.final_width, rel=1e-12)
    assert plan.margins[0] == expected.margins[0] == math.inf
    np.testing.assert_allclose(plan.margins[1:], expected.margins[1:], atol=ANGLE_ATOL)
    assert_angles_close(plan.intervals, expected.intervals, expected.period)
    assert_angles_close(plan.images, expected.images, expected.period)
    assert plan.angle_tolerance == expected.angle_tolerance


@settings(max_examples=200)
@given(st.integers(3, 64), st.integers(0, 2**32 - 1), st.booleans())
def test_kernel_equals_reference_on_random_parts(n, seed, float32):
    poly = shapes.random_convex_polygon(n, np.random.default_rng(seed), 0.03)
    points = as_float32(poly) if float32 else poly
    tol = FLOAT32_SYMMETRY_TOL if float32 else 1e-9
    fast, reference = both_ways(points, symmetry_tol=tol)
    assert not isinstance(fast, str), fast
    assert_same_plan(fast, reference)


@settings(max_examples=200)
@given(grid_outlines, st.sampled_from([1.0, 1e-3, -7.0]))
def test_kernel_equals_reference_on_degenerate_grids(points, scale):
    """Repeats, collinear runs, zero area, symmetric and unilaterally unstable parts."""
    assert_same_plan(*both_ways(np.asarray(points, dtype=np.float64) * scale))


@pytest.mark.parametrize('m', [10, 100, 1000, KERNEL_MAX_POINTS])
def test_kernel_equals_reference_on_point_clouds(m):
    rng = np.random.default_rng(m)
    for _ in range(10):
        assert_same_plan(*both_ways(rng.random((m, 2)) * 0.04))


@pytest.mark.parametrize('name, outline', sorted(shapes.default_part_set().items()))
def test_kernel_equals_reference_on_default_parts(name, outline):
    assert_same_plan(*both_ways(as_float32(outline), symmetry_tol=FLOAT32_SYMMETRY_TOL))


@pytest.mark.parametrize('k', range(3, 17))
def test_regular_polygons_one_squeeze_from_the_kernel(k):
    """Exact ties (all steps equally wide) resolve the same way in both (``orient._widest``)."""
    fast, reference = both_ways(as_float32(shapes.regular_polygon(k, 0.02)),
                                symmetry_tol=FLOAT32_SYMMETRY_TOL)
    assert fast[0].length == 1
    assert fast[0].period == pytest.approx(TWO_PI / (k * (1 + k % 2)))
    assert_same_plan(fast, reference)


@settings(max_examples=60)
@given(st.integers(3, 16), st.integers(0, 2**32 - 1), st.floats(0.0, 0.2))
def test_kernel_equals_reference_with_angle_tolerance(n, seed, tol):
    """Feasible tolerances give the same plan; infeasible ones the reference's worded refusal."""
    poly = shapes.random_convex_polygon(n, np.random.default_rng(seed), 0.03)
    assert_same_plan(*both_ways(poly, angle_tolerance=tol))


@settings(max_examples=60)
@given(st.integers(3, 32), st.integers(0, 2**32 - 1))
def test_kernel_plan_orients_from_every_start(n, seed):
    """The kernel's plan, executed on the reference Gamma, leaves one orientation mod T."""
    poly = as_float32(shapes.random_convex_polygon(n, np.random.default_rng(seed), 0.03))
    plan, _ = plan_outline(poly[:, 0].tolist(), poly[:, 1].tolist(),
                           symmetry_tol=FLOAT32_SYMMETRY_TOL)
    squeeze = SqueezeFunction.from_outline(poly, symmetry_tol=FLOAT32_SYMMETRY_TOL)
    starts = np.linspace(0.0, TWO_PI, 720, endpoint=False)
    final = np.mod(apply_plan(squeeze, plan.gripper_angles, starts) - plan.gripper_angles[-1],
                   TWO_PI)
    assert_angles_close(np.remainder(final - final[0] + plan.period / 2, plan.period),
                        np.full(len(final), plan.period / 2))


SERVICE_TOLERANCES = {'symmetry_tol': FLOAT32_SYMMETRY_TOL, 'length_tol': DEFAULT_LENGTH_TOL,
                      'coordinate_rtol': FLOAT32_RTOL}
"""What the planner node passes for a geometry_msgs/Polygon outline (its default parameters)."""


def moved(points, theta, offset, float32=True):
    """``points`` rotated by theta, translated by ``offset``, rounded as a Point32 outline."""
    c, s = math.cos(theta), math.sin(theta)
    out = np.asarray(points, dtype=np.float64) @ np.array([[c, s], [-s, c]]) + offset
    return as_float32(out) if float32 else out


symmetric_parts = st.one_of(
    st.builds(lambda k: shapes.regular_polygon(k, 0.02), st.integers(3, 24)),
    st.builds(lambda a: shapes.rectangle(0.04, a), st.floats(0.005, 0.04)),
    st.builds(lambda t: shapes.isosceles_trapezoid(0.04, t, 0.02), st.floats(0.005, 0.035)))
poses = st.tuples(st.floats(0.0, TWO_PI), st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)))


@settings(max_examples=200)
@given(symmetric_parts, poses, st.booleans())
def test_kernel_equals_reference_on_rotated_float32_symmetric_parts(part, pose, float32):
    """With the planner's tolerances; the length tolerance is raised for the rounding."""
    points = moved(part, *pose, float32=float32)
    fast, reference = both_ways(points, **SERVICE_TOLERANCES)
    assert not isinstance(fast, str), fast
    assert_same_plan(fast, reference)


def near_degenerate(kind, size, rng):
    """Parts at the edge of every tolerance: a vertex of a regular polygon moved by ``size``
    (parallel edges and equal steps almost), a 3-4-5 triangle or L-shape whose opposite vertex
    is ``size`` off an edge's end (unilaterally unstable almost), a square with a corner cut by
    ``size`` (a very short edge)."""
    if kind == 'moved vertex':
        v = shapes.regular_polygon(int(rng.choice([4, 6, 8])), 0.02)
        v[0] += size * rng.normal(size=2)
    elif kind == 'right triangle':
        v = shapes.triangle_345(0.008)
        v[2, 0] += size * rng.choice([-1.0, 1.0])
    elif kind == 'L-shape':
        v = shapes.l_shape(0.04, 0.04, 0.012)
        v[5, 0] += size * rng.choice([-1.0, 1.0])
    else:
        s = shapes.regular_polygon(4, 0.02, math.pi / 4)
        v = np.array([s[0] + [0.0, size], s[0] - [size, 0.0], s[1], s[2], s[3]])
    return v


@settings(max_examples=300)
@given(st.sampled_from(['moved vertex', 'right triangle', 'L-shape', 'chamfer']),
       st.floats(-11.0, -4.0), st.integers(0, 2**32 - 1), poses, st.booleans(),
       st.sampled_from([0.0, DEFAULT_LENGTH_TOL]))
def test_kernel_equals_reference_on_near_degenerate_parts(kind, log_size, seed, pose, float32,
                                                          length_tol):
    points = moved(near_degenerate(kind, 10.0 ** log_size, np.random.default_rng(seed)), *pose,
                   float32=float32)
    tolerances = dict(SERVICE_TOLERANCES, length_tol=length_tol,
                      coordinate_rtol=FLOAT32_RTOL if float32 else 0.0)
    assert_same_plan(*both_ways(points, **tolerances))


@pytest.mark.parametrize('xs, ys, reason', [
    ([], [], 'only 0 point'),
    ([0.0, 1.0], [0.0, 1.0], 'only 2 point'),
    ([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], 'lie on one line'),
    ([0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0], 'distinct point'),
    ([0.0, 1.0, math.nan], [0.0, 0.0, 1.0], 'not finite'),
    ([0.0, 1.0, 0.0], [0.0, 0.0, math.inf], 'not finite'),
    ([0.0, 1.0, 0.0], [0.0, 0.0], '3 x but 2 y'),
])
def test_bad_outlines_get_the_reference_reason(xs, ys, reason):
    if len(xs) == len(ys) >= 3:
        assert _squeeze_kernel.plan(xs, ys, 1e-9, 0.0, 1024) is None     # the kernel declines
    with pytest.raises(InputError, match=reason):
        plan_outline(xs, ys)


@settings(max_examples=100)
@given(st.integers(3, 64), st.integers(0, 2**32 - 1), st.booleans(), st.sampled_from([-1, 1]))
def test_kernel_declines_exactly_the_parts_below_the_minimum_width(n, seed, float32, side):
    poly = shapes.random_convex_polygon(n, np.random.default_rng(seed), 0.03)
    points = as_float32(poly) if float32 else poly
    width = minimum_width(convex_hull(points))
    fast, reference = both_ways(points, **SERVICE_TOLERANCES,
                                min_width=width * (1.0 + side * 1e-6))
    assert_same_plan(fast, reference)
    assert isinstance(reference, str) == (side > 0)
    if side > 0:
        assert 'minimum part width' in reference


def test_a_sliver_is_refused_naming_the_minimum_width():
    xs, ys = [0.0, 0.03, 0.03, 0.0], [0.0, 0.0, 1e-9, 1e-9]
    assert _squeeze_kernel.plan(xs, ys, 1e-9, 0.0, 1024) is not None   # plannable as geometry
    assert _squeeze_kernel.plan(xs, ys, 1e-9, 0.0, 1024, 0.0, 0.0, 1e-3) is None
    with pytest.raises(InputError, match='1e-09 m wide .* minimum part width 0.001 m'):
        plan_outline(xs, ys, min_width=1e-3)


def test_limits_are_the_reference_limits():
    poly = shapes.random_convex_polygon(40, np.random.default_rng(3), 0.03)
    xs, ys = poly[:, 0].tolist(), poly[:, 1].tolist()
    with pytest.raises(InputError, match='at most 16 are allowed'):
        plan_outline(xs, ys, max_vertices=16)
    with pytest.raises(InputError, match='at most 20 are allowed'):
        plan_outline(xs, ys, max_points=20)


def test_infeasible_tolerance_is_worded_by_the_reference():
    rect = np.array(shapes.rectangle(2.0, 1.0), dtype=np.float64)
    assert _squeeze_kernel.plan(rect[:, 0].tolist(), rect[:, 1].tolist(), 1e-9, 0.5, 1024) is None
    with pytest.raises(InputError, match='largest tolerance that works'):
        plan_outline(rect[:, 0].tolist(), rect[:, 1].tolist(), angle_tolerance=0.5)


def test_non_numbers_are_refused_with_a_reason():
    with pytest.raises(TypeError):
        _squeeze_kernel.plan([0.0, 1.0, 'x'], [0.0, 0.0, 1.0], 1e-9, 0.0, 1024)
    with pytest.raises(TypeError):
        _squeeze_kernel.plan(None, [0.0], 1e-9, 0.0, 1024)
    with pytest.raises(InputError, match='could not be read as numbers'):
        plan_outline([0.0, 1.0, 'x'], [0.0, 0.0, 1.0])
