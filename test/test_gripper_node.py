"""Integration: the ``gripper`` node in its own process, over DDS.

Two gripper processes: ``fast`` (as fast as possible, the default names) executes plans and is
measured by a subscriber in a third process; ``rt`` (real time, namespace ``/rt``) shows a squeeze
at wall-clock pace and holds a goal long enough to be busy.  Nothing of the node is imported here.
"""

import json
import math
import os
import pathlib
import re
import subprocess
import sys
import time

import numpy as np
import pytest

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.shapes import default_part_set, regular_polygon
from orienter_nodes.orchestrator.ros_client import call_service, run_action
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.orient import plan_orientation
from support import spin_for

pytestmark = pytest.mark.ros

RATE = 50.0                    # Hz, publish_rate of config/gripper.yaml
RATE_RTOL = 0.10
ANGLE_TOL = math.radians(1.0)
STARTS = 6                     # random initial orientations per part
PLAN_PARTS = ('l_shape', 'random_12gon', 'isosceles_trapezoid')
SQUARE = regular_polygon(4, 0.02)


def gripper_spec(name, *ros_args, ns=''):
    prefix = ns or ''
    return NodeSpec(name, 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                    ros_args=tuple(ros_args) + (('-r', f'__ns:={ns}') if ns else ()),
                    ready_services=(f'{prefix}/gripper/place_part',),
                    ready_actions=(f'{prefix}/gripper/execute_plan',),
                    ready_topics=(f'{prefix}/jaw_width',))


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    return start_nodes(gripper_spec('fast', '-p', 'real_time:=false'),
                       gripper_spec('rt', ns='/rt'), timeout=60.0)


class Gripper:
    """Client side of one gripper: place_part, execute_plan, and its topics."""

    def __init__(self, node, ns=''):
        from orienter_interfaces.action import ExecutePlan
        from orienter_interfaces.srv import PlacePart
        from rclpy.action import ActionClient
        self.node = node
        self.place_client = node.create_client(PlacePart, f'{ns}/gripper/place_part')
        self.action = ActionClient(node, ExecutePlan, f'{ns}/gripper/execute_plan')
        self.ns = ns

    def place(self, outline, pose, name='part'):
        from geometry_msgs.msg import Pose2D
        from orienter_interfaces.srv import PlacePart
        from orienter_nodes.nodes.conversions import part_msg
        request = PlacePart.Request(part=part_msg(name, outline),
                                    pose=Pose2D(x=pose[0], y=pose[1], theta=pose[2]))
        return call_service(self.node, self.place_client, request, timeout=10.0)

    def goal(self, angles, action='squeeze'):
        from orienter_interfaces.action import ExecutePlan
        return ExecutePlan.Goal(gripper_angles=[float(a) for a in angles], action=action)

    def execute(self, angles, action='squeeze', timeout=60.0, on_feedback=None):
        return run_action(self.node, self.action, self.goal(angles, action), timeout=timeout,
                          on_feedback=on_feedback)


@pytest.fixture(scope='module')
def fast(ros_node, cell):
    return Gripper(ros_node)


@pytest.fixture(scope='module')
def rt(ros_node, cell):
    return Gripper(ros_node, '/rt')


# ------------------------------------------------------------------------------ refusals
def test_a_plan_without_a_part_is_refused(rt):
    accepted, result = rt.execute([0.0])
    assert accepted and not result.success
    assert 'no part' in result.message


@pytest.mark.parametrize('outline, pose, reason', [
    ([], (0.0, 0.0, 0.0), 'at least 3'),
    ([(0.0, 0.0), (0.01, 0.0)], (0.0, 0.0, 0.0), 'at least 3'),
    ([(0.0, 0.0), (0.01, 0.01), (0.02, 0.02)], (0.0, 0.0, 0.0), 'line'),
    ([(0.0, 0.0), (0.3, 0.0), (0.0, 0.3)], (0.0, 0.0, 0.0), 'max_part_size'),
    ([(0.0, 0.0), (0.02, 0.0), (0.0, 0.02)], (math.nan, 0.0, 0.0), 'finite'),
    ([(0.0, 0.0), (0.02, 0.0), (0.0, 0.02)], (0.0, 0.0, math.inf), 'finite'),
])
def test_bad_parts_and_poses_are_refused_with_a_reason(fast, outline, pose, reason):
    response = fast.place(outline, pose)
    assert not response.success
    assert reason in response.message, response.message


@pytest.mark.parametrize('angles, action, reason', [
    ([], 'squeeze', 'empty'),
    ([0.0, math.nan], 'squeeze', 'gripper angle 1'),
    ([math.inf], 'squeeze', 'finite'),
    ([0.1] * 101, 'squeeze', 'at most 100'),
    ([0.0], 'poke', "unknown action kind 'poke'"),
])
def test_bad_goals_are_aborted_with_a_reason(fast, angles, action, reason):
    assert fast.place(SQUARE, (0.0, 0.0, 0.3)).success
    accepted, result = fast.execute(angles, action)
    assert accepted
    assert not result.success
    assert reason in result.message, result.message
    assert list(result.measured_widths) == []


def test_a_goal_sent_while_another_runs_is_refused_and_the_first_completes(ros_node, rt):
    import rclpy
    assert rt.place(SQUARE, (0.0, 0.0, 0.3)).success
    first = rt.action.send_goal_async(rt.goal([0.0]))
    rclpy.spin_until_future_complete(ros_node, first, timeout_sec=10.0)
    assert first.result().accepted
    spin_for(ros_node, 0.3)
    accepted, second = rt.execute([1.0], timeout=10.0)
    assert accepted and not second.success
    assert 'another plan' in second.message
    busy_place = rt.place(SQUARE, (0.0, 0.0, 0.0))
    assert not busy_place.success and 'executing' in busy_place.message
    done = first.result().get_result_async()
    rclpy.spin_until_future_complete(ros_node, done, timeout_sec=30.0)
    outcome = done.result().result
    assert outcome.success, outcome.message
    assert outcome.measured_widths[0] == pytest.approx(0.02 * math.sqrt(2), rel=5e-3)


def test_a_canceled_goal_stops_and_opens_the_jaws(ros_node, rt):
    import rclpy
    assert rt.place(SQUARE, (0.0, 0.0, 0.3)).success
    send = rt.action.send_goal_async(rt.goal([0.0, 0.5, 1.0]))
    rclpy.spin_until_future_complete(ros_node, send, timeout_sec=10.0)
    handle = send.result()
    spin_for(ros_node, 0.5)
    cancel = handle.cancel_goal_async()
    rclpy.spin_until_future_complete(ros_node, cancel, timeout_sec=10.0)
    done = handle.get_result_async()
    rclpy.spin_until_future_complete(ros_node, done, timeout_sec=15.0)
    outcome = done.result().result
    assert not outcome.success and outcome.message == 'canceled'
    # The gripper serves again at once: the jaws were opened, so a new part can be placed.
    assert rt.place(SQUARE, (0.0, 0.0, 0.0)).success


@pytest.mark.parametrize('beta, alpha, reason', [
    (0.0, 0.0, 'parallel'),
    (0.3, math.pi, 'parallel'),
    (math.nan, 1.0, 'finite'),
    (0.0, math.inf, 'finite'),
])
def test_bad_two_axis_grasps_are_refused_with_a_reason(ros_node, fast, beta, alpha, reason):
    from orienter_interfaces.srv import GraspTwoAxis
    assert fast.place(SQUARE, (0.0, 0.0, 0.3)).success
    client = ros_node.create_client(GraspTwoAxis, '/gripper/grasp_two_axis')
    response = call_service(ros_node, client, GraspTwoAxis.Request(
        gripper_angle=beta, axis_angle=alpha), timeout=10.0)
    ros_node.destroy_client(client)
    assert not response.success
    assert reason in response.message, response.message


def test_a_two_axis_grasp_reports_both_widths_and_the_model_pose(ros_node, fast):
    from orienter_interfaces.srv import GraspTwoAxis
    from orienter_nodes.planning.two_axis import grasp_two_axis
    outline = default_part_set()['l_shape']
    start = centred_pose(outline, 1.0)
    assert fast.place(outline, start).success
    client = ros_node.create_client(GraspTwoAxis, '/gripper/grasp_two_axis')
    response = call_service(ros_node, client, GraspTwoAxis.Request(
        gripper_angle=0.3, axis_angle=math.pi / 2), timeout=30.0)
    ros_node.destroy_client(client)
    assert response.success, response.message
    x, y, psi = grasp_two_axis(outline, start[2], 0.3, math.pi / 2)[0]
    pose = response.final_pose
    assert math.hypot(pose.x - x, pose.y - y) < 1e-4
    assert abs(float(wrap_signed(pose.theta - psi))) < ANGLE_TOL
    assert response.first_pair_width > 0
    assert response.first_pair_width < response.second_pair_width < 0.08


@pytest.mark.parametrize('outline, pose', [
    ([(0.03, 0.03), (0.05, 0.03), (0.05, 0.05), (0.03, 0.05)], (-0.04, -0.04, math.pi / 2)),
    (SQUARE + (0.01, -0.02), (0.012, 0.007, -2.5)),
    (default_part_set()['l_shape'], (-0.004, 0.003, 4.0)),
])
def test_part_pose_reads_back_the_pose_place_part_was_given(ros_node, fast, outline, pose):
    """The pose is the part frame's: its origin at (x, y), the outline turned by theta about it."""
    from geometry_msgs.msg import Pose2D
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    poses = []
    sub = ros_node.create_subscription(Pose2D, '/gripper/part_pose', poses.append,
                                       QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    try:
        spin_for(ros_node, 0.2)
        assert fast.place(np.asarray(outline), pose).success
        spin_for(ros_node, 0.3)
    finally:
        ros_node.destroy_subscription(sub)
    assert poses, 'no /gripper/part_pose received'
    reported = poses[-1]
    assert math.hypot(reported.x - pose[0], reported.y - pose[1]) <= 1e-4
    assert abs(float(wrap_signed(reported.theta - pose[2]))) <= math.radians(0.1)


# ------------------------------------------------------------------------------ plan execution
@pytest.mark.parametrize('name', PLAN_PARTS)
def test_plans_end_in_one_orientation_modulo_the_period(fast, name):
    outline = default_part_set()[name]
    plan = plan_orientation(outline)
    rng = np.random.default_rng(sum(map(ord, name)))
    finals, widths, feedback = [], [], []
    for _ in range(STARTS):
        assert fast.place(outline, centred_pose(outline, rng.uniform(0, 2 * math.pi)),
                          name).success
        accepted, result = fast.execute(plan.gripper_angles,
                                        on_feedback=lambda f: feedback.append(f.feedback))
        assert accepted and result.success, result.message
        assert len(result.measured_widths) == plan.length
        finals.append(result.final_pose.theta - plan.gripper_angles[-1])
        widths.append(result.measured_widths[-1])
    finals = np.asarray(finals)
    spread = np.abs(wrap_signed(finals - finals[0], plan.period))
    miss = np.abs(wrap_signed(finals[:, None] - np.asarray(plan.final_orientations)[None, :],
                              plan.period)).min(axis=1)
    assert spread.max() <= ANGLE_TOL
    assert miss.max() <= ANGLE_TOL
    assert np.asarray(widths) == pytest.approx(plan.final_width, rel=5e-3)
    # Feedback: at least one per squeeze (its rest reading), step indices within the plan.
    assert len(feedback) >= STARTS * plan.length
    assert {f.step_index for f in feedback} == set(range(plan.length))


# ------------------------------------------------------------------------------ topics
RATE_PROBE = r'''
import json, sys, time
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy
from std_msgs.msg import Float64
from sensor_msgs.msg import JointState
window = float(sys.argv[1])
rclpy.init()
node = rclpy.create_node('rate_probe')
stamps = {'reliable': [], 'best_effort': [], 'joint_states': []}
def qos(rel):
    return QoSProfile(depth=10, reliability=rel, durability=DurabilityPolicy.VOLATILE)
node.create_subscription(Float64, '/jaw_width', lambda m: stamps['reliable'].append(
    time.monotonic()), qos(ReliabilityPolicy.RELIABLE))
node.create_subscription(Float64, '/jaw_width', lambda m: stamps['best_effort'].append(
    time.monotonic()), qos(ReliabilityPolicy.BEST_EFFORT))
node.create_subscription(JointState, '/gripper/joint_states', lambda m: stamps[
    'joint_states'].append(time.monotonic()), qos(ReliabilityPolicy.RELIABLE))
deadline = time.monotonic() + 15.0
while not all(stamps.values()) and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.01)
print('READY', flush=True)
warm_up = time.monotonic() + 0.5      # let any backlog drain before counting
while time.monotonic() < warm_up:
    rclpy.spin_once(node, timeout_sec=0.005)
for s in stamps.values():
    s.clear()
start = time.monotonic()
while time.monotonic() < start + window:
    rclpy.spin_once(node, timeout_sec=0.005)
print(json.dumps({k: len(v) / window for k, v in stamps.items()}), flush=True)
'''


def measure_rates(window, during=None):
    """Rates (Hz) a subscriber in another process receives, over ``window`` s of wall time."""
    probe = subprocess.Popen([sys.executable, '-c', RATE_PROBE, str(window)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    try:
        assert probe.stdout.readline().strip() == 'READY', probe.stderr.read()
        if during is not None:
            during(window + 0.5)
        out, err = probe.communicate(timeout=window + 20)
    finally:
        probe.kill()
    return json.loads(out.strip().splitlines()[-1])


def test_jaw_width_arrives_at_the_configured_rate_in_another_process(fast):
    rates = measure_rates(3.0)
    print(f'\nidle: {rates}')
    for topic, rate in rates.items():
        assert rate == pytest.approx(RATE, rel=RATE_RTOL), (topic, rates)


def test_the_rate_holds_while_plans_run_as_fast_as_possible(fast):
    outline = default_part_set()['l_shape']
    plan = plan_orientation(outline)
    squeezes = []

    def run_plans(window):
        end = time.monotonic() + window
        while time.monotonic() < end:
            assert fast.place(outline, (0.0, 0.0, float(len(squeezes)))).success
            accepted, result = fast.execute(plan.gripper_angles)
            assert accepted and result.success, result.message
            squeezes.append(len(result.measured_widths))

    rates = measure_rates(3.0, during=run_plans)
    print(f'\nwhile {len(squeezes)} plans ran: {rates}')
    assert len(squeezes) >= 3
    for topic, rate in rates.items():
        assert rate == pytest.approx(RATE, rel=RATE_RTOL), (topic, rates)


def test_a_real_time_squeeze_shows_the_jaws_closing_and_joint_states_follow(ros_node, rt):
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    widths, joints = [], []
    qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
    subs = [ros_node.create_subscription(Float64, '/rt/jaw_width',
                                         lambda m: widths.append(m.data), qos),
            ros_node.create_subscription(JointState, '/rt/gripper/joint_states',
                                         joints.append, qos)]
    try:
        assert rt.place(SQUARE, (0.0, 0.0, 0.3)).success
        spin_for(ros_node, 0.5)
        before = len(widths)
        start = time.monotonic()
        accepted, result = rt.execute([0.0], timeout=30.0)
        wall = time.monotonic() - start
        spin_for(ros_node, 0.2)
    finally:
        for sub in subs:
            ros_node.destroy_subscription(sub)
    assert accepted and result.success, result.message
    closed = result.measured_widths[0]
    assert closed == pytest.approx(0.02 * math.sqrt(2), rel=5e-3)
    # Real time: the square closes from its open width at 0.05 m/s and settles over >= 2
    # rest windows (0.4 s), so the squeeze takes seconds of wall time ...
    assert wall > 1.0
    # ... and the stream shows the jaws closing: many distinct widths between open and closed.
    during = widths[before:]
    closing = [w for w in during if closed + 1e-4 < w < max(during) - 1e-4]
    assert len(set(closing)) >= 10, during
    # The rest sample published at the end of the squeeze is the reading the result reports.
    assert np.min(np.abs(np.asarray(during) - closed)) < 1e-12
    # joint_states: two prismatic jaw joints, each at half of a published width, then the
    # gripper's rotation and the jaw pair's offset.
    assert len(joints) >= 0.9 * len(widths) > 20
    published = np.asarray(widths)
    for msg in joints:
        assert list(msg.name) == ['left_jaw_joint', 'right_jaw_joint', 'gripper_rotation_joint',
                                  'gripper_x_joint', 'gripper_y_joint']
        assert msg.position[0] == msg.position[1]
        assert np.min(np.abs(published - 2 * msg.position[0])) < 1e-12
    cell_alive(rt)


def cell_alive(gripper):
    """Both gripper processes still serve (no request crashed them)."""
    assert gripper.place(SQUARE, (0.0, 0.0, 0.0)).success


def test_help_lists_every_parameter_the_node_declares(ros_node, fast):
    from rcl_interfaces.srv import ListParameters
    client = ros_node.create_client(ListParameters, '/gripper/list_parameters')
    listed = call_service(ros_node, client, ListParameters.Request(), timeout=10.0)
    ros_node.destroy_client(client)
    rclpy_own = set(ros_node.list_parameters([], 0).names)     # use_sim_time, ...
    declared = set(listed.result.names) - rclpy_own
    helped = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.nodes.gripper_node', '--help'],
        capture_output=True, text=True, timeout=30, env=dict(os.environ))
    assert helped.returncode == 0, helped.stderr
    assert {'publish_rate', 'real_time', 'time_step', 'max_squeeze_time'} <= declared
    missing = sorted(name for name in declared
                     if not re.search(rf'^  {name} \((bool|integer|double|string), default ',
                                      helped.stdout, re.M))
    assert not missing, helped.stdout


def test_bad_parameters_stop_the_node_with_the_reason():
    """Parameters are checked once, by GripperConfig; the node says which one is wrong."""
    result = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.nodes.gripper_node', '--ros-args',
         '--params-file', 'config/gripper.yaml', '-p', 'squeeze_force:=-1.0',
         '-r', '__ns:=/bad'], capture_output=True, text=True, timeout=30,
        cwd=str(pathlib.Path(__file__).resolve().parents[1]), env=dict(os.environ))
    assert result.returncode == 2
    assert 'squeeze_force must be positive' in result.stderr
