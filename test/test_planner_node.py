"""Integration: the planner node in its own process, called over DDS.

Good requests get verified plans; every malformed request gets ``success: false`` and a reason,
and the node keeps answering afterwards.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import random_convex_polygon, regular_polygon
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.squeeze import SqueezeFunction

pytestmark = pytest.mark.ros

PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation',))


@pytest.fixture(scope='module')
def planner(ros_node, start_nodes):
    from orienter_interfaces.srv import PlanOrientation
    cell = start_nodes(PLANNER)
    client = ros_node.create_client(PlanOrientation, '/plan_orientation')

    def plan(outline=None, points=None, **fields):
        from geometry_msgs.msg import Point32
        from orienter_nodes.nodes.conversions import part_msg
        request = PlanOrientation.Request(part=part_msg('p', outline if outline is not None
                                                        else np.zeros((0, 2))), **fields)
        if points is not None:
            request.part.outline.points = [Point32(x=x, y=y) for x, y in points]
        return call_service(ros_node, client, request, timeout=20.0)

    plan.cell = cell
    return plan


def test_square_gets_one_squeeze_and_a_verified_plan(planner):
    response = planner(regular_polygon(4, 0.02))
    assert response.success, response.message
    assert response.plan_length == 1 == len(response.gripper_angles)
    assert response.period == pytest.approx(math.pi / 2)
    assert len(response.final_orientations) == 4
    assert response.final_width == pytest.approx(0.02 * math.sqrt(2), rel=1e-5)
    assert response.hull_vertices == 4


@pytest.mark.parametrize('k', range(3, 13))
def test_regular_polygons_need_one_squeeze_despite_float32_outlines(planner, k):
    """Point32 rounds the outline to float32; symmetry is still detected (period 2pi/(k(1+k%2)))."""
    response = planner(regular_polygon(k, 0.02, phase=0.3))
    assert response.success, response.message
    assert response.plan_length == 1
    assert response.period == pytest.approx(2 * math.pi / (k * (1 + k % 2)), rel=1e-6)
    assert len(response.final_orientations) == round(2 * math.pi / response.period)


def test_random_part_plan_orients_from_every_start(planner):
    outline = random_convex_polygon(9, np.random.default_rng(3), 0.03)
    response = planner(outline)
    assert response.success, response.message
    squeeze = SqueezeFunction.from_outline(outline)
    finals = apply_plan(squeeze, list(response.gripper_angles),
                        np.linspace(0, 2 * math.pi, 720, endpoint=False))
    rel = np.mod(finals - response.gripper_angles[-1], response.period)
    spread = (np.ptp(np.unwrap(rel * 2 * math.pi / response.period))
              * response.period / (2 * math.pi))
    assert spread < 1e-5
    assert len(response.step_margins) == response.plan_length
    assert all(m > 0 for m in response.step_margins)


@pytest.mark.parametrize('points, fields, reason', [
    ([], {}, 'at least 3'),
    ([(0.0, 0.0), (0.01, 0.0)], {}, 'at least 3'),
    ([(0.0, 0.0), (0.01, 0.01), (0.02, 0.02), (0.03, 0.03)], {}, 'on one line'),
    ([(0.0, 0.0), (float('nan'), 0.0), (0.0, 0.01)], {}, 'finite'),
    ([(0.0, 0.0), (float('inf'), 0.0), (0.0, 0.01)], {}, 'finite'),
    ([(0.0, 0.0), (0.01, 0.0), (0.0, 0.01)], {'action': 'throw'}, 'unknown action'),
    ([(0.0, 0.0), (0.01, 0.0), (0.0, 0.01)], {'angular_tolerance': float('nan')}, 'finite'),
    ([(0.0, 0.0), (0.01, 0.0), (0.0, 0.01)], {'angular_tolerance': -0.1}, 'angular_tolerance'),
    ([(0.0, 0.0), (0.01, 0.0), (0.0, 0.01)], {'angular_tolerance': 3.0}, 'angular_tolerance'),
])
def test_bad_requests_are_refused_with_a_reason(planner, points, fields, reason):
    response = planner(points=points, **fields)
    assert not response.success
    assert reason.lower() in response.message.lower(), response.message
    # the node is still alive and still answers a good request
    assert planner(regular_polygon(5, 0.02)).success
    planner.cell.check()


def test_too_many_points_is_refused_not_crashing(planner):
    rng = np.random.default_rng(0)
    response = planner(points=[tuple(p) for p in rng.normal(size=(100_001, 2)) * 0.01])
    assert not response.success
    assert '100000' in response.message.replace(',', '').replace('_', '')
    assert planner(regular_polygon(3, 0.02)).success


def test_huge_tolerance_that_no_plan_absorbs_is_explained(planner):
    # 2:1 rectangle: the second stage's image (90 deg) must fit the 126.87 deg step with +-tol
    # to spare, so no plan absorbs more than about 0.32 rad.
    rectangle = np.array([[0.0, 0.0], [0.04, 0.0], [0.04, 0.02], [0.0, 0.02]])
    assert planner(rectangle, angular_tolerance=0.1).success
    response = planner(rectangle, angular_tolerance=0.45)
    assert not response.success
    assert 'tolerance' in response.message
