"""Integration: ``/plan_orientation`` under jaw friction (Rao 1993, Sec. 3.5), the planner in its
own process over DDS.

A request without the friction fields is answered exactly as the frictionless core plans it; with
a friction coefficient the answer names its case (guaranteed, deterministic model only, or no
guaranteed plan above c2) with atan mu, c1 and c2, each checked against the ROS-free core on the
same float32 outline.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.shapes import random_convex_polygon, regular_polygon
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL, FLOAT32_RTOL
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.planning.friction import (deterministic_function, friction_angle,
                                              theorem_19_bounds)
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.part_plan import plan_part, plan_part_with_friction
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.planning.wedging import wedging_orientations

pytestmark = pytest.mark.ros

RECTANGLE = np.array([[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]])


def _float32(outline) -> tuple[list, list]:
    """The outline as the planner receives it (geometry_msgs/Point32)."""
    v = np.asarray(outline, dtype=np.float32).astype(np.float64)
    return v[:, 0].tolist(), v[:, 1].tolist()


def _core(outline, **kwargs):
    """The core's friction plan of ``outline`` with the planner's default part limits."""
    xs, ys = _float32(outline)
    return plan_part_with_friction(xs, ys, [], coordinate_rtol=FLOAT32_RTOL,
                                   length_tol=DEFAULT_LENGTH_TOL, min_width=1e-3,
                                   symmetry_tol=1e-5, **kwargs)[0]


def _request(outline, **fields):
    from orienter_interfaces.srv import PlanOrientation
    return PlanOrientation.Request(part=part_msg('p', outline), **fields)


@pytest.mark.parametrize('seed', range(4))
def test_a_request_without_friction_fields_gets_the_frictionless_plan(planner, seed):
    outline = random_convex_polygon(5 + seed, np.random.default_rng(seed), 0.03)
    response = planner('plan_orientation', _request(outline))
    assert response.success, response.message
    xs, ys = _float32(outline)
    today, hull = plan_part(xs, ys, [], coordinate_rtol=FLOAT32_RTOL,
                            length_tol=DEFAULT_LENGTH_TOL, min_width=1e-3, symmetry_tol=1e-5)
    assert list(response.gripper_angles) == pytest.approx(today.gripper_angles, abs=1e-12)
    assert list(response.final_orientations) == pytest.approx(today.final_orientations,
                                                              abs=1e-12)
    assert response.period == pytest.approx(today.period, abs=1e-12)
    assert response.hull_vertices == hull
    assert response.message.startswith("part 'p': ") and 'friction' not in response.message
    assert response.friction_case == 'guaranteed'
    assert (response.friction_angle, response.friction_c1, response.friction_c2) == (0, 0, 0)
    explicit = planner('plan_orientation', _request(outline, friction_coefficient=0.0,
                                                    friction_model='deterministic'))
    assert list(explicit.gripper_angles) == list(response.gripper_angles)
    assert explicit.message == response.message


def test_fig_3_26_rectangle_at_mu_024_is_guaranteed(planner):
    response = planner('plan_orientation', _request(RECTANGLE, friction_coefficient=0.24))
    assert response.success, response.message
    core = _core(RECTANGLE, friction=0.24)
    assert response.friction_case == 'guaranteed' == core.case
    assert response.friction_angle == pytest.approx(math.atan(0.24))
    assert response.friction_c1 == pytest.approx(core.bounds.c1, abs=1e-9)
    assert response.friction_c2 == pytest.approx(core.bounds.c2, abs=1e-9)
    assert response.friction_angle < response.friction_c1
    assert list(response.gripper_angles) == pytest.approx(core.plan.gripper_angles, abs=1e-12)
    for words in ('guaranteed', 'predicted orientation', 'c1 =', 'c2 ='):
        assert words in response.message, response.message


def test_the_plan_cache_keeps_plans_per_friction_and_model(planner):
    """The same part asked at mu = 0, 0.24 (both models) and 0 again: each answer is the core's
    plan for its own mu and model, never one kept for another."""
    asks = [{}, {'friction_coefficient': 0.24},
            {'friction_coefficient': 0.24, 'friction_model': 'deterministic'}, {}]
    answers = [planner('plan_orientation', _request(RECTANGLE, **fields)) for fields in asks]
    cases = [a.friction_case for a in answers]
    assert cases == ['guaranteed', 'guaranteed', 'deterministic_only', 'guaranteed']
    for fields, answer in zip(asks, answers):
        core = _core(RECTANGLE, friction=fields.get('friction_coefficient', 0.0),
                     friction_model=fields.get('friction_model', 'non_deterministic'))
        assert list(answer.gripper_angles) == pytest.approx(core.plan.gripper_angles,
                                                            abs=1e-12)
    assert list(answers[0].gripper_angles) != list(answers[1].gripper_angles)
    assert list(answers[0].gripper_angles) == list(answers[3].gripper_angles)


def test_between_c1_and_c2_the_plan_holds_under_the_deterministic_model_only(planner):
    outline = random_convex_polygon(7, np.random.default_rng(11), 0.03)
    xs, ys = _float32(outline)
    gamma = squeeze_function(GPPart.from_bulges(np.array((xs, ys)).T, None))[0]
    bounds = theorem_19_bounds(gamma)
    mu = math.tan(0.5 * (max(bounds.c1, 0.0) + bounds.c2))
    response = planner('plan_orientation', _request(outline, friction_coefficient=mu))
    assert response.success, response.message
    assert response.friction_case == 'deterministic_only' == _core(outline, friction=mu).case
    assert 'deterministic friction model only' in response.message
    assert 'another orientation' in response.message
    gf = deterministic_function(gamma, mu, wedging_orientations(convex_hull(np.array((xs, ys)).T),
                                                            math.atan(mu)))
    starts = np.linspace(0.0, 2 * math.pi, 1440, endpoint=False)
    finals = apply_plan(gf, list(response.gripper_angles), starts) - response.gripper_angles[-1]
    off = np.mod(finals - response.final_orientations[0], response.period)
    assert np.all(np.minimum(off, response.period - off) < 1e-6)


@pytest.mark.parametrize('model', ['non_deterministic', 'deterministic'])
def test_above_c2_is_refused_naming_c1_and_c2(planner, model):
    core_bounds = _core(RECTANGLE, friction=0.24).bounds
    mu = math.tan(0.5 * (core_bounds.c2 + math.pi / 2))
    response = planner('plan_orientation', _request(RECTANGLE, friction_coefficient=mu,
                                                    friction_model=model))
    assert not response.success
    assert response.friction_case == 'no_guaranteed_plan'
    assert response.friction_angle == pytest.approx(friction_angle(mu))
    assert response.friction_c1 == pytest.approx(core_bounds.c1, abs=1e-9)
    assert response.friction_c2 == pytest.approx(core_bounds.c2, abs=1e-9)
    assert response.friction_angle > response.friction_c2
    c1, c2 = (f'{math.degrees(c):.4g} deg' for c in (core_bounds.c1, core_bounds.c2))
    assert f'c1 = {c1}' in response.message and f'c2 = {c2}' in response.message
    assert not response.gripper_angles


@pytest.mark.parametrize('fields, reason', [
    ({'friction_coefficient': float('nan')}, 'friction_coefficient must be a finite'),
    ({'friction_coefficient': -0.1}, 'friction_coefficient must lie in'),
    ({'friction_coefficient': 1e9}, 'friction_coefficient must lie in'),
    ({'friction_coefficient': 0.1, 'friction_model': 'sticky'}, "unknown friction_model"),
    ({'friction_coefficient': 0.1, 'action': 'push_grasp'}, 'frictionless jaws only'),
])
def test_bad_friction_requests_are_refused_with_a_reason(planner, fields, reason):
    response = planner('plan_orientation', _request(regular_polygon(5, 0.02), **fields))
    assert not response.success
    assert reason in response.message, response.message
    assert planner('plan_orientation', _request(regular_polygon(5, 0.02))).success
