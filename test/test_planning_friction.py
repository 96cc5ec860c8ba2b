"""Plans under Coulomb friction (Rao 1993, Sec. 3.5): friction orientations, Gamma_f of the
deterministic model, Theorem 19's bounds and guaranteed plans.  The guaranteed plan is checked
against an adversary that lets the part wedge anywhere in the friction orientations it passes
or turn as without friction."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import pie
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.algorithm_a_prime import apply_plan, plan_step_ramp
from orienter_nodes.planning.friction import (adversarial_bounds, DETERMINISTIC,
                                              DETERMINISTIC_ONLY, deterministic_function,
                                              friction_angle, friction_orientations, GUARANTEED,
                                              in_friction_orientation, MAX_FRICTION,
                                              NON_DETERMINISTIC, plan_with_friction,
                                              theorem_19_bounds)
from orienter_nodes.planning.lemma_23 import lemma_23_part
from orienter_nodes.planning.step_ramp import squeeze_function, StepRampFunction

RECTANGLE = np.array([[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]])


def _squeeze(points, seed_angle=0.0, scale=1.0, offset=(0.0, 0.0)):
    """Gamma and d of the polygon ``points`` rotated, scaled and moved."""
    c, s = math.cos(seed_angle), math.sin(seed_angle)
    moved = scale * points @ np.array([[c, s], [-s, c]]) + np.asarray(offset)
    return squeeze_function(GPPart.from_bulges(moved, None))


def _polygon(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return random_convex_polygon(int(rng.integers(3, 9)), rng, radius=0.02)


def _finals(fn, plan, outcome, starts):
    """Final orientations relative to the last gripper angle, modulo the plan's period, when
    each squeeze at relative orientation x ends at ``outcome(x)`` (lifted)."""
    psi = np.asarray(starts, dtype=float)
    for beta in plan.gripper_angles:
        x = np.mod(psi - beta, TWO_PI)
        psi = np.mod(beta + outcome(x), TWO_PI)
    return np.mod(psi - plan.gripper_angles[-1], plan.period)


def _adversary(fn, mu, rng):
    """A non-deterministic squeeze (Rao 1993, Sec. 3.5.3, footnote 18): in the friction
    orientations the part stays wedged at x or turns to Gamma(x), at random."""
    def outcome(x):
        wedged = in_friction_orientation(fn, mu, x) & (rng.uniform(size=x.shape) < 0.5)
        return np.where(wedged, x, fn.lifted(x))
    return outcome


def _off_final(plan, finals):
    """How far (rad) each final orientation is from the plan's, modulo its period."""
    rel = np.mod(finals - plan.final_orientations[0], plan.period)
    return np.minimum(rel, plan.period - rel)


@pytest.mark.parametrize('seed', range(12))
def test_zero_friction_gives_todays_plan(seed):
    fn, d = _squeeze(_polygon(seed))
    today = plan_step_ramp(fn, diameter=d)
    for model in (DETERMINISTIC, NON_DETERMINISTIC):
        got = plan_with_friction(fn, 0.0, model=model, diameter=d)
        assert got.bounds == theorem_19_bounds(fn)
        assert got.case == GUARANTEED
        assert got.plan == today
    assert deterministic_function(fn, 0.0) is fn
    assert friction_orientations(fn, 0.0).shape == (0, 2)


def test_zero_friction_curved_part_gives_todays_plan():
    fn, d = squeeze_function(pie(5.0, math.radians(20.0)))
    assert plan_with_friction(fn, 0.0, diameter=d).plan == plan_step_ramp(fn, diameter=d)


def test_fig_3_26_mu_024_no_fixed_point_disturbed_and_a_plan_exists():
    assert round(math.degrees(friction_angle(0.24))) == 13
    fn, d = _squeeze(RECTANGLE)
    bounds = theorem_19_bounds(fn)
    assert friction_angle(0.24) < bounds.c1
    fixed = fn.values[~fn.ramp]
    assert not np.any(in_friction_orientation(fn, 0.24, fixed))
    result = plan_with_friction(fn, 0.24, diameter=d)
    assert result.case == GUARANTEED and result.plan.length >= 1
    assert 'c1' in result.message and 'c2' in result.message
    rng = np.random.default_rng(326)
    starts = rng.uniform(0.0, TWO_PI, 4000)
    finals = _finals(fn, result.plan, _adversary(fn, 0.24, rng), starts)
    assert np.all(_off_final(result.plan, finals) < 1e-7)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), share=st.floats(0.05, 0.95),
       angle=st.floats(0.0, TWO_PI), scale=st.floats(0.2, 5.0))
def test_guaranteed_plan_holds_against_any_friction(seed, share, angle, scale):
    fn, d = _squeeze(_polygon(seed), angle, scale, (0.3, -0.1))
    bounds = theorem_19_bounds(fn)
    if bounds.c1 <= 1e-6:
        return
    mu = math.tan(share * bounds.c1)
    result = plan_with_friction(fn, mu, diameter=d)
    assert result.case == GUARANTEED
    assert plan_with_friction(fn, mu, model=DETERMINISTIC).case == DETERMINISTIC_ONLY
    rng = np.random.default_rng(seed)
    starts = rng.uniform(0.0, TWO_PI, 3000)
    plan = result.plan
    always_wedged = lambda x: np.where(in_friction_orientation(fn, mu, x), x, fn.lifted(x))
    for outcome in (_adversary(fn, mu, rng), fn.lifted, always_wedged):
        assert np.all(_off_final(plan, _finals(fn, plan, outcome, starts)) < 1e-7)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), mu=st.floats(0.01, 0.6),
       xs=st.lists(st.floats(0.0, TWO_PI), min_size=1, max_size=40))
def test_deterministic_gamma_f_wedges_exactly_in_the_friction_orientations(seed, mu, xs):
    fn, _ = _squeeze(_polygon(seed))
    gf = deterministic_function(fn, mu)
    x = np.array(xs)
    zone = in_friction_orientation(fn, mu, x)
    clear = np.abs(np.mod(x[:, None] - friction_orientations(fn, mu).ravel() + 1.0, TWO_PI)
                   - 1.0).min(axis=1) > 1e-8             # not on a zone's edge
    x, zone = x[clear], zone[clear]
    gamma, got = fn.lifted(x), gf.lifted(x)
    assert np.allclose(got[zone], x[zone], atol=1e-9)
    # Outside them the part turns as without friction, unless its fixed point lies in them:
    # then it wedges where it enters them, between x and Gamma(x).
    free = ~zone & ~in_friction_orientation(fn, mu, gamma)
    assert np.allclose(got[free], gamma[free], atol=1e-9)
    stopped = ~zone & ~free
    assert np.all(in_friction_orientation(fn, mu, got[stopped] + 1e-9 * np.sign(
        gamma[stopped] - got[stopped])) | np.isclose(got[stopped], gamma[stopped]))
    assert np.all((got[stopped] - x[stopped]) * (gamma[stopped] - got[stopped]) >= -1e-12)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), share=st.floats(0.05, 0.95),
       xs=st.lists(st.floats(0.0, TWO_PI), min_size=1, max_size=40))
def test_gamma_1_and_gamma_2_bound_every_outcome(seed, share, xs):
    fn, _ = _squeeze(_polygon(seed))
    c1 = theorem_19_bounds(fn).c1
    if c1 <= 1e-6:
        return
    mu = math.tan(share * c1)
    upper, lower = adversarial_bounds(fn, mu)
    x = np.array(xs)
    zone = in_friction_orientation(fn, mu, x)
    gamma = fn.lifted(x)
    hi = np.where(zone, np.maximum(x, gamma), gamma)
    lo = np.where(zone, np.minimum(x, gamma), gamma)
    near_edge = np.abs(np.mod(x[:, None] - friction_orientations(fn, mu).ravel() + 1.0,
                              TWO_PI) - 1.0).min(axis=1) < 1e-8
    keep = ~near_edge
    assert np.allclose(upper.lifted(x)[keep], hi[keep], atol=1e-9)
    assert np.allclose(lower.lifted(x)[keep], lo[keep], atol=1e-9)


@pytest.mark.parametrize('seed', range(10))
def test_between_c1_and_c2_only_the_deterministic_model_holds(seed):
    fn, d = _squeeze(_polygon(seed))
    bounds = theorem_19_bounds(fn)
    alpha = 0.5 * (max(bounds.c1, 0.0) + bounds.c2)
    result = plan_with_friction(fn, math.tan(alpha), diameter=d)
    assert result.case == DETERMINISTIC_ONLY
    assert 'deterministic' in result.message and 'c1' in result.message
    gf = deterministic_function(fn, math.tan(alpha))
    starts = np.linspace(0.0, TWO_PI, 3600, endpoint=False)
    out = apply_plan(gf, result.plan.gripper_angles, starts) - result.plan.gripper_angles[-1]
    assert np.all(_off_final(result.plan, out) < 1e-7)


@pytest.mark.parametrize('seed', range(10))
@pytest.mark.parametrize('model', [DETERMINISTIC, NON_DETERMINISTIC])
def test_above_c2_is_refused_naming_c1_and_c2(seed, model):
    fn, d = _squeeze(_polygon(seed))
    bounds = theorem_19_bounds(fn)
    if bounds.c2 >= math.pi / 2 - 1e-9:     # a step of half a turn: no friction angle exceeds it
        assert plan_with_friction(fn, MAX_FRICTION, model=model, diameter=d).plan.length >= 1
        return
    mu = math.tan(0.5 * (bounds.c2 + math.pi / 2))
    with pytest.raises(InputError, match=r'c1 = .* c2 = '):
        plan_with_friction(fn, mu, model=model, diameter=d)
    assert not deterministic_function(fn, mu).has_steps       # Gamma_f is the identity
    assert np.allclose(friction_orientations(fn, mu), [[0.0, TWO_PI]])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), angle=st.floats(0.0, TWO_PI), scale=st.floats(0.1, 10.0))
def test_bounds_are_invariant_under_rotation_scale_and_float32(seed, angle, scale):
    points = _polygon(seed)
    reference = theorem_19_bounds(_squeeze(points)[0])
    moved = theorem_19_bounds(_squeeze(points, angle, scale, (1.0, 2.0))[0])
    rounded = theorem_19_bounds(squeeze_function(
        GPPart.from_bulges(points.astype(np.float32).astype(np.float64), None))[0])
    for other, tol in ((moved, 1e-7), (rounded, 1e-4)):
        assert abs(other.c1 - reference.c1) < tol and abs(other.c2 - reference.c2) < tol


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), mu=st.floats(0.001, 2.0))
def test_friction_orientations_are_the_points_within_alpha_of_an_end(seed, mu):
    fn, _ = _squeeze(_polygon(seed))
    zones = friction_orientations(fn, mu)
    x = np.random.default_rng(seed).uniform(0.0, TWO_PI, 500)
    inside = np.zeros(x.shape, dtype=bool)
    for lo, hi in zones:
        inside |= np.mod(x - lo, TWO_PI) <= hi - lo
    assert np.array_equal(inside, in_friction_orientation(fn, mu, x))
    alpha = friction_angle(mu)
    total = float(np.sum(zones[:, 1] - zones[:, 0]))
    assert total <= min(2 * alpha * len(fn.starts), TWO_PI) + 1e-9


@pytest.mark.parametrize('mu', [-0.1, math.nan, math.inf, 'x', 1e4])
def test_bad_friction_is_refused(mu):
    fn, _ = _squeeze(RECTANGLE)
    with pytest.raises(InputError, match='friction coefficient'):
        plan_with_friction(fn, mu)


def test_unknown_model_is_refused():
    fn, _ = _squeeze(RECTANGLE)
    with pytest.raises(InputError, match='friction model'):
        plan_with_friction(fn, 0.1, model='sticky')


def _same_function(f, g, tol=1e-7):
    return (len(f.starts) == len(g.starts) and np.array_equal(f.ramp, g.ramp)
            and np.allclose(f.starts, g.starts, atol=tol)
            and np.allclose(f.values[~f.ramp], g.values[~g.ramp], atol=tol)
            and abs(f.period - g.period) < tol)


def _assert_lemma_23_part_has(frictional, radius):
    """The part Lemma 23 builds for ``frictional`` has it as its frictionless squeeze function,
    and Algorithm A' plans both alike."""
    part = lemma_23_part(frictional, radius=radius)
    frictionless, _ = squeeze_function(part)
    assert _same_function(frictionless, frictional)
    ours, theirs = plan_step_ramp(frictionless), plan_step_ramp(frictional)
    assert ours.length == theirs.length
    apart = np.subtract(ours.gripper_angles, theirs.gripper_angles)    # equal up to a period
    assert np.allclose(np.abs(np.remainder(apart + 0.5 * frictional.period, frictional.period)
                              - 0.5 * frictional.period), 0.0, atol=1e-6)


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), share=st.floats(0.01, 0.99),
       angle=st.floats(0.0, TWO_PI), scale=st.floats(0.1, 10.0), float32=st.booleans())
def test_theorem_17_polygon_under_friction_is_a_frictionless_gp_part(seed, share, angle,
                                                                      scale, float32):
    """Rao 1993, Thm 17 by Lemma 23's construction, on random polygons at random poses and
    friction angles share * c_2, its outline also rounded to float32 (as geometry_msgs/Point32
    carries it): Gamma_f of the polygon is the frictionless Gamma of the
    GP-part built from it.  Below c_1 the part always exists.  Above it a fixed point can
    wedge at the end of its step (``deterministic_function``); when every step's does so at the
    same end, the width would have to rise (or fall) all the way round, no part exists, and the
    construction says so."""
    c, s = math.cos(angle), math.sin(angle)
    moved = scale * _polygon(seed) @ np.array([[c, s], [-s, c]])
    if float32:
        moved = moved.astype(np.float32).astype(np.float64)
    fn, _ = squeeze_function(GPPart.from_bulges(moved))
    bounds = theorem_19_bounds(fn)
    alpha = share * bounds.c2
    frictional = deterministic_function(fn, math.tan(alpha))
    if not frictional.has_steps:
        return
    step = ~frictional.ramp
    at_start = np.abs(frictional.values - frictional.starts)[step] <= 1e-9
    at_end = np.abs(frictional.ends - frictional.values)[step] <= 1e-9
    if at_start.all() or at_end.all():
        assert alpha >= bounds.c1
        with pytest.raises(InputError, match='no GP-part has this squeeze function'):
            lemma_23_part(frictional, radius=scale)
        return
    _assert_lemma_23_part_has(frictional, scale)


@pytest.mark.parametrize('sides', [3, 4, 5, 6, 8])
@pytest.mark.parametrize('share', [0.2, 0.5, 0.8])
def test_theorem_17_for_regular_polygons_and_rectangles_gives_the_texts_fan(sides, share):
    """Where the fan closes as printed (fixed points midway in their steps: rectangles and
    regular polygons) the built part is the text's: one straight edge per step, no arc but
    the ramps' about the centre, at friction angles share * c_2."""
    if sides == 4:
        points = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [0.0, 1.0]])
    else:
        t = np.arange(sides) * TWO_PI / sides
        points = np.stack((np.cos(t), np.sin(t)), axis=1)
    fn, _ = _squeeze(points)
    frictional = deterministic_function(fn, math.tan(share * theorem_19_bounds(fn).c2))
    _assert_lemma_23_part_has(frictional, 1.0)
    part = lemma_23_part(frictional)
    steps, ramps = int(np.sum(~frictional.ramp)), int(np.sum(frictional.ramp))
    assert len(part.vertices) == steps + ramps
    assert np.sum(part.bulges != 0.0) == ramps
    assert np.allclose(np.hypot(*part.vertices.T), 1.0)


def test_lemma_23_builds_a_fan_that_does_not_close_as_printed():
    """The text's fan needs the ratios cos(a - u) / cos(v - a) to multiply to 1 over half a
    turn; steps [0, 90) -> 30 and [90, 180) -> 135 (deg) give sqrt(3).  The built part has the
    function all the same."""
    fn = StepRampFunction(np.radians([0.0, 90.0, 180.0, 270.0]), [False] * 4,
                          np.radians([30.0, 135.0, 210.0, 315.0]))
    _assert_lemma_23_part_has(fn, 1.0)


def test_lemma_23_refuses_a_function_whose_width_would_rise_all_round():
    """Every fixed point at the start of its step, after a ramp: the width must rise across
    every step and stay on every ramp, so no part has this function."""
    fn = StepRampFunction(np.radians([0.0, 10.0, 90.0, 100.0, 180.0, 190.0, 270.0, 280.0]),
                          [True, False] * 4,
                          np.radians([np.nan, 10.0, np.nan, 100.0, np.nan, 190.0, np.nan, 280.0]))
    with pytest.raises(InputError, match='width must rise across the steps'):
        lemma_23_part(fn)
