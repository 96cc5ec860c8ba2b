"""Integration: ``/plan_orientation`` plans a part the same way at any pose (planner node over DDS).

The outline travels as ``geometry_msgs/Point32`` (float32); the planner's ``length_tolerance``
(default 1 um) is what keeps symmetric parts symmetric wherever they are drawn.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import regular_polygon
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec

pytestmark = pytest.mark.ros

PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation',))
HEX_NUT = [(0.007368, 0.001432), (0.002444, 0.007097), (-0.004924, 0.005665),
           (-0.007368, -0.001432), (-0.002444, -0.007097), (0.004924, -0.005665)]


@pytest.fixture(scope='module')
def planner(ros_node, start_nodes):
    from orienter_interfaces.srv import PlanOrientation
    from orienter_nodes.nodes.conversions import part_msg
    start_nodes(PLANNER)
    client = ros_node.create_client(PlanOrientation, '/plan_orientation')

    def plan(outline, **fields):
        request = PlanOrientation.Request(part=part_msg('p', np.asarray(outline)), **fields)
        return call_service(ros_node, client, request, timeout=20.0)

    return plan


def test_cad_rounded_hex_nut_is_one_squeeze_and_absorbs_the_tolerance(planner):
    response = planner(HEX_NUT, angular_tolerance=0.01)
    assert response.success, response.message
    assert response.plan_length == 1
    assert response.period == pytest.approx(math.pi / 3, abs=1e-9)
    assert len(response.final_orientations) == 6


POSES_PER_POLYGON = 50


def regular_period(k: int) -> float:
    """Period of Gamma of a regular k-gon: 2 pi / (k (1 + k mod 2)) (Rao 1993, Ch. 3 intro)."""
    return 2 * math.pi / (k * (1 + k % 2))


def regular_width(k: int, circumradius: float) -> float:
    """Smallest width of a regular k-gon: across flats (even k) or flat to vertex (odd k)."""
    apothem = circumradius * math.cos(math.pi / k)
    return 2 * apothem if k % 2 == 0 else circumradius + apothem


@pytest.mark.parametrize('k', range(3, 25))
def test_regular_polygons_at_random_poses_get_one_squeeze_and_their_period(planner, k):
    """The user's report: rotated and off the origin (size 10-200 mm, centre up to 0.1 m away,
    float32 points), even-sided ones got period 180 deg and several squeezes."""
    rng = np.random.default_rng(k)
    for _ in range(POSES_PER_POLYGON):
        theta, size = rng.uniform(0, 2 * math.pi), rng.uniform(0.01, 0.2)
        distance, direction = rng.uniform(0, 0.1), rng.uniform(0, 2 * math.pi)
        c, s = math.cos(theta), math.sin(theta)
        outline = (regular_polygon(k, size / 2) @ np.array([[c, s], [-s, c]])
                   + distance * np.array([math.cos(direction), math.sin(direction)]))
        response = planner(outline)
        where = f'{k}-gon, {size * 1e3:.1f} mm, turned {theta:.4f} rad, {distance:.4f} m out'
        assert response.success, f'{where}: {response.message}'
        assert response.plan_length == 1, where
        assert response.period == pytest.approx(regular_period(k), abs=1e-9), where
        assert len(response.final_orientations) == round(2 * math.pi / regular_period(k))
        assert response.final_width == pytest.approx(regular_width(k, size / 2), abs=2e-6), \
            where


def test_length_tolerance_is_declared_with_a_range(ros_node, planner):
    from rcl_interfaces.srv import DescribeParameters, GetParameters
    describe = ros_node.create_client(DescribeParameters, '/planner/describe_parameters')
    get = ros_node.create_client(GetParameters, '/planner/get_parameters')
    names = ['length_tolerance']
    descriptor = call_service(ros_node, describe, DescribeParameters.Request(names=names))
    (desc,) = descriptor.descriptors
    assert 'm' in desc.description and desc.floating_point_range
    assert desc.floating_point_range[0].from_value == 0.0
    (value,) = call_service(ros_node, get, GetParameters.Request(names=names)).values
    assert value.double_value == pytest.approx(1e-6)
