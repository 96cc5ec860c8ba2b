"""Integration: the ``registration`` scenario against real planner and camera processes.

Until the gripper node offers ``/gripper/grasp_two_axis``, the test process plays the gripper: it
serves ``/gripper/place_part`` and ``/gripper/grasp_two_axis`` with the App. B model (one grasp
from the placed orientation), and publishes the part on /gripper/part_shape and its pose on
/gripper/part_pose, exactly as the gripper node will.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.scenarios import load, ScenarioContext
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.two_axis import grasp_two_axis

pytestmark = pytest.mark.ros

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
NODES = (NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                  ready_services=('/plan_registration_mark',)),
         NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                  ready_services=('/camera/set_mark', '/camera/capture')))


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes, tmp_path_factory):
    """The cell config and a test-process stand-in gripper."""
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.msg import PartShape
    from orienter_interfaces.srv import GraspTwoAxis, PlacePart
    from orienter_nodes.nodes import qos
    from orienter_nodes.nodes.conversions import part_msg
    from orienter_nodes.orchestrator.scenarios.registration import pair_widths
    running = start_nodes(*NODES)
    cfg = cell_config.load(REPO_ROOT / 'config' / 'cell.yaml')
    name = cfg.sections['registration']['part']
    outline = np.asarray(cfg.parts[name], dtype=np.float32).astype(float)
    shape_pub = ros_node.create_publisher(PartShape, '/gripper/part_shape', qos.PART_SHAPE)
    pose_pub = ros_node.create_publisher(Pose2D, '/gripper/part_pose', 10)
    shape_pub.publish(part_msg(name, outline))
    gripper = {'rng': np.random.default_rng(7), 'refuse': '', 'grasps': [], 'placed': []}

    def on_place(request, response):
        pose = request.pose
        gripper['placed'].append((pose.x, pose.y, pose.theta))
        shape_pub.publish(request.part)
        pose_pub.publish(pose)
        response.success, response.message = True, 'placed'
        return response

    def on_grasp(request, response):
        if gripper['refuse']:
            response.success, response.message = False, gripper['refuse']
            return response
        placed = gripper['placed'].pop() if gripper['placed'] else None
        start = placed[2] if placed else gripper['rng'].uniform(0, 2 * math.pi)
        x, y, psi = grasp_two_axis(outline, start, request.gripper_angle,
                                   request.axis_angle)[0]
        pose_pub.publish(Pose2D(x=x, y=y, theta=psi))
        widths = pair_widths(outline, (x, y, psi), request.gripper_angle, request.axis_angle)
        response.success, response.message = True, 'grasped'
        response.first_pair_width, response.second_pair_width = widths
        response.final_pose = Pose2D(x=x, y=y, theta=psi)
        gripper['grasps'].append((x, y, psi))
        return response

    services = [ros_node.create_service(GraspTwoAxis, '/gripper/grasp_two_axis', on_grasp),
                ros_node.create_service(PlacePart, '/gripper/place_part', on_place)]
    out = tmp_path_factory.mktemp('scenario')
    ctx = ScenarioContext(node=ros_node, cell=running, config=cfg,
                          rng=np.random.default_rng(0), out_dir=out, log=lambda m: None,
                          plots=False)
    yield ctx, gripper
    for service in services:
        ros_node.destroy_service(service)


@pytest.mark.parametrize('place_service', ['/gripper/place_part', ''])
def test_scenario_reports_the_estimated_pose_beside_the_true_one(cell, place_service):
    ctx, gripper = cell
    ctx.config.sections['registration']['place_service'] = place_service
    scenario = load('registration')
    for _ in range(3):
        result = scenario.run(ctx)
        assert result.ok, '\n'.join(result.lines)
        x, y, psi = gripper['grasps'][-1]
        true_row = next(line for line in result.lines if line.startswith('true'))
        est_row = next(line for line in result.lines if line.startswith('estimated'))
        assert true_row.split()[1:4] == [f'{x * 1e3:.3f}', f'{y * 1e3:.3f}',
                                         f'{math.degrees(psi) % 360:.2f}']
        assert est_row.split()[1:4] == true_row.split()[1:4]   # the pose is a known one
        start = next(line for line in result.lines if line.startswith('random start'))
        assert ('chosen by the gripper' in start) == (place_service == '')
    ctx.cell.check()


def test_scenario_fails_with_the_gripper_s_reason(cell):
    ctx, gripper = cell
    gripper['refuse'] = 'the jaws are jammed'
    try:
        result = load('registration').run(ctx)
    finally:
        gripper['refuse'] = ''
    assert not result.ok
    assert 'grasp_two_axis refused: the jaws are jammed' in result.summary
