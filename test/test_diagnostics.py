"""``/diagnostics``: the shared ``Health`` counts, and real nodes reporting over DDS what they
served, refused and published, read by a subscriber and by ``orienter diagnostics``."""

import os
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Pose2D
from orienter_interfaces.action import ExecutePlan
from orienter_interfaces.srv import PlacePart, PlanOrientation
import pytest
import rclpy

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import rectangle
from orienter_nodes.nodes import diagnostics
from orienter_nodes.nodes.common import fail, guarded
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.nodes.diagnostics import Health, health_of
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, run_action,
                                                    service_client)
from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs
from orienter_nodes.orchestrator.supervisor import NodeSpec


class Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


class Publisher:
    topic_name = '/jaw_width'

    def __init__(self):
        self.sent = []

    def publish(self, msg):
        self.sent.append(msg)


def values(status):
    return {kv.key: kv.value for kv in status.values}


def test_a_rate_below_its_target_warns_after_one_window():
    clock = Clock()
    health = Health('/gripper', clock)
    publisher = Publisher()
    counted = health.watch(50.0, publisher)
    for _ in range(int(diagnostics.RATE_WINDOW_S * 16)):     # 16 Hz for one window
        counted.publish('m')
        clock.now += 1 / 16                                   # exact in binary
    assert len(publisher.sent) == int(diagnostics.RATE_WINDOW_S * 16)
    status = health.status()
    assert status.level == DiagnosticStatus.WARN and '/jaw_width at 16.0 Hz' in status.message
    assert values(status)['/jaw_width target (Hz)'] == '50'
    for _ in range(int(diagnostics.RATE_WINDOW_S * 64)):     # then above the target
        counted.publish('m')
        clock.now += 1 / 64
    assert health.status().level == DiagnosticStatus.OK
    assert values(health.status())['/jaw_width rate (Hz)'] == '64.00'


def test_a_young_node_is_not_warned_and_a_rate_without_target_never_is():
    clock = Clock()
    health = Health('/camera', clock)
    health.watch(30.0, Publisher())
    clock.now += diagnostics.RATE_WINDOW_S / 2
    assert health.status().level == DiagnosticStatus.OK
    quiet = Health('/camera', clock)
    quiet.watch(None, Publisher())
    clock.now += 10 * diagnostics.RATE_WINDOW_S
    assert quiet.status().level == DiagnosticStatus.OK


class Handler:
    """A service handler as the nodes have them: ``node``, ``get_logger``, a guarded handle."""

    def __init__(self):
        self.node = self

    def get_fully_qualified_name(self):
        return '/fake'

    def get_logger(self):
        return self

    def warning(self, message):
        pass

    error = warning

    @guarded(fail)
    def _on_request(self, request, response):
        if request == 'bad':
            raise InputError('the part is too small')
        if request == 'broken':
            raise ZeroDivisionError('oops')
        response.success = request == 'good'
        response.message = '' if response.success else 'not settled'
        return response


class Response:
    success = False
    message = ''


def test_guarded_callbacks_count_served_refused_and_internal_errors():
    handler = Handler()
    for request in ('good', 'good', 'bad', 'unsettled', 'broken'):
        handler._on_request(request, Response())
    health = health_of(handler)
    assert health.requests == {'request': [2, 3]} and health.internal_errors == 1
    status = health.status()
    assert status.level == DiagnosticStatus.ERROR and 'ZeroDivisionError: oops' in status.message
    assert values(status)['request refused'] == '3'
    health.clock = Clock()
    health.clock.now = health.last_internal_error_at + diagnostics.ERROR_HOLD_S + 1
    assert health.status().level == DiagnosticStatus.OK
    assert 'ZeroDivisionError' in values(health.status())['last error']


# ------------------------------------------------------------------ real nodes over DDS
MODULES = 3
NODES = module_host_specs(MODULES, 1) + [
    NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                  ready_services=('/plan_orientation',)),
         NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false'), ready_services=('/gripper/place_part',),
                  ready_actions=('/gripper/execute_plan',))]
RECTANGLE = rectangle(0.04, 0.02)


@pytest.fixture(scope='module')
def served(ros_node, start_nodes):
    """The nodes after one refused and one served request each, and one executed plan."""
    start_nodes(*NODES, timeout=60.0)
    plan = service_client(ros_node, PlanOrientation, '/plan_orientation')
    assert not call_service(ros_node, plan, PlanOrientation.Request(), 20.0).success
    answer = call_service(ros_node, plan, PlanOrientation.Request(
        part=part_msg('rectangle', RECTANGLE)), 20.0)
    assert answer.success
    place = service_client(ros_node, PlacePart, '/gripper/place_part')
    assert not call_service(ros_node, place, PlacePart.Request(), 20.0).success
    assert call_service(ros_node, place, PlacePart.Request(
        part=part_msg('rectangle', RECTANGLE), pose=Pose2D()), 20.0).success
    execute = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
    accepted, result = run_action(ros_node, execute, ExecutePlan.Goal(
        gripper_angles=list(answer.gripper_angles)), 60.0)
    assert accepted and result.success, result.message
    return ros_node


def latest_statuses(node, done, timeout=30.0):
    seen = {}
    sub = node.create_subscription(DiagnosticArray, '/diagnostics',
                                   lambda m: seen.update({s.name: s for s in m.status}), 50)
    deadline = time.monotonic() + timeout
    try:
        while not done(seen):
            assert time.monotonic() < deadline, f'statuses seen: {sorted(seen)}'
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_subscription(sub)
    return seen


def counted(name, interface, total):
    def done(seen):
        if name not in seen:
            return False
        v = values(seen[name])
        return int(v.get(f'{interface} served', 0)) + int(v.get(f'{interface} refused', 0)) \
            >= total
    return done


@pytest.mark.ros
def test_every_node_reports_what_it_served_and_refused(served):
    seen = latest_statuses(served, lambda s: counted('/planner', '/plan_orientation', 2)(s)
                           and counted('/gripper', '/gripper/execute_plan', 1)(s))
    planner, gripper = values(seen['/planner']), values(seen['/gripper'])
    assert (planner['/plan_orientation served'], planner['/plan_orientation refused']) == \
        ('1', '1')
    assert 'a part needs at least 3 points' in planner['last error']
    assert (gripper['/gripper/place_part served'], gripper['/gripper/place_part refused']) == \
        ('1', '1')
    assert gripper['/gripper/execute_plan served'] == '1'
    assert gripper['internal errors'] == planner['internal errors'] == '0'
    assert seen['/planner'].level == DiagnosticStatus.OK


@pytest.mark.ros
def test_the_gripper_reports_its_rates_against_the_configured_target(served):
    seen = latest_statuses(served, lambda s: '/gripper' in s and float(
        values(s['/gripper'])['uptime (s)']) > diagnostics.RATE_WINDOW_S)
    status = seen['/gripper']
    v = values(status)
    for topic in ('/jaw_width', '/gripper/joint_states'):
        assert v[f'{topic} target (Hz)'] == '50'             # publish_rate, config/gripper.yaml
        assert float(v[f'{topic} rate (Hz)']) > 0
    slow = float(v['/jaw_width rate (Hz)']) < diagnostics.RATE_WARN_FRACTION * 50
    assert (status.level == DiagnosticStatus.WARN) == slow, status.message


@pytest.mark.ros
def test_orienter_diagnostics_shows_the_live_statuses(served):
    result = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.cli.main', 'diagnostics', '--once',
         '--node', '/gripper', '--node', '/planner', '--timeout', '30'],
        capture_output=True, text=True, timeout=60, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert any(line.startswith('/gripper [') for line in lines)
    assert any(line.startswith('/planner [OK]') for line in lines)
    assert '    /plan_orientation refused: 1' in lines
    assert any(line.startswith('    /jaw_width target (Hz): 50') for line in lines)
    missing = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.cli.main', 'diagnostics', '--once',
         '--node', '/no_such_node', '--timeout', '2'],
        capture_output=True, text=True, timeout=60, env=dict(os.environ))
    assert missing.returncode == 2 and '/no_such_node' in missing.stderr


@pytest.mark.ros
def test_a_module_host_reports_each_of_its_module_nodes_in_one_array(served):
    arrays = []
    sub = served.create_subscription(DiagnosticArray, '/diagnostics', arrays.append, 50)
    names = {f'/hex_module_{i}' for i in range(MODULES)}
    deadline = time.monotonic() + 30.0
    try:
        while not any({s.name for s in a.status} == names for a in arrays):
            assert time.monotonic() < deadline, [[s.name for s in a.status] for a in arrays]
            rclpy.spin_once(served, timeout_sec=0.05)
    finally:
        served.destroy_subscription(sub)
