"""Integration: ``/plan_recognition`` on the planner node in its own process, over DDS.

The returned tree is walked here from its messages alone (the documented semantics of
RecognitionNode.msg), with the analytic gripper of the core as the part; every refusal comes back
as ``success: false`` with a reason, and the node keeps answering.
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import regular_polygon
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.recognition import AnalyticGripper
from orienter_nodes.planning.squeeze import SqueezeFunction
from support import fig_2_7_parts

pytestmark = pytest.mark.ros

PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_recognition',))
D1, D2 = 0.010, 0.015      # m: the widths d1, d2 of Rao 1993, Figs. 2.7, 2.9-2.10
ORIENTATION_TOL = 1e-7     # rad


@pytest.fixture(scope='module')
def plan(ros_node, start_nodes):
    from orienter_interfaces.srv import PlanRecognition
    cell = start_nodes(PLANNER)
    client = ros_node.create_client(PlanRecognition, '/plan_recognition')

    def call(parts, **fields):
        from orienter_nodes.nodes.conversions import part_msg
        request = PlanRecognition.Request(
            parts=[part_msg(n, np.asarray(o, dtype=float).reshape(-1, 2)) for n, o in parts],
            **fields)
        return call_service(ros_node, client, request, timeout=30.0)

    call.cell = cell
    return call


def walk(nodes, gripper):
    """Run a RecognitionNode[] tree on ``gripper``; returns (leaf node, number of grasps)."""
    index, grasps = 0, 0
    while not nodes[index].is_leaf:
        node = nodes[index]
        width = gripper(node.rotate_by)
        grasps += 1
        hits = [c for lo, hi, c in zip(node.branch_lo, node.branch_hi, node.branch_child)
                if lo <= width < hi]
        assert len(hits) == 1, (index, width, list(node.branch_lo), list(node.branch_hi))
        index = hits[0]
    return nodes[index], grasps


def test_e8_set_gets_a_depth_two_tree_that_identifies_every_start(plan):
    parts = fig_2_7_parts(D1, D2)
    response = plan(list(parts.items()))
    assert response.success, response.message
    assert response.depth == 2 and len(response.nodes) == 7
    assert response.n_stable == 7 and len(response.groups) == 0
    assert sum(n.is_leaf for n in response.nodes) == 4
    root = response.nodes[0]
    assert root.rotate_by == 0.0 and len(root.branch_child) == 2
    for child in root.branch_child:    # Fig. 2.10: grasp, rotate 90 deg, grasp
        node = response.nodes[child]
        assert abs(math.remainder(node.rotate_by - math.pi / 2, math.pi)) < node.margin
    for name, outline in parts.items():
        squeeze = SqueezeFunction.from_outline(np.asarray(outline, dtype=float))
        for psi in np.linspace(0.0, 2 * math.pi, 25, endpoint=False):
            gripper = AnalyticGripper(squeeze, psi, beta=1.0)
            leaf, grasps = walk(response.nodes, gripper)
            assert set(leaf.candidate_parts) == {name} and grasps == 2
            (orientation,), (period,) = leaf.candidate_orientations, leaf.candidate_periods
            off = (gripper.relative - orientation) % period
            assert min(off, period - off) < ORIENTATION_TOL


def test_optimal_planner_over_dds_is_as_short(plan):
    response = plan(list(fig_2_7_parts(D1, D2).items()), planner='optimal')
    assert response.success, response.message
    assert response.depth == 2


def test_congruent_parts_are_reported_indistinguishable_with_the_reason(plan):
    # coordinates exact in float32 (multiples of 2^-10 m) and a quarter turn (x, y) -> (-y, x)
    triangle = np.array([(0.0, 0.0), (0.03125, 0.0), (0.0, 0.0234375)])
    turned = triangle[:, ::-1] * (-1.0, 1.0)
    response = plan([('a', triangle), ('b', turned), ('c', regular_polygon(4, 0.02))])
    assert response.success, response.message
    (group,) = response.groups
    assert sorted(group.parts) == ['a', 'b'] and group.exact
    assert 'Theorem 4' in group.reason
    leaves = [n for n in response.nodes if n.is_leaf]
    assert any(set(n.candidate_parts) == {'a', 'b'} and n.reason for n in leaves)
    assert any(set(n.candidate_parts) == {'c'} for n in leaves)


def test_symmetric_parts_keep_their_period_through_float32(plan):
    response = plan([('hexagon', regular_polygon(6, 0.02)), ('square', regular_polygon(4, 0.02))])
    assert response.success, response.message
    periods = {p: t for n in response.nodes for p, t in zip(n.candidate_parts,
                                                             n.candidate_periods)}
    assert periods['hexagon'] == pytest.approx(math.pi / 3)
    assert periods['square'] == pytest.approx(math.pi / 2)
    assert response.depth == 1 and len(response.nodes) == 3


SQUARE = [(0.0, 0.0), (0.01, 0.0), (0.01, 0.01), (0.0, 0.01)]
TRIANGLE = [(0.0, 0.0), (0.02, 0.0), (0.005, 0.01)]


def rectangles(n):
    """n rectangles of one height: their flat orientations share one width (a clique of n)."""
    return [(f'r{k}', [(0, 0), (0.02 + 0.001 * k, 0), (0.02 + 0.001 * k, 0.01), (0, 0.01)])
            for k in range(n)]


@pytest.mark.parametrize('parts, fields, reason', [
    ([('a', SQUARE), ('a', TRIANGLE)], {}, 'duplicate part names: a'),
    ([], {}, 'empty'),
    ([('rod', [(0, 0), (0.01, 0.01), (0.02, 0.02)])], {}, "'rod'"),
    ([('dot', [(0, 0), (0, 0), (0, 0)])], {}, 'distinct point'),
    ([('two', [(0, 0), (0.01, 0)])], {}, 'at least 3'),
    ([('nan', [(0, 0), (math.nan, 0), (0, 0.01)])], {}, 'finite'),
    ([(f'p{k}', np.array(SQUARE) * (1 + 0.01 * k)) for k in range(51)], {},
     '51 parts requested; the limit is max_parts=50'),
    ([('disc', regular_polygon(80, 0.02))], {}, 'limit is max_faces=64'),
    ([('sq', SQUARE)], {'planner': 'greedy'}, 'unknown planner'),
    ([('sq', SQUARE)], {'sensor_tolerance': -1e-4}, 'sensor_tolerance'),
    ([('sq', SQUARE)], {'sensor_tolerance': math.nan}, 'finite'),
    ([('sq', SQUARE)], {'sensor_tolerance': 0.5}, 'sensor_tolerance'),
    (rectangles(13), {'planner': 'optimal'}, 'max_clique=12'),
])
def test_bad_requests_are_refused_with_a_reason(plan, parts, fields, reason):
    response = plan(parts, **fields)
    assert not response.success
    assert reason.lower() in response.message.lower(), response.message
    assert len(response.nodes) == 0
    # the node is still alive and still answers a good request
    assert plan([('sq', SQUARE), ('tri', TRIANGLE)]).success
    plan.cell.check()


def test_too_large_a_clique_for_optimal_is_fine_for_suboptimal(plan):
    response = plan(rectangles(13))
    assert response.success, response.message
    assert response.depth >= 2


def test_float32_outlines_keep_their_classes_with_the_class_tolerance():
    from orienter_nodes.geometry.hull import convex_hull
    from orienter_nodes.geometry.shapes import random_convex_polygon
    from orienter_nodes.planning.recognition import SensorFunction

    def float32_sensor(hull, tol):
        return SensorFunction.from_squeeze(SqueezeFunction(hull, symmetry_tol=tol), class_tol=tol)

    for sides in (3, 4, 5, 6, 8):
        hull = convex_hull(regular_polygon(sides, 0.02).astype(np.float32).astype(float))
        sensor = float32_sensor(hull, 1e-5)
        period = 2 * math.pi / sides if sides % 2 == 0 else math.pi / sides   # Rao 1993, Sec. 3.1
        assert sensor.n_classes == 1 and sensor.period == pytest.approx(period)
        # once the period is read, the squeeze function's steps are exact copies, so the
        # classes stay one even without the class tolerance
        unsnapped = SensorFunction.from_squeeze(SqueezeFunction(hull, symmetry_tol=1e-5))
        assert unsnapped.n_classes == 1
        assert 0.0 <= sensor.class_orientation[0] < sensor.period
    rng = np.random.default_rng(4)
    for _ in range(20):
        outline = random_convex_polygon(int(rng.integers(3, 12)), rng, 0.03)
        exact = SensorFunction.from_squeeze(SqueezeFunction.from_outline(outline))
        sent = float32_sensor(convex_hull(outline.astype(np.float32).astype(float)), 1e-5)
        assert sent.n_classes == exact.n_classes
        assert np.allclose(np.sort(sent.class_width), np.sort(exact.class_width), rtol=1e-6)


def test_symmetric_parts_sent_at_an_angle_get_the_plan_they_get_at_the_origin(plan):
    """The service plans within the planner's length_tolerance: regular polygons turned and
    moved (float32 on the wire) gain no stable orientations, twins or depth."""
    sides = (4, 6, 8, 12)
    parts = {f'gon{k}': regular_polygon(k, 0.015) for k in sides}
    rng = np.random.default_rng(11)

    def outline(response):
        return (response.depth, response.n_stable, response.pseudo_twin_pairs,
                sorted(tuple(sorted(g.parts)) for g in response.groups))

    origin = plan(list(parts.items()), sensor_tolerance=1e-4)
    assert origin.success, origin.message
    assert origin.n_stable == sum(k // 2 for k in sides)    # a flush edge each, in [0, pi)
    for _ in range(5):
        moved = []
        for name, o in parts.items():
            a = float(rng.uniform(0, 2 * math.pi))
            turn = np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
            moved.append((name, o @ turn + rng.uniform(-0.5, 0.5, 2)))
        response = plan(moved, sensor_tolerance=1e-4)
        assert response.success, response.message
        assert outline(response) == outline(origin)
    plan.cell.check()
