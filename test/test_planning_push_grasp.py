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
    the printed plan 0, -56, -128 deg and A''s own plan each leave one orientation over 2 pi,
    where the squeeze plan leaves two, 180 deg apart."""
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
    assert len(_outcomes(fn, np.radians([0.0, -56.0, -128.0]))) == 1
    squeeze, _ = squeeze_function(PIE)
    squeeze_plan = plan_step_ramp(squeeze)
    ends = _outcomes(squeeze, squeeze_plan.gripper_angles)
    assert len(ends) == 2
    assert math.degrees(ends[1] - ends[0]) == pytest.approx(180.0)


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
