"""Algorithm A' on step-ramp transfer functions of curved parts (Rao 1993, Sec. 3.2): the
dissertation's examples, completeness and optimality against brute force, both implementations
and the switch, and exact agreement with Algorithm A on polygons."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import (cut_disc, disc, filleted_rectangle, flattened_disc,
                                              pie, reuleaux_polygon, rounded_polygon)
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.algorithm_a_prime import (algorithm_a_prime, apply_plan,
                                                       plan_step_ramp)
from orienter_nodes.planning.orient import plan_orientation
from orienter_nodes.planning.push_grasp import push_grasp_function
from orienter_nodes.planning.step_ramp import squeeze_function

PIE = pie(5.0, math.radians(20.0))
STARTS = np.linspace(0.0, 2 * math.pi, 3600, endpoint=False)


def _final_orientations(fn, plan, starts=STARTS):
    """Distinct final orientations relative to the last gripper angle, modulo the period."""
    out = apply_plan(fn, plan.gripper_angles, starts) - plan.gripper_angles[-1]
    reduced = np.mod(out, plan.period)
    reduced[reduced > plan.period - 1e-7] = 0.0
    return np.unique(np.round(reduced, 7))


def _brute_force_length(fn, slack=1e-9):
    """The shortest plan length by brute force over arc widths (Goldberg's model, used by Rao
    1993, Thm 14): a plan acts on an arc of possible orientations, each action may place it
    anywhere, and the image of [t, t + w) is [F(t), F((t + w)-)].  The width that an arc of
    width w can be brought to is g(w) = min over t of F((t + w)-) - F(t); g is non-decreasing,
    so taking the narrowest image at every action is optimal.  The minimum over t is attained
    where t or t + w is a piece start (the difference is piecewise linear in t between those),
    and a dense grid of t is added as a check."""
    starts = np.concatenate([fn.starts + k * 2 * math.pi for k in (-1, 0, 1)])

    def narrowest(w):
        t = np.concatenate([starts, starts - w, np.linspace(0, 2 * math.pi, 20000)])
        return float(np.min(fn.lifted_before(t + w) - fn.lifted(t)))

    width, length = fn.period, 0
    while width > 1e-7:
        width = narrowest(width if length == 0 else width + slack)
        length += 1
        assert length < 1000
    return length


def _random_curved(seed):
    rng = np.random.default_rng(seed)
    kind = seed % 3
    if kind == 0:
        return rounded_polygon(int(rng.integers(3, 7)), rng)
    if kind == 1:
        return cut_disc(int(rng.integers(1, 5)), rng)
    return pie(1.0, rng.uniform(0.1, 1.2))


def test_fig_3_9_pie_plan_has_three_stages():
    """Rao 1993, Figs. 3.6, 3.9: Phi_1 the 70 deg step, Phi_2 both steps (140 deg, image
    40 deg), Phi_3 = T = 180 deg (image 130 deg): N = 3; the 40 deg ramp stays a ramp."""
    fn, d = squeeze_function(PIE)
    assert fn.ramp.sum() == 2
    assert np.degrees((fn.ends - fn.starts)[fn.ramp]) == pytest.approx([40.0, 40.0])
    assert math.degrees(fn.period) == pytest.approx(180.0)
    for method in ('box', 'measure', 'auto'):
        plan = plan_step_ramp(fn, diameter=d, method=method)
        assert plan.length == 3
        widths = [math.degrees(hi - lo) for lo, hi in plan.intervals]
        images = [math.degrees(hi - lo) for lo, hi in plan.images]
        assert widths == pytest.approx([70.0, 140.0, 180.0])
        assert images == pytest.approx([0.0, 40.0, 130.0])
        assert plan.final_width == pytest.approx(3.2139, abs=5e-5)
        assert len(_final_orientations(fn, plan)) == 1
        assert len(plan.final_orientations) == 2


@pytest.mark.parametrize('z_deg', [30.0, 15.0, 6.0, 3.0])
def test_thm_12_plan_length_grows_as_pi_minus_2z_over_z(z_deg):
    """Rao 1993, Thm 12, Fig. 3.11: one step of width 2 z, the rest a ramp; every iteration
    grows the interval by exactly z, so N ~ (pi - 2 z) / z, unbounded as z -> 0."""
    z = math.radians(z_deg)
    fn, _ = squeeze_function(flattened_disc(z))
    steps = (fn.ends - fn.starts)[~fn.ramp]
    assert steps == pytest.approx([2 * z, 2 * z])
    stages = algorithm_a_prime(fn, method='box')
    widths = np.array([hi - lo for lo, hi, _, _ in stages])
    assert np.diff(widths[:-1]) == pytest.approx(np.full(len(widths) - 2, z))
    assert 0 <= len(stages) - (math.pi - 2 * z) / z <= 2 + 1e-9
    assert len(algorithm_a_prime(fn, method='measure')) == len(stages)
    plan = plan_step_ramp(fn)
    assert len(_final_orientations(fn, plan)) == 1


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), action=st.sampled_from(['squeeze', 'push_grasp']))
def test_theorem_14_plans_are_the_shortest(seed, action):
    """Rao 1993, Thms 13-14: A' terminates, its plan orients the part, and no plan is
    shorter (brute force over arc widths), for squeezes and for push-grasps (Sec. 3.4: A'
    needs no fixed points inside the steps)."""
    part = _random_curved(seed)
    fn = squeeze_function(part)[0] if action == 'squeeze' else push_grasp_function(part)
    plan = plan_step_ramp(fn)
    assert plan.length == _brute_force_length(fn)
    assert len(_final_orientations(fn, plan)) == 1


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_box_measure_space_and_the_switch_agree(seed):
    fn, _ = squeeze_function(_random_curved(seed))
    box = algorithm_a_prime(fn, method='box')
    for other in (algorithm_a_prime(fn, method='measure'),
                  algorithm_a_prime(fn, method='auto', switch_after=1)):
        assert len(other) == len(box)
        assert [hi - lo for lo, hi, _, _ in other] == pytest.approx(
            [hi - lo for lo, hi, _, _ in box], abs=1e-9)
        images = np.array([b - a for _, _, a, b in other[1:]])
        assert np.all(images < np.array([hi - lo for lo, hi, _, _ in other[:-1]]))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(3, 24))
def test_a_prime_on_a_polygon_is_algorithm_a(seed, n):
    """Rao 1993, Lemma 17: on a step function A' gives Algorithm A's plan, here exactly."""
    v = random_convex_polygon(n, np.random.default_rng(seed))
    reference = plan_orientation(v)
    fn, d = squeeze_function(GPPart.from_bulges(v))
    plan = plan_step_ramp(fn, diameter=d)
    assert plan.length == reference.length
    turn = np.angle(np.exp(1j * (np.array(plan.gripper_angles)
                                 - np.array(reference.gripper_angles))))
    assert np.abs(turn) == pytest.approx(np.zeros(plan.length), abs=1e-12)
    assert np.ravel(plan.intervals) == pytest.approx(np.ravel(reference.intervals), abs=1e-12)
    assert np.ravel(plan.images) == pytest.approx(np.ravel(reference.images), abs=1e-12)
    assert plan.final_orientations == pytest.approx(reference.final_orientations, abs=1e-12)
    assert plan.period == reference.period
    assert plan.final_width == pytest.approx(reference.final_width, rel=1e-12)
    assert len(algorithm_a_prime(fn, method='measure')) == reference.length
    try:                                    # with a gripper-angle tolerance too
        tolerant = plan_orientation(v, angle_tolerance=0.01)
    except InputError as refusal:
        with pytest.raises(InputError, match='no plan absorbs'):
            plan_step_ramp(fn, angle_tolerance=0.01)
        assert 'no squeeze plan absorbs' in str(refusal)
    else:
        plan = plan_step_ramp(fn, diameter=d, angle_tolerance=0.01)
        assert np.ravel(plan.intervals) == pytest.approx(np.ravel(tolerant.intervals),
                                                         abs=1e-12)
        assert plan.margins == pytest.approx(tolerant.margins, abs=1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), angle=st.floats(0, 2 * math.pi),
       dx=st.floats(-50, 50), scale=st.floats(0.01, 100))
def test_plans_are_invariant_under_rigid_motion(seed, angle, dx, scale):
    """A turned, moved, scaled part: the same step widths, period and plan length; its steps
    turn by -angle (the part's orientation relative to the gripper) and d scales."""
    part = _random_curved(seed)
    moved = part.transformed(angle, (dx, 2 * dx), scale)
    fn, d = squeeze_function(part)
    fm, dm = squeeze_function(moved)
    assert len(fm.starts) == len(fn.starts)
    assert fm.period == pytest.approx(fn.period)
    assert sorted(fm.ends - fm.starts) == pytest.approx(sorted(fn.ends - fn.starts), abs=1e-8)
    shifted = np.sort(np.mod(fn.starts - angle, 2 * math.pi))
    gap = np.abs(np.sort(fm.starts)[:, None] - shifted[None, :])
    assert np.all(np.min(np.minimum(gap, 2 * math.pi - gap), axis=1) < 1e-8)
    plan, moved_plan = plan_step_ramp(fn, diameter=d), plan_step_ramp(fm, diameter=dm)
    assert moved_plan.length == plan.length
    assert moved_plan.final_width == pytest.approx(scale * plan.final_width, rel=1e-8)
    assert len(_final_orientations(fm, moved_plan)) == 1


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), angle=st.floats(0, 2 * math.pi),
       far=st.floats(0.0, 1.0))
def test_float32_rounding_keeps_the_plan_with_a_length_tolerance(seed, angle, far):
    """A part in metres (5 cm), turned, moved up to 1 m off the origin and rounded to float32
    (geometry_msgs/Point32): with a length tolerance covering the rounding (4 * 2^-24 * 1 m,
    docs/conventions.md) arcs concentric in the drawing stay concentric (the ramps survive) and
    the plan length and period are the drawing's."""
    part = _random_curved(seed).transformed(0.0, (0.0, 0.0), 0.05)
    moved = part.transformed(angle, (far, -far))
    rounded = GPPart.from_bulges(moved.vertices.astype(np.float32).astype(float),
                                 moved.bulges.astype(np.float32).astype(float))
    length_tol = 1e-6
    fn, _ = squeeze_function(part, length_tol)
    fr, _ = squeeze_function(rounded, length_tol)
    assert fr.ramp.sum() == fn.ramp.sum()
    assert fr.period == pytest.approx(fn.period)
    assert plan_step_ramp(fr).length == plan_step_ramp(fn).length


@pytest.mark.parametrize('part', [disc(1.0), reuleaux_polygon(3), reuleaux_polygon(5, 0.02)])
def test_constant_width_parts_are_always_oriented(part):
    """Rao 1993, Sec. 1.4.3 and Sec. 3.2 (footnote): Gamma is the identity, no action is
    needed, the part is not refused."""
    fn, d = squeeze_function(part)
    assert not fn.has_steps
    plan = plan_step_ramp(fn, diameter=d)
    assert plan.length == 0 and plan.period == 0.0 and plan.final_orientations == ()
    assert plan.final_width == pytest.approx(float(d(1.0)))
    assert np.allclose(apply_plan(fn, plan.gripper_angles, STARTS), STARTS)
    assert np.allclose(fn(STARTS), STARTS)


def test_refusals_name_the_problem():
    fn, _ = squeeze_function(PIE)
    with pytest.raises(InputError, match='unknown method'):
        plan_step_ramp(fn, method='fastest')
    with pytest.raises(InputError, match='angle_tolerance'):
        plan_step_ramp(fn, angle_tolerance=-1.0)
    with pytest.raises(InputError, match='no plan absorbs'):
        plan_step_ramp(fn, angle_tolerance=0.5)
    long, _ = squeeze_function(flattened_disc(math.radians(1.0)))
    with pytest.raises(InputError, match='more than 50 actions'):
        algorithm_a_prime(long, max_stages=50)
    assert len(algorithm_a_prime(long, max_stages=500)) == 180


@settings(max_examples=25, deadline=None)
@given(angle=st.floats(0, 2 * math.pi), far=st.floats(0.0, 1.0),
       fillet=st.floats(0.001, 0.009))
def test_a_rounded_filleted_rectangle_keeps_its_symmetry(angle, far, fillet):
    """A 40 x 20 mm plate with four fillets, turned, moved and rounded to float32: with the
    planner's tolerances (1 um, 1e-5 rad) its Gamma keeps period pi (a quarter turn for a
    square) and the plan of the drawing."""
    for width, period in ((0.04, math.pi), (0.02, 0.5 * math.pi)):
        part = filleted_rectangle(width, 0.02, fillet)
        moved = part.transformed(angle, (far, far))
        rounded = GPPart.from_bulges(moved.vertices.astype(np.float32).astype(float),
                                     moved.bulges.astype(np.float32).astype(float))
        drawing, _ = squeeze_function(part)
        fn, _ = squeeze_function(rounded, 1e-6, 1e-5)
        assert drawing.period == pytest.approx(period)
        assert fn.period == pytest.approx(period)
        assert plan_step_ramp(fn).length == plan_step_ramp(drawing).length
