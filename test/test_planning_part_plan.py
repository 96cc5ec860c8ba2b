"""plan_part: the orientation service's planner for polygons and GP-parts, squeeze and push-grasp
(Algorithm A on polygons, Algorithm A' otherwise; Rao 1993, Secs. 3.2-3.4)."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import gp_shapes
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.fast_plan import plan_outline
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.friction import plan_with_friction, theorem_19_bounds
from orienter_nodes.planning.part_plan import plan_part, plan_part_with_friction
from orienter_nodes.planning.push_grasp import push_grasp_function
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.planning.wedging import wedging_orientations

STARTS = 2000
SYMMETRY_TOL = 1e-5      # rad, the planner's symmetry_tolerance (config/planner.yaml)
ASYMMETRIC = {
    'pie': gp_shapes.pie(0.05, math.radians(10.0)),
    'rounded_hexagon': gp_shapes.rounded_polygon(6, np.random.default_rng(5), 0.03),
    'cut_disc': gp_shapes.cut_disc(3, np.random.default_rng(8), 0.02),
}


def _args(part):
    return part.vertices[:, 0].tolist(), part.vertices[:, 1].tolist(), part.bulges.tolist()


def _spread(psi, centre):
    return np.abs(wrap(psi - centre + math.pi) - math.pi)


def test_polygon_squeeze_is_the_kernel_plan():
    rng = np.random.default_rng(3)
    for _ in range(5):
        v = random_convex_polygon(7, rng, 0.03)
        got, hull = plan_part(v[:, 0].tolist(), v[:, 1].tolist(), [])
        want, want_hull = plan_outline(v[:, 0].tolist(), v[:, 1].tolist())
        assert got == want and hull == want_hull


@pytest.mark.parametrize('name', sorted(ASYMMETRIC))
def test_push_grasp_leaves_one_orientation_where_squeeze_leaves_two(name):
    """Every start ends at the plan's final orientation; one over 2 pi for a push-grasp."""
    part = ASYMMETRIC[name]
    rng = np.random.default_rng(11)
    starts = rng.uniform(0.0, 2 * math.pi, STARTS)
    squeeze, _ = squeeze_function(part)
    push_grasp = push_grasp_function(part)
    for action, fn, count in (('squeeze', squeeze, 2), ('push_grasp', push_grasp, 1)):
        plan, _ = plan_part(*_args(part), action=action)
        assert len(plan.final_orientations) == count
        assert math.isclose(plan.period, 2 * math.pi / count)
        final = wrap(apply_plan(fn, plan.gripper_angles, starts) - plan.gripper_angles[-1])
        distance = np.min([_spread(final, f) for f in plan.final_orientations], axis=0)
        assert np.max(distance) < 1e-6


@pytest.mark.parametrize('part', [gp_shapes.disc(0.02), gp_shapes.reuleaux_polygon(5, 0.02)])
def test_constant_width_is_always_oriented(part):
    plan, _ = plan_part(*_args(part), action='squeeze')
    assert plan.gripper_angles == () and plan.final_orientations == () and plan.period == 0.0
    assert plan.final_width > 0.0


def test_curved_plan_invariant_under_rotation_and_float32():
    """The plan's length and the final orientation relative to the part do not change when
    the drawing is turned, moved and rounded to float32 (coordinate_rtol covers the lengths,
    the planner's symmetry_tolerance, 1e-5 rad, the centre of mass moved by the rounding)."""
    part = gp_shapes.filleted_rectangle(0.06, 0.03, 0.005)
    base, _ = plan_part(*_args(part), action='push_grasp', coordinate_rtol=2 ** -24,
                            symmetry_tol=SYMMETRY_TOL)
    rng = np.random.default_rng(4)
    for _ in range(5):
        angle = rng.uniform(0, 2 * math.pi)
        moved = part.transformed(angle, rng.uniform(-0.05, 0.05, 2), rng.uniform(0.5, 2.0))
        v = moved.vertices.astype(np.float32).astype(np.float64)
        plan, _ = plan_part(v[:, 0].tolist(), v[:, 1].tolist(), moved.bulges.tolist(),
                            action='push_grasp', coordinate_rtol=2 ** -24,
                            symmetry_tol=SYMMETRY_TOL)
        assert len(plan.gripper_angles) == len(base.gripper_angles)
        assert math.isclose(plan.period, base.period, abs_tol=1e-9)
        # orientation psi of the moved drawing is psi + angle of the original
        assert min(_spread(np.array([plan.final_orientations[0] + angle]), f)[0]
                   for f in base.final_orientations) < 1e-6


@pytest.mark.parametrize('kwargs, words', [
    ({'action': 'wiggle'}, 'unknown action'),
    ({'bulges': [0.5, 0.0]}, 'bulges'),
    ({'min_width': 0.05}, 'thick'),
    ({'max_vertices': 3}, 'at most 3'),
])
def test_refusals_say_why(kwargs, words):
    part = gp_shapes.pie(0.05, math.radians(10.0))
    xs, ys, bulges = _args(part)
    bulges = kwargs.pop('bulges', bulges)
    with pytest.raises(InputError, match=words):
        plan_part(xs, ys, bulges, **kwargs)


@pytest.mark.parametrize('action', ['squeeze', 'push_grasp'])
def test_a_vanishing_bulge_is_a_straight_edge(action):
    """A bulge whose arc departs from its chord by less than the length tolerance (here 1e-82)
    plans as the polygon; no arc centre 1e80 m away."""
    triangle = np.array([(0.015625, 0.0), (-0.0078125, 0.0135316), (-0.0078125, -0.0135316)])
    xs, ys = triangle[:, 0].tolist(), triangle[:, 1].tolist()
    got, _ = plan_part(xs, ys, [0.0, 0.0, 2e-82], action=action)
    want, _ = plan_part(xs, ys, [0.0, 0.0, 0.0] if action == 'push_grasp' else [],
                        action=action)
    assert got.gripper_angles == pytest.approx(want.gripper_angles, abs=1e-12)
    assert got.final_orientations == pytest.approx(want.final_orientations, abs=1e-12)


@pytest.mark.parametrize('model', ['deterministic', 'non_deterministic'])
def test_without_friction_the_friction_entry_point_is_todays_plan(model):
    rng = np.random.default_rng(21)
    parts = [GPPart.from_bulges(random_convex_polygon(6, rng, 0.03))] + list(ASYMMETRIC.values())
    for part in parts:
        for action in ('squeeze', 'push_grasp'):
            got, features = plan_part_with_friction(*_args(part), friction=0.0,
                                                    friction_model=model, action=action)
            assert (got.plan, features) == plan_part(*_args(part), action=action)
            assert got.case == 'guaranteed' and got.alpha == 0.0


@pytest.mark.parametrize('seed', range(6))
def test_a_polygon_under_friction_is_planned_from_its_hull_whatever_the_points(seed):
    """Interior points and the order of the points change nothing: the plan is
    ``plan_with_friction`` on the hull's squeeze function and the hull's contact-chord friction
    orientations, as the frictionless plan is the hull's."""
    rng = np.random.default_rng(seed)
    hull = random_convex_polygon(int(rng.integers(3, 9)), rng, 0.03)
    inner = 0.3 * rng.uniform(-0.01, 0.01, (5, 2))
    cloud = rng.permutation(np.concatenate((hull, inner)))
    fn, diameter = squeeze_function(GPPart.from_bulges(hull))
    mu = 0.05 + 0.05 * seed
    zones = wedging_orientations(hull, math.atan(mu))
    for model in ('deterministic', 'non_deterministic'):
        try:
            want = plan_with_friction(fn, mu, model=model, diameter=diameter, zones=zones)
        except InputError as refusal:
            with pytest.raises(InputError, match='c1 = .* c2 = '):
                plan_part_with_friction(cloud[:, 0].tolist(), cloud[:, 1].tolist(), [],
                                        friction=mu, friction_model=model)
            assert 'c2' in str(refusal)
            continue
        got, vertices = plan_part_with_friction(cloud[:, 0].tolist(), cloud[:, 1].tolist(), [],
                                                friction=mu, friction_model=model)
        assert vertices == len(hull)
        assert got.case == want.case and got.bounds == want.bounds
        assert np.allclose(got.plan.gripper_angles, want.plan.gripper_angles, atol=1e-12)


def test_a_curved_part_under_friction_uses_its_step_ramp_function():
    part = ASYMMETRIC['pie']
    fn, diameter = squeeze_function(part)
    mu = 0.5 * math.tan(max(theorem_19_bounds(fn).c1, 0.0)) or 0.01
    got, _ = plan_part_with_friction(*_args(part), friction=mu)
    want = plan_with_friction(fn, mu, diameter=diameter)
    assert got.case == want.case and got.plan == want.plan


@pytest.mark.parametrize('kwargs, reason', [
    ({'friction': 0.1, 'action': 'push_grasp'}, 'frictionless jaws only'),
    ({'friction': -1.0}, 'friction coefficient must be in'),
    ({'friction': float('nan')}, 'friction coefficient must be in'),
    ({'friction': 0.1, 'friction_model': 'sticky'}, 'unknown friction model'),
    ({'friction': 0.1, 'action': 'throw'}, 'unknown action'),
])
def test_friction_requests_the_core_cannot_plan_are_refused(kwargs, reason):
    v = random_convex_polygon(5, np.random.default_rng(2), 0.03)
    with pytest.raises(InputError, match=reason):
        plan_part_with_friction(v[:, 0].tolist(), v[:, 1].tolist(), [], **kwargs)
