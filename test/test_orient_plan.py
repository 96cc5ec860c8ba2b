"""Algorithm A (Goldberg 1993; Rao 1993, Sec. 3.1.1) and its plans.

The rectangle's two-stage plan (Rao 1993, Sec. 3.1, Fig. 3.1), regular k-gons, one final
orientation, optimality, tolerance.
"""

import math

import numpy as np
import pytest
from hypothesis import given, reject, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.planning.orient import apply_plan, largest_angle_tolerance, plan_orientation
from orienter_nodes.planning.squeeze import SqueezeFunction

TWO_PI = 2 * math.pi
STARTS = np.linspace(0.0, TWO_PI, 720, endpoint=False)

polygons = st.builds(lambda n, seed: shapes.random_convex_polygon(n, np.random.default_rng(seed)),
                     st.integers(3, 12), st.integers(0, 2**32 - 1))
small_polygons = st.builds(
    lambda n, seed: shapes.random_convex_polygon(n, np.random.default_rng(seed)),
    st.integers(3, 6), st.integers(0, 2**32 - 1))
grid_outlines = st.lists(st.tuples(st.integers(-5, 5), st.integers(-5, 5)), min_size=3,
                         max_size=10)


def circular_spread(values, period):
    """Largest distance (mod period) of any value from the first one."""
    return float(np.abs(np.remainder(values - values[0] + period / 2, period) - period / 2).max())


def final_relative(squeeze, plan, starts=STARTS, angles=None):
    angles = plan.gripper_angles if angles is None else angles
    return np.mod(apply_plan(squeeze, angles, starts) - angles[-1], TWO_PI)


def assert_orients(squeeze, plan):
    rel = final_relative(squeeze, plan)
    assert circular_spread(rel, plan.period) < 1e-9, 'one final orientation modulo T'
    assert circular_spread(np.array([rel[0], plan.final_orientations[0]]), plan.period) < 1e-9
    finals = np.array(plan.final_orientations)
    assert len(finals) == round(TWO_PI / plan.period)
    np.testing.assert_allclose(np.diff(finals), plan.period, atol=1e-9)
    assert plan.final_width == pytest.approx(float(squeeze.diameter(rel[0])), rel=1e-12)


def test_fig_3_1_rectangle_two_steps():
    squeeze = SqueezeFunction.from_outline(shapes.rectangle(2.0, 1.0))
    plan = plan_orientation(squeeze)
    assert plan.length == 2
    assert plan.period == pytest.approx(math.pi)
    widths = [hi - lo for lo, hi in plan.intervals]
    assert widths == pytest.approx([2 * math.atan(2.0), math.pi])   # 126.87 deg, then 180 deg
    assert len(plan.final_orientations) == 2                        # one of two symmetric ones
    assert plan.final_width == pytest.approx(1.0)                   # long side between the jaws
    assert plan.margins[0] == math.inf
    assert plan.margins[1] == pytest.approx(0.5 * (2 * math.atan(2.0) - math.pi / 2))
    assert_orients(squeeze, plan)


@pytest.mark.parametrize('k', range(3, 13))
def test_regular_polygons_need_one_squeeze(k):
    for phase in (0.0, 0.123, 1.0):
        squeeze = SqueezeFunction.from_outline(shapes.regular_polygon(k, 0.02, phase))
        plan = plan_orientation(squeeze)
        assert plan.length == 1
        assert_orients(squeeze, plan)


def test_regular_pentagon_one_squeeze_five_fold_period():
    plan = plan_orientation(shapes.regular_polygon(5))
    assert plan.length == 1 and plan.period == pytest.approx(math.pi / 5)
    assert len(plan.final_orientations) == 10


@pytest.mark.parametrize('name', list(shapes.default_part_set()))
def test_default_parts_are_oriented(name):
    squeeze = SqueezeFunction.from_outline(shapes.default_part_set()[name])
    assert_orients(squeeze, plan_orientation(squeeze))


@settings(max_examples=120)
@given(polygons)
def test_plan_collapses_720_orientations(poly):
    squeeze = SqueezeFunction.from_outline(poly)
    plan = plan_orientation(squeeze)
    assert_orients(squeeze, plan)
    assert plan.length <= 2 * len(squeeze.hull) - 1
    assert len(squeeze.step_starts) <= 2 * len(squeeze.hull)              # Rao 1993, Thm 1


@settings(max_examples=120)
@given(grid_outlines)
def test_plan_on_degenerate_grid_polygons(points):
    try:
        squeeze = SqueezeFunction.from_outline(points)
    except InputError:
        reject()              # degenerate draws are discarded, not counted as passes
    plan = plan_orientation(squeeze)
    assert_orients(squeeze, plan)
    assert plan.length <= 2 * len(squeeze.hull) - 1


@settings(max_examples=60)
@given(polygons)
def test_squeeze_function_properties(poly):
    squeeze = SqueezeFunction.from_outline(poly)
    phi = np.random.default_rng(1).uniform(0, TWO_PI, 300)
    after = squeeze(phi)
    assert np.all(squeeze.diameter(after) <= squeeze.diameter(phi) + 1e-12), 'Fact 1'
    np.testing.assert_allclose(squeeze(after), after, atol=1e-12)         # fixed points
    np.testing.assert_allclose(squeeze.sensor(phi), squeeze.diameter(after))
    steps = squeeze.steps
    assert all(s.start < s.fixed < s.end for s in steps)
    assert all(a.end == b.start for a, b in zip(steps, steps[1:]))
    assert steps[-1].end == pytest.approx(steps[0].start + TWO_PI)
    for s in steps:                       # left-closed, right-open
        assert squeeze(s.start) == pytest.approx(s.fixed % TWO_PI)
        assert squeeze(np.nextafter(s.end, -np.inf)) == pytest.approx(s.fixed % TWO_PI)


def brute_force_plan_length(squeeze, max_depth):
    """Fewest squeezes by breadth-first search over the sets of possible orientations.

    Independent of interval reasoning: after a first squeeze the part is at one of the fixed
    points (mod T); each further action rotates the gripper by alpha and squeezes.  The outcome
    only changes when some possible orientation crosses a step boundary, so the midpoints between
    those critical alphas are all the actions there are.
    """
    period = squeeze.period

    def key(values):
        v = np.mod(values, period)
        v = np.where(v > period - 1e-7, 0.0, v)
        return tuple(sorted(set(np.round(v, 7).tolist())))

    state = key(squeeze.step_fixed)
    frontier, seen = [state], {state}
    for depth in range(1, max_depth + 1):
        if any(len(s) == 1 for s in frontier):
            return depth
        nxt = []
        for s in frontier:
            pts = np.array(s)
            critical = np.unique(np.mod(pts[:, None] - squeeze.step_starts[None, :], TWO_PI))
            mids = 0.5 * (critical + np.append(critical[1:], critical[0] + TWO_PI))
            for alpha in mids:
                new = key(squeeze(pts - alpha))
                if new not in seen:
                    seen.add(new)
                    nxt.append(new)
        frontier = nxt
    return None


@settings(max_examples=40)
@given(small_polygons)
def test_plan_is_shortest(poly):
    squeeze = SqueezeFunction.from_outline(poly)
    plan = plan_orientation(squeeze)
    assert brute_force_plan_length(squeeze, 2 * len(squeeze.hull)) == plan.length


def test_plan_is_shortest_on_default_parts():
    for outline in shapes.default_part_set().values():
        squeeze = SqueezeFunction.from_outline(outline)
        assert brute_force_plan_length(squeeze, 8) == plan_orientation(squeeze).length


@settings(max_examples=40)
@given(polygons, st.integers(0, 2**32 - 1))
def test_angle_tolerance_is_absorbed(poly, seed):
    squeeze = SqueezeFunction.from_outline(poly)
    best = largest_angle_tolerance(squeeze)
    tol = 0.05 if best == math.inf else 0.9 * best
    plan = plan_orientation(squeeze, angle_tolerance=tol)
    assert min(plan.margins) >= tol
    rng = np.random.default_rng(seed)
    for _ in range(5):   # each rotation between squeezes off by up to tol
        errors = rng.uniform(-0.99 * tol, 0.99 * tol, plan.length)
        actual = np.array(plan.gripper_angles) + np.cumsum(errors)
        rel = final_relative(squeeze, plan, angles=actual)
        assert circular_spread(rel, plan.period) < 1e-9
    if best != math.inf:
        plan_orientation(squeeze, angle_tolerance=best)      # the reported largest works
        with pytest.raises(InputError, match='largest tolerance that works is'):
            plan_orientation(squeeze, angle_tolerance=best * 1.01 + 1e-9)


def test_zero_tolerance_plan_can_fail_under_angle_errors():
    """The tolerance test above can fail: without tolerance a 2:1 rectangle is fragile."""
    squeeze = SqueezeFunction.from_outline(shapes.rectangle(2.0, 1.0))
    plan = plan_orientation(squeeze)
    off = np.array(plan.gripper_angles) + np.array([0.0, 1.1 * plan.margins[1]])
    assert circular_spread(final_relative(squeeze, plan, angles=off), plan.period) > 0.1


def test_apply_plan_is_vectorised_and_matches_the_convention():
    squeeze = SqueezeFunction.from_outline(shapes.rectangle(2.0, 1.0))
    beta = 0.3
    psi = np.array([[0.1, 1.0], [2.0, 5.0]])
    out = apply_plan(squeeze, [beta], psi)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out, np.mod(beta + squeeze(psi - beta), TWO_PI))
    assert float(apply_plan(squeeze, [], 7.0)) == pytest.approx(7.0 - TWO_PI)


@pytest.mark.parametrize('tol, reason', [(-0.1, 'finite number >= 0'),
                                         (float('nan'), 'finite number >= 0'),
                                         (float('inf'), 'finite number >= 0'),
                                         ('wide', 'must be a number')])
def test_bad_angle_tolerance_is_refused(tol, reason):
    with pytest.raises(InputError, match=reason):
        plan_orientation(shapes.rectangle(2.0, 1.0), angle_tolerance=tol)


def test_impossible_tolerance_reports_the_largest():
    squeeze = SqueezeFunction.from_outline(shapes.rectangle(2.0, 1.0))
    expected = 0.5 * (2 * math.atan(2.0) - math.pi / 2)     # the only transition of Fig. 3.1
    assert largest_angle_tolerance(squeeze) == pytest.approx(expected, abs=1e-9)
    with pytest.raises(InputError) as info:
        plan_orientation(squeeze, angle_tolerance=0.5)
    assert f'{expected:.6g} rad' in str(info.value)


def test_one_squeeze_parts_absorb_any_tolerance():
    plan = plan_orientation(shapes.regular_polygon(6), angle_tolerance=1.0)
    assert plan.length == 1


def test_bad_outline_is_refused_by_the_planner():
    with pytest.raises(InputError, match='lie on one line'):
        plan_orientation([(0, 0), (1, 1), (2, 2)])
