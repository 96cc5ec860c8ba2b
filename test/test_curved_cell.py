"""Acceptance through DDS: a filleted plate drawn in CAD is imported, planned (squeeze and
push-grasp) by /plan_orientation and executed by the simulated gripper to the predicted
orientation (Rao 1993, Secs. 3.2-3.4); recognition refuses arcs with a reason."""

import math

import ezdxf
import numpy as np
import pytest

from orienter_nodes.geometry import gp_shapes
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.cad_outline import read_dxf_outline
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, run_action,
                                                    service_client)
from orienter_nodes.orchestrator.supervisor import NodeSpec

pytestmark = pytest.mark.ros

AGREEMENT = math.radians(1.0)
STARTS = (0.3, 1.9, 4.4)          # rad, initial part orientations
SPECS = (
    NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
             ready_services=('/plan_orientation', '/plan_recognition')),
    NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
             ros_args=('-p', 'real_time:=false'), ready_services=('/gripper/place_part',),
             ready_actions=('/gripper/execute_plan',)),
)


@pytest.fixture(scope='module')
def plate(tmp_path_factory):
    """The PartShape of a 60 x 30 mm plate with 5 mm fillets, read from a DXF drawing in mm."""
    from orienter_nodes.nodes.conversions import part_msg
    part = gp_shapes.filleted_rectangle(60.0, 30.0, 5.0).transformed(0.2, (4.0, -3.0))
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = 4
    doc.modelspace().add_lwpolyline([(x, y, 0, 0, b) for (x, y), b in
                                     zip(part.vertices, part.bulges)], format='xyseb', close=True)
    path = tmp_path_factory.mktemp('cad') / 'plate.dxf'
    doc.saveas(path)
    points, bulges, _ = read_dxf_outline(path)
    return part_msg('plate', points, bulges)


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    return start_nodes(*SPECS, timeout=60.0)


def _plan(ros_node, part, action):
    from orienter_interfaces.srv import PlanOrientation
    client = service_client(ros_node, PlanOrientation, '/plan_orientation')
    return call_service(ros_node, client, PlanOrientation.Request(part=part, action=action),
                        timeout=30.0)


@pytest.mark.parametrize('action, finals', [('squeeze', 2), ('push_grasp', 2)])
def test_cad_plate_is_planned_and_executed_to_the_prediction(ros_node, cell, plate, action,
                                                             finals):
    """The plate is symmetric, convex and homogeneous: its push-grasp period stays pi.  The
    gripper pushes the plan's push distance."""
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.action import ExecutePlan
    from orienter_interfaces.srv import PlacePart
    plan = _plan(ros_node, plate, action)
    assert plan.success, plan.message
    assert len(plan.final_orientations) == finals and plan.plan_length >= 1
    # Rao 1993, Sec. 3.4: a push-grasp plan says how far to push; a squeeze plan pushes nothing.
    assert (plan.push_distance > 0.0) == (action == 'push_grasp'), plan.push_distance
    place = service_client(ros_node, PlacePart, '/gripper/place_part')
    execute = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
    for psi in STARTS:
        placed = call_service(ros_node, place, PlacePart.Request(
            part=plate, pose=Pose2D(x=0.0, y=0.0, theta=psi)), timeout=20.0)
        assert placed.success, placed.message
        accepted, result = run_action(ros_node, execute, ExecutePlan.Goal(
            gripper_angles=list(plan.gripper_angles), action=action,
            push_distance=plan.push_distance), timeout=120.0)
        assert accepted and result.success, result.message
        got = wrap(result.final_pose.theta - plan.gripper_angles[-1])
        error = min(abs(wrap(got - f + math.pi) - math.pi) for f in plan.final_orientations)
        assert error < AGREEMENT, (psi, math.degrees(got), np.degrees(plan.final_orientations))
    cell.check()


def test_pie_push_grasp_leaves_one_orientation(ros_node, cell):
    from orienter_nodes.nodes.conversions import part_msg
    pie = gp_shapes.pie(0.04, math.radians(10.0))
    squeeze = _plan(ros_node, part_msg('pie', pie.vertices, pie.bulges), 'squeeze')
    push = _plan(ros_node, part_msg('pie', pie.vertices, pie.bulges), 'push_grasp')
    assert squeeze.success and push.success, (squeeze.message, push.message)
    assert len(squeeze.final_orientations) == 2 and len(push.final_orientations) == 1
    assert math.isclose(push.period, 2 * math.pi)


def test_constant_width_and_bad_bulges(ros_node, cell):
    from orienter_nodes.nodes.conversions import part_msg
    disc = gp_shapes.disc(0.02)
    answer = _plan(ros_node, part_msg('disc', disc.vertices, disc.bulges), 'squeeze')
    assert answer.success and answer.plan_length == 0 and 'always oriented' in answer.message
    bad = part_msg('bad', disc.vertices, [1.0])
    answer = _plan(ros_node, bad, 'squeeze')
    assert not answer.success and 'bulge' in answer.message


def test_recognition_refuses_arcs_with_a_reason(ros_node, cell, plate):
    from orienter_interfaces.srv import PlanRecognition
    from orienter_nodes.nodes.conversions import part_msg
    client = service_client(ros_node, PlanRecognition, '/plan_recognition')
    square = part_msg('square', [(0, 0), (0.02, 0), (0.02, 0.02), (0, 0.02)])
    answer = call_service(ros_node, client, PlanRecognition.Request(parts=[plate, square]),
                          timeout=30.0)
    assert not answer.success and 'arcs are not supported by recognition' in answer.message
