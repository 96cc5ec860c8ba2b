"""Integration: a gripper with jaw friction and the planner, each in its own process over DDS.

The client reads the gripper's ``contact_friction`` through its parameter service, asks
``/plan_orientation`` for a plan at that friction and has ``/gripper/execute_plan`` run it from
random orientations: the guaranteed plan ends where it says (Rao 1993, Sec. 3.5; Theorem 19).
"""

import math

import numpy as np
import pytest

from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, get_parameter,
                                                    run_action, service_client)
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.sim.trials import final_errors

pytestmark = pytest.mark.ros

MU = 0.24
NODES = (NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                  ready_services=('/plan_orientation',)),
         NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false', '-p', f'contact_friction:={MU}'),
                  ready_services=('/gripper/place_part',),
                  ready_actions=('/gripper/execute_plan',)))
RECTANGLE = np.array([[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]])


def test_a_plan_for_the_grippers_friction_orients_the_part_in_the_gripper(ros_node,
                                                                         start_nodes):
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.action import ExecutePlan
    from orienter_interfaces.srv import PlacePart, PlanOrientation
    start_nodes(*NODES, timeout=60.0)
    mu = get_parameter(ros_node, '/gripper', 'contact_friction')
    assert mu == pytest.approx(MU)
    planner = service_client(ros_node, PlanOrientation, '/plan_orientation')
    place = service_client(ros_node, PlacePart, '/gripper/place_part')
    execute = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
    part = part_msg('rectangle', RECTANGLE)
    plan = call_service(ros_node, planner, PlanOrientation.Request(
        part=part, friction_coefficient=mu, angular_tolerance=math.radians(1.0)), timeout=30.0)
    assert plan.success and plan.friction_case == 'guaranteed', plan.message
    rng = np.random.default_rng(24)
    for psi in rng.uniform(0.0, 2 * math.pi, 4):
        x, y, theta = centred_pose(RECTANGLE, float(psi))
        assert call_service(ros_node, place, PlacePart.Request(
            part=part, pose=Pose2D(x=x, y=y, theta=theta))).success
        accepted, result = run_action(ros_node, execute, ExecutePlan.Goal(
            gripper_angles=list(plan.gripper_angles), action='squeeze'), timeout=120.0)
        assert accepted and result.success, result.message if accepted else 'rejected'
        final = (result.final_pose.theta - plan.gripper_angles[-1]) % (2 * math.pi)
        error = final_errors([final], plan.final_orientations, plan.period)[0]
        assert error < math.radians(1.0), (math.degrees(psi), math.degrees(final))


def test_friction_scenario_plans_for_the_grippers_friction(ros_node, start_nodes, tmp_path):
    import pathlib
    from orienter_nodes.orchestrator import config as cell_config
    from orienter_nodes.orchestrator.scenarios import load, ScenarioContext
    root = pathlib.Path(__file__).resolve().parents[1]
    cell = start_nodes(*NODES, timeout=60.0)
    cfg = cell_config.load(root / 'config' / 'cell.yaml')
    cfg.sections['friction'] = {**cfg.sections['friction'], 'trials': 6,
                                'params_file': str(root / 'config' / 'gripper.yaml')}
    ctx = ScenarioContext(node=ros_node, cell=cell, config=cfg, rng=np.random.default_rng(5),
                          out_dir=tmp_path, log=lambda m: None, plots=True)
    result = load('friction').run(ctx)
    report = '\n'.join(result.lines)
    assert result.ok, report
    assert f'at mu = {MU:g}' in result.lines[0] and 'contact_friction of /gripper' in report
    assert 'plan under friction' in report and '100% of 6 simulated trials' in report
    assert (tmp_path / 'friction_rectangle_2to1.png').stat().st_size > 10_000
