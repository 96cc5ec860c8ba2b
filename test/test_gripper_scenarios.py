"""End to end: the ``gripper`` and ``registration`` scenarios on real node processes: planner,
camera and the simulated gripper (as fast as possible), over DDS, with nothing played by the
test process.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.ros_client import get_parameter, ParameterUnavailable
from orienter_nodes.orchestrator.scenarios import load, ScenarioContext
from orienter_nodes.orchestrator.supervisor import NodeSpec

pytestmark = pytest.mark.ros

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
NODES = (NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                  ready_services=('/plan_orientation', '/plan_registration_mark')),
         NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                  ready_services=('/camera/set_mark', '/camera/capture')),
         NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false'),
                  ready_services=('/gripper/place_part', '/gripper/grasp_two_axis'),
                  ready_actions=('/gripper/execute_plan',)))


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    return start_nodes(*NODES, timeout=60.0)


def context(ros_node, cell, tmp_path, seed):
    cfg = cell_config.load(REPO_ROOT / 'config' / 'cell.yaml')
    return ScenarioContext(node=ros_node, cell=cell, config=cfg,
                           rng=np.random.default_rng(seed), out_dir=tmp_path,
                           log=lambda m: None, plots=False)


@pytest.mark.parametrize('seed', [2026, 7])
def test_gripper_scenario_orients_every_default_part(ros_node, cell, tmp_path, seed):
    ctx = context(ros_node, cell, tmp_path, seed)
    result = load('gripper').run(ctx)
    assert result.ok, '\n'.join(result.lines)
    assert result.lines[0].startswith('plans with angular_tolerance 1.000° (the angular_accuracy '
                                      'of /gripper: 1.000°)'), result.lines[0]
    rows = [row.split() for row in result.lines[2:-1]]
    squeezed = [row for row in rows if row[1] != '(push)']
    pushed = [row[0] for row in rows if row[1] == '(push)']
    assert [row[0] for row in squeezed] == list(ctx.config.parts) + list(ctx.config.curved_parts)
    assert set(pushed) == set(ctx.config.sections['gripper']['push_grasp'])
    assert 'pie' in ctx.config.curved_parts and 'pie' in pushed
    for row in squeezed:
        margin = row[3]
        assert margin == 'any' or float(margin.rstrip('°')) >= 1.0, row
    cell.check()


COARSE = NodeSpec('coarse_gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false', '-p', 'angular_accuracy:=0.3',
                            '-r', '__ns:=/coarse'),
                  ready_services=('/coarse/gripper/place_part',),
                  ready_actions=('/coarse/gripper/execute_plan',))
"""A second gripper, 17.2 deg accurate: l_shape's shortest plan has a 2.7 deg margin, another
plan of the same length has 18.9 deg; the trapezoid's plans have at most 14.9 deg."""


def test_gripper_scenario_plans_with_the_accuracy_of_the_gripper_it_drives(
        ros_node, cell, start_nodes, tmp_path):
    coarse = start_nodes(COARSE, timeout=60.0)
    ctx = context(ros_node, cell, tmp_path, 3)
    names = ('rectangle_2to1', 'l_shape', 'isosceles_trapezoid')
    ctx.config.parts = {name: ctx.config.parts[name] for name in names}
    ctx.config.sections['gripper'] = {
        **ctx.config.sections['gripper'], 'gripper_node': '/coarse/gripper',
        'place_service': '/coarse/gripper/place_part', 'action': '/coarse/gripper/execute_plan'}
    result = load('gripper').run(ctx)
    report = '\n'.join(result.lines)
    assert result.lines[0].startswith('plans with angular_tolerance 17.189°'), report
    rows = result.lines[2:5]
    assert [row.split()[0] for row in rows] == list(names), report
    for row in rows[:2]:
        assert float(row.split()[3].rstrip('°')) >= math.degrees(0.3), report
        assert 'ok (' in row, report
    assert 'refused' in rows[2], report
    assert 'largest tolerance that works is 0.259573 rad' in rows[2], report
    assert not result.ok
    coarse.check()


def test_a_gripper_whose_accuracy_cannot_be_read_fails_the_scenario_with_the_reason(
        ros_node, cell, tmp_path):
    with pytest.raises(ParameterUnavailable, match='/gripper has no parameter no_such_thing'):
        get_parameter(ros_node, '/gripper', 'no_such_thing')
    ctx = context(ros_node, cell, tmp_path, 0)
    ctx.config.sections['gripper'] = {**ctx.config.sections['gripper'],
                                      'gripper_node': '/no_gripper'}
    result = load('gripper').run(ctx)
    assert not result.ok
    assert result.summary.startswith("cannot read the gripper's angular accuracy: node "
                                     '/no_gripper is not available'), result.summary


@pytest.mark.parametrize('seed', [0, 1, 2])
def test_registration_scenario_with_the_simulated_two_axis_gripper(ros_node, cell, tmp_path,
                                                                   seed):
    ctx = context(ros_node, cell, tmp_path, seed)
    result = load('registration').run(ctx)
    assert result.ok, '\n'.join(result.lines)
    true_row = next(line for line in result.lines if line.startswith('true'))
    est_row = next(line for line in result.lines if line.startswith('estimated'))
    truth = [float(v) for v in true_row.split()[1:4]]
    estimate = [float(v) for v in est_row.split()[1:4]]
    assert math.hypot(truth[0] - estimate[0], truth[1] - estimate[1]) < 0.1     # mm
    # The physics ends where App. B predicts: measured widths equal the predicted extents.
    widths = next(line for line in result.lines if line.startswith('jaw widths'))
    numbers = [float(t.rstrip('),')) for t in widths.replace('(', ' ').split()
               if t.rstrip('),').replace('.', '', 1).isdigit()]
    first, first_pred, second, second_pred = numbers
    assert first == pytest.approx(first_pred, rel=5e-3)
    assert second == pytest.approx(second_pred, rel=5e-3)
    cell.check()
