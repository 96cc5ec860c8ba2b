"""Parameters that tell the truth, and part sizes in the interface's unit.

* Every parameter is read-only (``set_parameters`` refuses it, naming it) or dynamic (honoured at
  the next request).
* A name a node does not declare, in a params file or on the command line, stops it at start
  with the name, instead of being ignored.
* An integer given for a double parameter is taken as that double.
* ``--help`` lists every parameter with its type, default, range and whether it is read-only.
* The plan services refuse parts larger than ``max_part_size`` and say when the size reads like
  millimetres.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from orienter_nodes.geometry.hull import convex_hull, exceeds_size, maximum_width
from orienter_nodes.geometry.shapes import random_convex_polygon, regular_polygon
from orienter_nodes.orchestrator.ros_client import call_service, get_parameter
from orienter_nodes.orchestrator.supervisor import NodeSpec

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]

PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation', '/plan_registration_mark',
                                   '/plan_recognition'))
GRIPPER = NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                   ros_args=('-p', 'contact_friction:=1'),
                   ready_services=('/gripper/place_part',))


def node_parameter_lists():
    """(executable module, its parameters) of every node executable."""
    from orienter_nodes.nodes import (camera_node, gripper_node, hex_module_node, hex_world_node,
                                      planner_node, recognizer_node)
    return [('orienter_nodes.nodes.camera_node', camera_node.PARAMS),
            ('orienter_nodes.nodes.gripper_node', gripper_node.PARAMS),
            ('orienter_nodes.nodes.hex_module_node', hex_module_node.PARAMS),
            ('orienter_nodes.nodes.hex_world_node', hex_world_node.PARAMS),
            ('orienter_nodes.nodes.planner_node', planner_node.planner_params()),
            ('orienter_nodes.nodes.recognizer_node', recognizer_node.NODE_PARAMS)]


# ------------------------------------------------------------------------------ without ROS
def test_a_parameter_is_read_only_unless_dynamic():
    for _, params in node_parameter_lists():
        for p in params:
            assert p.descriptor().read_only is (not p.dynamic), p.name


def test_the_part_size_is_the_largest_distance_at_any_pose():
    rng = np.random.default_rng(5)
    for _ in range(200):
        outline = random_convex_polygon(int(rng.integers(3, 30)), rng, float(rng.uniform(0.01, 2)))
        brute = max(np.hypot(*(a - b)) for a in outline for b in outline)
        theta, offset = rng.uniform(0, 2 * np.pi), rng.uniform(-5, 5, 2)
        c, s = np.cos(theta), np.sin(theta)
        moved = outline @ np.array([[c, s], [-s, c]]) + offset
        assert maximum_width(convex_hull(moved)) == pytest.approx(brute, rel=1e-12)
        assert exceeds_size(moved, brute * 1.001) is None
        assert exceeds_size(moved, brute * 0.999) == pytest.approx(brute, rel=1e-12)


# ------------------------------------------------------------------------------ processes
def node_env() -> dict:
    return dict(os.environ, PYTHONUNBUFFERED='1')


@pytest.mark.parametrize('module, params', node_parameter_lists(),
                         ids=lambda v: v.rsplit('.', 1)[-1] if isinstance(v, str) else '')
def test_help_lists_every_parameter_with_type_default_and_mutability(module, params):
    out = subprocess.run([sys.executable, '-m', module, '--help'], capture_output=True,
                         text=True, timeout=60, env=node_env(), cwd=REPO_ROOT)
    assert out.returncode == 0, out.stderr
    text = ' '.join(out.stdout.split())
    for p in params:
        facts = [p.type_name, f'default {p.default!r}', 'dynamic' if p.dynamic else 'read-only']
        assert f'{p.name} ({", ".join(facts[:2])}' in text, p.name
        assert facts[2] in text.split(f'{p.name} (', 1)[1].split(')', 1)[0], p.name


@pytest.mark.ros
@pytest.mark.parametrize('how', ['command line', 'params file'])
def test_a_misspelt_parameter_stops_the_node_with_its_name(tmp_path, how):
    argv = [sys.executable, '-m', 'orienter_nodes.nodes.planner_node', '--ros-args',
            '--params-file', str(REPO_ROOT / 'config/planner.yaml')]
    if how == 'command line':
        argv += ['-p', 'max_angular_tolerence:=0.1']
    else:
        extra = tmp_path / 'typo.yaml'
        extra.write_text('planner:\n  ros__parameters:\n    max_angular_tolerence: 0.1\n')
        argv += ['--params-file', str(extra)]
    out = subprocess.run(argv, capture_output=True, text=True, timeout=120, env=node_env(),
                         cwd=REPO_ROOT)
    assert out.returncode == 2, out.stdout + out.stderr
    assert 'unknown parameter(s) max_angular_tolerence' in out.stdout + out.stderr


# ------------------------------------------------------------------------------ over DDS
def set_parameter(ros_node, node_name: str, name: str, value):
    """SetParameters on ``node_name``: its SetParametersResult for ``name``."""
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    client = ros_node.create_client(SetParameters, f'/{node_name}/set_parameters')
    try:
        request = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
        return call_service(ros_node, client, request, timeout=20.0).results[0]
    finally:
        ros_node.destroy_client(client)


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    return start_nodes(PLANNER, GRIPPER, timeout=60.0)


@pytest.fixture(scope='module')
def plan(ros_node, cell):
    from orienter_interfaces.srv import PlanOrientation
    from orienter_nodes.nodes.conversions import part_msg
    client = ros_node.create_client(PlanOrientation, '/plan_orientation')

    def call(outline, **fields):
        request = PlanOrientation.Request(part=part_msg('p', outline), **fields)
        return call_service(ros_node, client, request, timeout=30.0)
    return call


@pytest.mark.ros
def test_a_dynamic_parameter_is_honoured_at_the_next_request(ros_node, plan):
    square = regular_polygon(4, 0.02)
    assert plan(square, angular_tolerance=0.1).success
    try:
        result = set_parameter(ros_node, 'planner', 'max_angular_tolerance', 0.05)
        assert result.successful, result.reason
        refused = plan(square, angular_tolerance=0.1)
        assert not refused.success and 'angular_tolerance' in refused.message
        assert plan(square, angular_tolerance=0.01).success
        # an integer for a double: taken as 0.0
        result = set_parameter(ros_node, 'planner', 'max_angular_tolerance', 0)
        assert result.successful, result.reason
        assert get_parameter(ros_node, '/planner', 'max_angular_tolerance') == 0.0
    finally:
        assert set_parameter(ros_node, 'planner', 'max_angular_tolerance', 0.5).successful


@pytest.mark.ros
def test_a_kept_plan_is_dropped_when_a_parameter_it_depends_on_changes(ros_node, plan):
    thin = np.array([[0.0, 0.0], [0.04, 0.0], [0.04, 0.004], [0.0, 0.004]])
    assert plan(thin).success                          # planned and kept
    try:
        assert set_parameter(ros_node, 'planner', 'min_part_width', 0.005).successful
        refused = plan(thin)
        assert not refused.success and 'min_part_width' in refused.message
    finally:
        assert set_parameter(ros_node, 'planner', 'min_part_width', 1e-3).successful
    assert plan(thin).success


@pytest.mark.ros
def test_the_planner_sums_up_its_plans_every_n_requests(ros_node, cell, plan):
    import time
    assert set_parameter(ros_node, 'planner', 'log_summary_every', 3).successful
    try:
        for k in (3, 4, 5):
            assert plan(regular_polygon(k, 0.02)).success
        deadline = time.monotonic() + 10
        while not any('plans served so far' in line for line in
                      cell.processes['planner'].last_lines(50)):
            assert time.monotonic() < deadline, cell.processes['planner'].last_lines(20)
            time.sleep(0.1)
    finally:
        assert set_parameter(ros_node, 'planner', 'log_summary_every', 100).successful


@pytest.mark.ros
def test_a_read_only_parameter_is_refused_with_its_name(ros_node, cell):
    result = set_parameter(ros_node, 'gripper', 'publish_rate', 10.0)
    assert not result.successful
    assert 'read-only' in result.reason and 'publish_rate' in result.reason


@pytest.mark.ros
def test_an_integer_for_a_double_parameter_starts_the_node(ros_node, cell):
    value = get_parameter(ros_node, '/gripper', 'contact_friction')
    assert isinstance(value, float) and value == 1.0


@pytest.mark.ros
def test_a_part_in_millimetres_is_refused_with_the_likely_unit_mistake(ros_node, plan):
    square_mm = regular_polygon(4, 25.0 / np.sqrt(2))     # a 25 mm square, in mm by mistake
    refused = plan(square_mm)
    assert not refused.success
    assert 'max_part_size' in refused.message and 'millimetres' in refused.message
    assert plan(square_mm / 1000.0).success


@pytest.mark.ros
def test_every_plan_service_applies_the_part_size(ros_node, cell):
    from orienter_interfaces.srv import PlanRecognition, PlanRegistrationMark
    from orienter_nodes.nodes.conversions import part_msg
    big = regular_polygon(5, 2.0)
    recognition = call_service(
        ros_node, ros_node.create_client(PlanRecognition, '/plan_recognition'),
        PlanRecognition.Request(parts=[part_msg('big', big),
                                       part_msg('small', regular_polygon(4, 0.02))],
                                sensor_tolerance=1e-4), timeout=30.0)
    assert not recognition.success and 'max_part_size' in recognition.message
    registration = call_service(
        ros_node, ros_node.create_client(PlanRegistrationMark, '/plan_registration_mark'),
        PlanRegistrationMark.Request(part=part_msg('big', big), axis_angle=np.pi / 2),
        timeout=30.0)
    assert not registration.success and 'max_part_size' in registration.message
