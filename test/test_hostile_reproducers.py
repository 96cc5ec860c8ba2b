"""Reproducers: what hostile but realistic clients did to the cell, one test each, over DDS.

Each test states the behaviour the user expects: a refusal with a reason a person can act on,
or a correct answer; the node survives, stays responsive and can be stopped.  The nodes are
started as in ``test_fuzz_nodes`` (``node_clients``: the cell's parameter files, and the
conftest's ``planner`` and ``gripper`` fixtures); tests that leave a node busy or dead get their
own processes in their own namespace, stopped at the end of the test.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time

import numpy as np
import pytest

from node_clients import CAMERA, GRIPPER, PLANNER, RECOGNIZER, spin_for, Supervised
from orienter_nodes.orchestrator.ros_client import call_service, CallTimeout, run_action
from orienter_nodes.orchestrator.supervisor import NodeSpec
import strategies as fuzz
from support import ready_for_goals

pytestmark = pytest.mark.ros

L_POSE = (-0.01, -0.01, 0.0)          # the users' L-shape placement (its corner near the centre)
SQUARE_WIDTH = 0.02                   # m, the 20 mm square squeezed flat
CANCEL_BOUND = 3.0                    # s, cancel honoured ("~2 s" on a busy machine)
CONCURRENT_BOUND = 3.0                # s, plan_orientation answered while a recognition plans
RECOGNITION_BOUND = 15.0              # s, plan_recognition of ten 64-gons answered
STOP_BOUND = 5.0                      # s, recognizer exits after SIGINT
KILL_BOUND = 6.0                      # s, run_action reports a killed gripper ("~5 s")


def random_64_gons(count: int, seed: int = 2026, radius: float = 0.02):
    """``count`` parts of 64 vertices at random angles on a circle of ``radius`` m (convex)."""
    rng = np.random.default_rng(seed)
    parts = []
    for k in range(count):
        t = np.sort(rng.uniform(0, 2 * math.pi, 64))
        parts.append(fuzz.part_shape(f'gon{k}', np.stack([radius * np.cos(t),
                                                          radius * np.sin(t)], axis=1)))
    return parts


def in_namespace(spec: NodeSpec, ns: str, *ros_args: str) -> NodeSpec:
    """``spec`` started in namespace ``ns`` (its interfaces move there), under its own name."""
    def moved(names):
        return tuple(ns + n for n in names)
    return NodeSpec(f'{spec.name}{ns.replace("/", "_")}', spec.module, spec.params_file,
                    args=spec.args, ros_args=spec.ros_args + ros_args + ('-r', f'__ns:={ns}'),
                    ready_services=moved(spec.ready_services),
                    ready_topics=moved(spec.ready_topics),
                    ready_actions=moved(spec.ready_actions))


@pytest.fixture
def own_cell(start_nodes):
    """Start node processes for one test only; they are stopped when it ends."""
    cells = []

    def start(*specs, timeout=60.0):
        cells.append(start_nodes(*specs, timeout=timeout))
        return cells[-1]
    yield start
    for cell in cells:
        cell.shutdown()


def recognize_goal(parts, **fields):
    from orienter_interfaces.action import RecognizePart
    return RecognizePart.Goal(parts=[fuzz.part_shape(n, o) for n, o in parts], **fields)


def send_goal(node, client, goal, timeout: float = 20.0):
    """Send an action goal and wait until it is accepted; returns the goal handle.

    The client is new and the server may have only just appeared: ``ready_for_goals`` waits
    for a round trip first, so the goal's answer is not dropped.
    """
    import rclpy
    ready_for_goals(node, client, timeout)
    send = client.send_goal_async(goal)
    rclpy.spin_until_future_complete(node, send, timeout_sec=timeout)
    assert send.done(), f'no answer to the goal request within {timeout:g} s'
    assert send.result().accepted, 'the goal was rejected'
    return send.result()


# ------------------------------------------------------------------------------ camera
def test_camera_survives_a_mark_at_1e305(ros_node, own_cell, gripper):
    from geometry_msgs.msg import Point
    from orienter_interfaces.srv import CapturePose, SetRegistrationMark
    camera = Supervised(ros_node, own_cell, CAMERA)
    assert gripper.place(fuzz.part_shape('l_shape', fuzz.L_SHAPE), fuzz.pose2d(*L_POSE)).success
    set_mark = ros_node.create_client(SetRegistrationMark, '/camera/set_mark')
    capture = ros_node.create_client(CapturePose, '/camera/capture')
    request = SetRegistrationMark.Request(mark=Point(x=1.0e305, y=0.0),
                                          poses=[fuzz.pose2d(0.0, 0.0, 0.0)])
    response = camera.call(set_mark, request)
    if not response.success:
        fuzz.assert_clean_refusal(response.message, request)
    time.sleep(1.0)                     # the camera's own frames (30 Hz) render that mark
    camera.assert_alive()
    frame = camera.call(capture, CapturePose.Request())
    if not frame.success:
        fuzz.assert_clean_refusal(frame.message)


# ------------------------------------------------------------------------------ gripper
def test_a_two_axis_grasp_at_1e17_reports_no_impossible_width(gripper):
    from orienter_interfaces.srv import GraspTwoAxis
    assert gripper.place(fuzz.part_shape('l_shape', fuzz.L_SHAPE), fuzz.pose2d(*L_POSE)).success
    request = GraspTwoAxis.Request(gripper_angle=1.0e17, axis_angle=math.pi / 2)
    response = gripper.grasp(request)
    if response.success:
        widest = fuzz.diameter_bound(np.asarray(fuzz.L_SHAPE)) + 1e-3
        fuzz.check_widths([response.first_pair_width, response.second_pair_width], widest)
        fuzz.check_in_workspace(response.final_pose, gripper.reach)
    else:
        fuzz.assert_clean_refusal(response.message, request)


def test_a_refused_place_leaves_the_part_already_placed(gripper):
    from orienter_interfaces.action import ExecutePlan
    assert gripper.place(fuzz.part_shape('square', fuzz.SQUARE),
                         fuzz.pose2d(-0.01, -0.01, 0.3)).success
    old = gripper.part_pose()
    assert old is not None, 'no /gripper/part_pose after a place'
    far = gripper.place(fuzz.part_shape('square', fuzz.SQUARE), fuzz.pose2d(0.5, 0.0, 0.0))
    assert not far.success
    fuzz.assert_clean_refusal(far.message)
    now = gripper.part_pose()
    assert now is not None, 'no /gripper/part_pose after the refused place'
    assert (now.x, now.y, now.theta) == (old.x, old.y, old.theta)
    result = gripper.execute(ExecutePlan.Goal(gripper_angles=[0.0]))
    assert result.success, result.message
    assert result.measured_widths[0] == pytest.approx(SQUARE_WIDTH, rel=5e-3)


def test_a_pose_of_1e300_is_refused_with_a_reason(gripper):
    from orienter_interfaces.srv import PlacePart
    request = PlacePart.Request(part=fuzz.part_shape('square', fuzz.SQUARE),
                                pose=fuzz.pose2d(0.0, 1.0e300, 0.0))
    response = gripper.place_request(request)
    assert not response.success
    fuzz.assert_clean_refusal(response.message, request)
    gripper.assert_serves()


def test_execute_plan_with_an_empty_action_squeezes(gripper):
    from orienter_interfaces.action import ExecutePlan
    assert gripper.place(fuzz.part_shape('square', fuzz.SQUARE),
                         fuzz.pose2d(-0.01, -0.01, 0.3)).success
    result = gripper.execute(ExecutePlan.Goal(gripper_angles=[0.0], action=''))
    assert result.success, result.message
    assert result.measured_widths[0] == pytest.approx(SQUARE_WIDTH, rel=5e-3)


def test_run_action_reports_a_gripper_killed_mid_plan(ros_node, own_cell):
    from orienter_interfaces.action import ExecutePlan
    from orienter_interfaces.srv import PlacePart
    from rclpy.action import ActionClient
    spec = in_namespace(GRIPPER, '/doomed', '-p', 'real_time:=true')
    cell = own_cell(spec)
    place = ros_node.create_client(PlacePart, '/doomed/gripper/place_part')
    placed = call_service(ros_node, place, PlacePart.Request(
        part=fuzz.part_shape('square', fuzz.SQUARE), pose=fuzz.pose2d(-0.01, -0.01, 0.3)))
    ros_node.destroy_client(place)
    assert placed.success, placed.message
    action = ActionClient(ros_node, ExecutePlan, '/doomed/gripper/execute_plan')
    moving = threading.Event()
    outcome = {}

    def execute():
        try:
            outcome['answer'] = run_action(
                ros_node, action, ExecutePlan.Goal(gripper_angles=[0.0, 0.5, 1.0, 1.5]),
                timeout=60.0, on_feedback=lambda _: moving.set())
        except Exception as exc:  # noqa: B902 - whatever run_action says is the outcome
            outcome['error'] = exc
        outcome['at'] = time.monotonic()

    thread = threading.Thread(target=execute, daemon=True)
    thread.start()
    assert moving.wait(20.0), 'no feedback from the real-time gripper within 20 s'
    proc = cell.processes[spec.name]
    proc.expected_exit = True
    proc.kill()
    killed = time.monotonic()
    thread.join(75.0)
    action.destroy()
    assert 'at' in outcome, 'run_action did not return within 75 s'
    seconds = outcome['at'] - killed
    if 'error' in outcome:
        reason = str(outcome['error'])
    else:
        accepted, result = outcome['answer']
        assert accepted and result is not None and not result.success, outcome
        reason = result.message
    assert reason.strip(), 'the failure has no reason'
    assert seconds < KILL_BOUND, f'run_action returned {seconds:.1f} s after the kill: {reason}'


def test_run_action_cancels_the_goal_it_stops_waiting_for(ros_node, own_cell):
    from orienter_interfaces.action import ExecutePlan
    from orienter_interfaces.srv import PlacePart
    from orienter_nodes.orchestrator.ros_client import action_client, service_client
    own_cell(in_namespace(GRIPPER, '/patient', '-p', 'real_time:=true'))
    place = service_client(ros_node, PlacePart, '/patient/gripper/place_part')
    action = action_client(ros_node, ExecutePlan, '/patient/gripper/execute_plan')
    try:
        placed = call_service(ros_node, place, PlacePart.Request(
            part=fuzz.part_shape('square', fuzz.SQUARE), pose=fuzz.pose2d(-0.01, -0.01, 0.3)))
        assert placed.success, placed.message
        # 20 modified grasps in real time take minutes: only a cancel frees the gripper soon.
        with pytest.raises(CallTimeout, match='cancelled'):
            run_action(ros_node, action, ExecutePlan.Goal(
                gripper_angles=[0.3 * k for k in range(20)]), timeout=3.0)
        deadline = time.monotonic() + 30.0
        while True:
            accepted, result = run_action(ros_node, action,
                                          ExecutePlan.Goal(gripper_angles=[0.0]), timeout=60.0)
            assert accepted, 'the gripper rejected a goal'
            if result.success or time.monotonic() > deadline:
                break
            assert 'another plan' in result.message, result.message
            time.sleep(0.5)
        assert result.success, f'the gripper was still busy 30 s later: {result.message}'
        assert result.measured_widths[0] == pytest.approx(SQUARE_WIDTH, rel=5e-3)
    finally:
        ros_node.destroy_client(place)
        action.destroy()


# ------------------------------------------------------------------------------ planner
def degenerate_request(service: str, outline):
    """A request of ``service`` for the one part ``outline`` (two given poses for the mark)."""
    from orienter_interfaces.srv import PlanOrientation, PlanRecognition, PlanRegistrationMark
    part = fuzz.part_shape('degenerate', outline)
    if service == 'plan_orientation':
        return PlanOrientation.Request(part=part)
    if service == 'plan_recognition':
        return PlanRecognition.Request(parts=[part], sensor_tolerance=1e-4)
    return PlanRegistrationMark.Request(part=part, poses=[fuzz.pose2d(0.0, 0.0, 0.0),
                                                          fuzz.pose2d(0.01, 0.0, 1.0)])


@pytest.mark.parametrize('service', ['plan_orientation', 'plan_recognition',
                                     'plan_registration_mark'])
@pytest.mark.parametrize('outline', [
    pytest.param(fuzz.FLOAT32_COLLINEAR, id='float32_collinear'),
    pytest.param(((0.0, 0.0), (0.03, 0.0), (0.03, 1e-9), (0.0, 1e-9)), id='sliver_1e-9'),
])
def test_degenerate_outlines_are_refused_naming_the_minimum_width(planner, service, outline):
    request = degenerate_request(service, outline)
    response = planner(service, request)
    assert not response.success, response.message
    fuzz.assert_clean_refusal(response.message, request)
    assert fuzz.MINIMUM_WIDTH.search(response.message), response.message


def test_registration_at_gripper_angle_1e30_does_not_call_two_poses_the_same(planner):
    from orienter_interfaces.srv import PlanRegistrationMark
    request = PlanRegistrationMark.Request(part=fuzz.part_shape('l_shape', fuzz.L_SHAPE),
                                           gripper_angle=1.0e30, axis_angle=math.pi / 2)
    response = planner('plan_registration_mark', request)
    assert 'are the same' not in response.message, response.message
    if response.success:
        fuzz.check_registration_mark(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)


def test_registration_of_an_outline_1000_m_off_the_origin_reports_no_nan(planner):
    from orienter_interfaces.srv import PlanRegistrationMark
    far = np.asarray(fuzz.L_SHAPE) + np.array([1000.0, 0.0])
    request = PlanRegistrationMark.Request(part=fuzz.part_shape('far_l', far),
                                           gripper_angle=0.3, axis_angle=math.pi / 2)
    response = planner('plan_registration_mark', request)
    assert not fuzz.NON_FINITE_WORD.search(response.message), response.message
    if response.success:
        fuzz.check_registration_mark(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)


def test_plan_recognition_of_ten_64_gons_is_bounded_and_leaves_plan_orientation_served(
        ros_node, own_cell):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from orienter_interfaces.srv import PlanOrientation, PlanRecognition
    own_cell(in_namespace(PLANNER, '/busy'))
    request = PlanRecognition.Request(parts=random_64_gons(10), sensor_tolerance=1e-4)
    other = rclpy.create_node('recognition_client')
    executor = SingleThreadedExecutor()
    executor.add_node(other)
    recognition = other.create_client(PlanRecognition, '/busy/plan_recognition')
    orientation = ros_node.create_client(PlanOrientation, '/busy/plan_orientation')
    assert recognition.wait_for_service(timeout_sec=10.0)
    assert orientation.wait_for_service(timeout_sec=10.0)
    outcome = {}

    def plan():
        start = time.monotonic()
        future = recognition.call_async(request)
        executor.spin_until_future_complete(future, timeout_sec=RECOGNITION_BOUND + 5.0)
        outcome['seconds'] = time.monotonic() - start
        outcome['response'] = future.result() if future.done() else None

    thread = threading.Thread(target=plan, daemon=True)
    try:
        thread.start()
        time.sleep(1.0)                           # the recognition is planning now
        start = time.monotonic()
        try:
            answer = call_service(ros_node, orientation, PlanOrientation.Request(
                part=fuzz.part_shape('square', fuzz.SQUARE)), timeout=10.0)
        except CallTimeout:
            answer = None
        concurrent = time.monotonic() - start
        thread.join(RECOGNITION_BOUND + 10.0)
    finally:
        executor.shutdown()
        other.destroy_node()
    summary = (f"plan_orientation answered after {concurrent:.2f} s "
               f"({'no answer' if answer is None else answer.message}); plan_recognition "
               f"after {outcome.get('seconds', math.inf):.2f} s")
    assert answer is not None and answer.success, summary
    assert concurrent < CONCURRENT_BOUND, summary
    response = outcome.get('response')
    assert response is not None and outcome['seconds'] < RECOGNITION_BOUND, summary
    if response.success:
        fuzz.check_recognition_plan(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)


def test_a_recognition_of_fifty_parts_can_be_cancelled(ros_node, own_cell, gripper):
    import rclpy
    from orienter_interfaces.action import RecognizePart
    from rclpy.action import ActionClient
    own_cell(in_namespace(RECOGNIZER, '/cancel', '-p', 'gripper_action:=/gripper/execute_plan',
                          '-p', 'jaw_width_topic:=/jaw_width'))
    action = ActionClient(ros_node, RecognizePart, '/cancel/recognize_part')
    try:
        handle = send_goal(ros_node, action, RecognizePart.Goal(parts=random_64_gons(50)))
        spin_for(ros_node, 1.0)                  # planning the 50 parts now
        cancel = handle.cancel_goal_async()
        rclpy.spin_until_future_complete(ros_node, cancel, timeout_sec=10.0)
        asked = time.monotonic()
        done = handle.get_result_async()
        rclpy.spin_until_future_complete(ros_node, done, timeout_sec=3 * CANCEL_BOUND)
        seconds = time.monotonic() - asked
        assert done.done(), f'the cancelled recognition had not ended {3 * CANCEL_BOUND:g} s later'
        assert seconds < CANCEL_BOUND, f'cancel honoured after {seconds:.1f} s'
        assert not done.result().result.success
        assert gripper.place(fuzz.part_shape('square', fuzz.SQUARE),
                             fuzz.pose2d(-0.01, -0.01, 0.4)).success
        accepted, result = run_action(ros_node, action, recognize_goal(
            [('square', fuzz.SQUARE), ('triangle_345', fuzz.TRIANGLE_345)]), timeout=60.0)
        assert accepted, 'the recognizer rejected a new goal after the cancel'
        assert result.success and result.part == 'square', result.message
    finally:
        action.destroy()


def test_the_recognizer_stops_on_sigint_mid_recognition(ros_node, own_cell):
    from orienter_interfaces.action import RecognizePart
    from rclpy.action import ActionClient
    spec = in_namespace(RECOGNIZER, '/interrupted', '-p', 'server_timeout:=1.0')
    proc = own_cell(spec).processes[spec.name]
    action = ActionClient(ros_node, RecognizePart, '/interrupted/recognize_part')
    try:
        send_goal(ros_node, action, RecognizePart.Goal(parts=random_64_gons(50)))
        spin_for(ros_node, 1.0)                  # planning the 50 parts now
        proc.expected_exit = True
        os.kill(proc.pid, signal.SIGINT)
        asked = time.monotonic()
        while proc.returncode() is None and time.monotonic() - asked < 2 * STOP_BOUND:
            time.sleep(0.05)
        seconds = time.monotonic() - asked
        code = proc.returncode()
    finally:
        action.destroy()
    assert code is not None, f'still running {2 * STOP_BOUND:g} s after SIGINT'
    assert seconds < STOP_BOUND, f'stopped {seconds:.1f} s after SIGINT'
    assert code in (0, -signal.SIGINT), code
