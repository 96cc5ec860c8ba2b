"""Push-grasp plans (Rao 1993, Sec. 3.4): the push function, Gamma o p, the pie of
Figs. 3.19-3.21, and one final orientation over 2 pi for asymmetric parts where a squeeze plan
leaves two."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import cut_disc, disc, pie, rounded_polygon
from orienter_nodes.geometry.shapes import l_shape, rectangle, regular_polygon, triangle_345
from orienter_nodes.planning.algorithm_a_prime import apply_plan, plan_step_ramp
from orienter_nodes.planning.push_grasp import (plan_push_grasp, push_function,
                                                push_grasp_function)
from orienter_nodes.planning.step_ramp import squeeze_function

PIE = pie(5.0, math.radians(20.0))
PIE_COM = (0.0, 2.5)
STARTS = np.linspace(0.0, 2 * math.pi, 7200, endpoint=False)


def _outcomes(fn, angles):
    """Distinct final orientations over 2 pi (world frame) from dense starts."""
    out = np.mod(apply_plan(fn, angles, STARTS), 2 * math.pi)
    out[out > 2 * math.pi - 1e-7] = 0.0
    return np.unique(np.round(out, 7))


def test_fig_3_20_push_function_of_the_pie():
    """Rao 1993, Figs. 3.19-3.21: p has its step boundaries at the maxima of r (0, 142.12,
    217.88 deg) and its values at the minima (70, 180, 290 deg); period 2 pi."""
    p = push_function(PIE, PIE_COM)
    assert not p.ramp.any()
    assert np.degrees(p.starts) == pytest.approx([0.0, 142.12, 217.88], abs=5e-3)
    assert np.degrees(np.mod(p.values, 2 * math.pi)) == pytest.approx([70.0, 180.0, 290.0])
    assert p.period == pytest.approx(2 * math.pi)


def test_fig_3_21_push_grasp_plan_of_the_pie():
    """A' on Gamma o p: Phi_1 = 142.1 deg, Phi_2 = 284.2 deg (image 140 deg), Phi_3 = 2 pi;
    A''s plan leaves one orientation over 2 pi, where the squeeze plan leaves two, 180 deg
    apart."""
    fn = push_grasp_function(PIE, PIE_COM)
    assert fn.period == pytest.approx(2 * math.pi)
    for method in ('box', 'measure'):
        plan = plan_push_grasp(PIE, PIE_COM, method=method)
        assert plan.length == 3
        widths = [math.degrees(hi - lo) for lo, hi in plan.intervals]
        assert widths == pytest.approx([142.12, 284.24, 360.0], abs=5e-3)
        assert math.degrees(plan.images[1][1] - plan.images[1][0]) == pytest.approx(140.0)
        assert len(plan.final_orientations) == 1
        assert len(_outcomes(fn, plan.gripper_angles)) == 1
    squeeze, _ = squeeze_function(PIE)
    squeeze_plan = plan_step_ramp(squeeze)
    ends = _outcomes(squeeze, squeeze_plan.gripper_angles)
    assert len(ends) == 2
    assert math.degrees(ends[1] - ends[0]) == pytest.approx(180.0)


PRINTED_PUSH_ANGLES = np.radians([0.0, -56.0, -128.0])
"""Rao 1993, Fig. 3.21: the push angles of the pie's 3-step push-grasp plan, in execution order."""


def _rotations(angles):
    """The gripper's rotation (rad, in (-pi, pi]) from each step to the next."""
    return -np.angle(np.exp(-1j * np.diff(angles)))


def test_fig_3_21_printed_plan_is_a_primes_plan_in_the_same_convention():
    """The printed push angles are this project's gripper angles unchanged.

    Rao 1993, Sec. 3.4 orients the gripper "at angle alpha with respect a fixed world frame" and
    pushes "in direction alpha + pi/2"; here the gripper angle beta is counter-clockwise from the
    world x axis and the lower jaw pushes along the gripper's +y axis, i.e. along beta + pi/2:
    alpha = beta, with no sign flip and no offset.  Through this identity the printed plan is
    A''s measure-space plan (Eq. 3.1 gives 0, -55, -126.1 deg): every rotation between two steps
    differs from A''s by less than that step's margin (the slack Eq. 3.1 leaves), and the plan
    leaves one orientation, A''s final orientation relative to the last gripper.  Leaving one orientation alone cannot tell the conventions
    apart: the pie with its centre of mass on its axis is mirror-symmetric, so the mirrored
    (negated) plan orients it too; the margins do tell them apart.

    The plan 0, 65, 125 deg that `make demo` prints for the pie is not this plan because it is a
    different part: a uniform pie has its centre of mass at 2 R sin(a) / (3 a) = 3.27 from the
    apex, not at Fig. 3.19's assumed 2.5.  The fixed points stay at 70, 180 and 290 deg (a side
    flush, the arc's top), but the maxima of r move from 142.12 and 217.88 deg to 129.95 and
    230.05 deg, so the steps, A''s plan and the printed plan's outcome change.  Neither a
    convention nor a defect."""
    fn = push_grasp_function(PIE, PIE_COM)
    plan = plan_push_grasp(PIE, PIE_COM, method='measure')
    printed_off = np.abs(_rotations(PRINTED_PUSH_ANGLES) - _rotations(plan.gripper_angles))
    assert np.all(printed_off < np.array(plan.margins[1:]))
    mirrored_off = np.abs(_rotations(-PRINTED_PUSH_ANGLES) - _rotations(plan.gripper_angles))
    assert np.all(mirrored_off > np.array(plan.margins[1:]))
    printed_ends = _outcomes(fn, PRINTED_PUSH_ANGLES)
    assert len(printed_ends) == 1
    assert len(_outcomes(fn, -PRINTED_PUSH_ANGLES)) == 1
    final = np.mod(plan.gripper_angles[-1] + plan.final_orientations[0], 2 * math.pi)
    shift = PRINTED_PUSH_ANGLES[-1] - plan.gripper_angles[-1]
    assert np.angle(np.exp(1j * (printed_ends[0] - final - shift))) == pytest.approx(0, abs=1e-6)


def test_fig_3_21_printed_plan_needs_the_figures_centre_of_mass():
    """With the uniform pie's own centre of mass the maxima of r sit where the normal from the
    centre of mass meets the arc's end corners, the fixed points are unchanged, and the printed
    plan no longer leaves one orientation, while A''s plan for that part does."""
    half = math.radians(20.0)
    com = PIE.centre_of_mass()
    assert com[0] == pytest.approx(0.0, abs=1e-12)
    assert com[1] == pytest.approx(2 * 5.0 * math.sin(half) / (3 * half))
    corner = math.degrees(math.atan2(5.0 * math.cos(half) - com[1], 5.0 * math.sin(half)))
    p = push_function(PIE)
    assert np.degrees(p.starts) == pytest.approx([0.0, 90.0 + corner, 270.0 - corner], abs=1e-6)
    assert np.degrees(np.mod(p.values, 2 * math.pi)) == pytest.approx([70.0, 180.0, 290.0])
    fn = push_grasp_function(PIE)
    assert len(_outcomes(fn, PRINTED_PUSH_ANGLES)) > 1
    assert len(_outcomes(fn, plan_push_grasp(PIE).gripper_angles)) == 1


ASYMMETRIC = {
    'triangle_345': GPPart.from_bulges(triangle_345()),
    'l_shape': GPPart.from_bulges(l_shape()),
    'pie': PIE,
}


@pytest.mark.parametrize('name', sorted(ASYMMETRIC))
def test_push_grasp_leaves_one_orientation_where_squeezing_leaves_two(name):
    part = ASYMMETRIC[name]
    push_plan = plan_push_grasp(part)
    assert push_plan.period == pytest.approx(2 * math.pi)
    assert len(_outcomes(push_grasp_function(part), push_plan.gripper_angles)) == 1
    squeeze, _ = squeeze_function(part)
    assert len(_outcomes(squeeze, plan_step_ramp(squeeze).gripper_angles)) == 2


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), kind=st.sampled_from(['rounded', 'cut']))
def test_random_curved_parts_push_grasp_to_one_orientation(seed, kind):
    rng = np.random.default_rng(seed)
    part = rounded_polygon(int(rng.integers(3, 8)), rng) if kind == 'rounded' \
        else cut_disc(int(rng.integers(1, 5)), rng)
    fn = push_grasp_function(part)
    plan = plan_push_grasp(part)
    ends = _outcomes(fn, plan.gripper_angles)
    assert len(ends) == round(2 * math.pi / plan.period)
    if plan.period == pytest.approx(2 * math.pi):
        squeeze, _ = squeeze_function(part)
        if squeeze.period == pytest.approx(math.pi):
            assert len(_outcomes(squeeze, plan_step_ramp(squeeze).gripper_angles)) == 2


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), centred=st.booleans())
def test_push_grasp_function_is_gamma_after_p(seed, centred):
    """Gamma o p as pieces equals Gamma(p(phi)) point by point; with the centre of mass at the
    disc's centre the push has ramps (r constant while the lower jaw touches an arc)."""
    rng = np.random.default_rng(seed)
    part = cut_disc(int(rng.integers(1, 5)), rng)
    com = (0.0, 0.0) if centred else None
    push = push_function(part, com)
    if centred:
        assert push.ramp.any()
    squeeze, _ = squeeze_function(part)
    composed = push_grasp_function(part, com)
    phi = rng.uniform(0, 2 * math.pi, 2000)
    cuts = np.concatenate((push.starts, composed.starts, squeeze.starts))
    gap = np.abs(np.angle(np.exp(1j * (phi[:, None] - cuts[None, :]))))
    away = phi[np.min(gap, axis=1) > 1e-6]
    direct = np.angle(np.exp(1j * (composed(away) - squeeze(push(away)))))
    assert np.abs(direct) == pytest.approx(np.zeros(len(away)), abs=1e-9)


@pytest.mark.parametrize('outline, order', [(rectangle(2.0, 1.0), 2), (regular_polygon(5), 5)])
def test_symmetric_convex_homogeneous_parts_keep_their_symmetry(outline, order):
    """The period stays below 2 pi only for a rotationally symmetric, convex, homogeneous
    part: its radius function has the part's symmetry."""
    plan = plan_push_grasp(GPPart.from_bulges(outline))
    assert plan.period == pytest.approx(2 * math.pi / order)


def test_an_off_centre_mass_breaks_the_symmetry():
    square = GPPart.from_bulges(regular_polygon(4))
    assert plan_push_grasp(square).period == pytest.approx(0.5 * math.pi)
    assert plan_push_grasp(square, (0.2, 0.1)).period == pytest.approx(2 * math.pi)


def test_a_disc_is_oriented_by_pushing_only_when_its_mass_is_off_centre():
    """A uniform disc needs no action (Gamma and p are the identity); with the centre of mass
    off the centre one push-grasp turns it to one orientation (mass nearest the lower jaw)."""
    part = disc(1.0)
    assert not push_grasp_function(part).has_steps
    assert plan_push_grasp(part).length == 0
    fn = push_grasp_function(part, (0.3, 0.0))
    plan = plan_push_grasp(part, (0.3, 0.0))
    assert plan.length == 1
    ends = _outcomes(fn, plan.gripper_angles)
    assert len(ends) == 1


def test_push_grasp_refuses_a_bad_centre_of_mass():
    with pytest.raises(InputError, match='centre of mass'):
        plan_push_grasp(PIE, (math.nan, 1.0))
