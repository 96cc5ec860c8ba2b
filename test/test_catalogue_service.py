"""Integration: ``/check_catalogue`` on the planner node, called over DDS.

The dissertation's twin pairs E4 and E5 among default parts come back as exact Theorem 4
groups with verdicts that say so; a catalogue large enough for the worker processes gets the
verdicts of the in-process check of the same float32 outlines; hostile requests are refused with
a reason and the node keeps answering.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry import gp_shapes, shapes
from orienter_nodes.geometry.tolerances import FLOAT32_RTOL
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.design.catalogue import (
    CataloguePart, check_catalogue, CheckSettings, CHUNK_PARTS)
from orienter_nodes.planning.design.twin_examples import e4_pair, e5_pair
from orienter_nodes.planning.part_plan import plan_part

pytestmark = pytest.mark.ros

MAX_PARTS = 60
PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ros_args=('-p', f'catalogue_max_parts:={MAX_PARTS}'),
                   ready_services=('/check_catalogue',))


@pytest.fixture(scope='module')
def check(ros_node, start_nodes):
    from orienter_interfaces.srv import CheckCatalogue
    from orienter_nodes.nodes.conversions import part_msg
    start_nodes(PLANNER)
    client = ros_node.create_client(CheckCatalogue, '/check_catalogue')

    def call(parts, timeout=120.0, **fields):
        request = CheckCatalogue.Request(
            parts=[part_msg(p.name, p.points, p.bulges) for p in parts], **fields)
        return call_service(ros_node, client, request, timeout=timeout)

    return call


def float32(part: CataloguePart) -> CataloguePart:
    """The part as the service sees it (geometry_msgs/Point32 rounds to float32)."""
    return CataloguePart(part.name, part.points.astype(np.float32).astype(float), part.bulges)


def test_e4_and_e5_are_theorem_4_groups(check):
    pie = gp_shapes.pie(0.04, math.radians(20.0))
    parts = [*e4_pair(0.3), CataloguePart('square', shapes.regular_polygon(4, 0.02)),
             *e5_pair(), CataloguePart('l_shape', np.array(
                 [(0, 0), (0.04, 0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0, 0.03)])),
             CataloguePart('pie', pie.vertices, tuple(pie.bulges))]
    response = check(parts)
    assert response.success, response.message
    assert [v.part for v in response.verdicts] == [p.name for p in parts]
    exact = sorted(tuple(sorted(g.parts)) for g in response.indistinguishable if g.exact)
    assert exact == [('e4_hexagon', 'e4_triangle'), ('e5_p', 'e5_q')]
    by_name = {v.part: v for v in response.verdicts}
    for name in ('e4_triangle', 'e4_hexagon', 'e5_p', 'e5_q'):
        assert not by_name[name].feedable and 'Theorem 4' in by_name[name].reason
    assert by_name['square'].feedable and by_name['l_shape'].feedable
    assert response.recognition_depth >= 1
    for part in parts:
        plan, _ = plan_part(*float32(part).points.T, part.bulges, length_tol=1e-6,
                            coordinate_rtol=FLOAT32_RTOL, symmetry_tol=1e-5)
        assert by_name[part.name].squeeze_plan_length == plan.length
    mark = by_name['l_shape']
    assert mark.mark_separation > 0.0
    assert by_name['pie'].mark_separation == 0.0 and by_name['pie'].push_grasp_plan_length > 0
    assert 'Theorem 4' in response.report and 'e5_q' in response.report


def test_a_large_catalogue_matches_the_in_process_check(check):
    rng = np.random.default_rng(7)
    parts = [CataloguePart(f'p{i}', shapes.random_convex_polygon(int(rng.integers(3, 9)), rng,
                                                                  0.02))
             for i in range(CHUNK_PARTS * 3)]
    response = check(parts, sensor_tolerance=2e-4)
    assert response.success, response.message
    expected = check_catalogue([float32(p) for p in parts],
                               CheckSettings(sensor_tolerance=2e-4, coordinate_rtol=FLOAT32_RTOL,
                                             min_width=1e-3), workers=1)
    got = [(v.part, v.feedable, v.squeeze_plan_length, v.push_grasp_plan_length,
            v.stable_orientations) for v in response.verdicts]
    want = [(c.name, v.feedable, c.squeeze.length, c.push_grasp.length, c.stable_orientations)
            for c, v in zip(expected.parts, expected.verdicts)]
    assert got == want
    assert response.recognition_depth == expected.recognition_depth


@pytest.mark.parametrize('case', ['empty', 'too_many', 'nan', 'sensor', 'angular', 'duplicate',
                                  'huge', 'too_few_points'])
def test_refusals_have_reasons_and_the_node_answers_after(check, case):
    square = CataloguePart('square', shapes.regular_polygon(4, 0.02))
    parts, fields = [square], {}
    if case == 'empty':
        parts = []
    elif case == 'too_many':
        parts = [CataloguePart(f's{i}', square.points) for i in range(MAX_PARTS + 1)]
    elif case == 'nan':
        parts = [CataloguePart('bad', np.array([(0, 0), (math.nan, 0), (0, 0.02)]))]
    elif case == 'sensor':
        fields = {'sensor_tolerance': -1e-3}
    elif case == 'angular':
        fields = {'angular_tolerance': 2.0}
    elif case == 'duplicate':
        parts = [square, square]
    elif case == 'huge':
        parts = [CataloguePart('big', square.points * 1000.0)]
    elif case == 'too_few_points':
        parts = [CataloguePart('rod', np.array([(0.0, 0.0), (0.02, 0.0)]))]
    response = check(parts, **fields)
    assert not response.success
    assert len(response.message) > 20 and not response.verdicts
    after = check([square])
    assert after.success and after.verdicts[0].feedable
