"""Integration: the ``recognizer`` with the simulated gripper, over DDS, as a user runs it.

* A part outside the catalogue is reported as such, with its worst width residual and the grasp
  that gave it away (before, the L-shape among [square, rect] was "identified 'rect'").
* Catalogue parts at random poses are still identified, with noisy readings: no false
  "unknown".
* A recognition canceled while a real-time grasp runs ends within about a second, canceled,
  and leaves the gripper idle; one canceled while it plans ends at once.
* SIGINT to the recognizer mid-grasp makes it exit with code 0 within a few seconds, with no
  traceback or error in its log (before, it waited ``grasp_timeout`` and logged an RCLError).
"""

import math
import os
import re
import signal
import time

import numpy as np
import pytest

from orienter_nodes.orchestrator.ros_client import action_client, run_action
from strategies import CATALOGUE, L_SHAPE, SQUARE
from support import (gripper_spec, inscribed_polygons, place_part, ready_for_goals,
                     recognize_goal, recognizer_spec, wait_for_exit)

pytestmark = pytest.mark.ros

SENSOR_TOLERANCE = 1e-4            # m, as the cell's recognition scenario
SENSOR_NOISE = 5e-6                # m: 4 sigma is the recognizer's width_reading_error
ORIENTATION_TOL = 0.01             # rad
L_POSE = (-0.01, -0.01, 0.0)       # the users' L-shape placement
CANCEL_BOUND = 5.0                 # s; the recognizer answers within ~1 s, generous for load
STOP_BOUND = 5.0                   # s from SIGINT to the recognizer's exit
RESIDUAL = re.compile(r'worst residual (\d+\.\d+) mm at grasp (\d+)')
FIT = re.compile(r"the widths fit '(\w+)' within (\d+\.\d+) mm \(tolerance (\d+\.\d+) mm\)")


@pytest.fixture(scope='module')
def fast_cell(start_nodes):
    """A gripper as fast as possible, whose readings carry noise of standard deviation
    ``SENSOR_NOISE``, and a recognizer, default names."""
    return start_nodes(gripper_spec('-p', f'sensor_noise:={SENSOR_NOISE:.6f}'), recognizer_spec(),
                       timeout=60.0)


@pytest.fixture(scope='module')
def slow_cell(start_nodes):
    """A real-time gripper with slow jaws (10 mm/s, a grasp takes about 10 s) and a recognizer,
    in namespace /rt: a recognition that waited for the grasp would outlast the bounds."""
    return start_nodes(gripper_spec('-p', 'closing_speed:=0.01', ns='/rt', name='gripper_rt',
                                    real_time=True),
                       recognizer_spec(ns='/rt', name='recognizer_rt'), timeout=60.0)


def catalogue(*names):
    return [(n, CATALOGUE[n]) for n in names]


# --------------------------------------------------------------------------- unknown parts
def test_a_part_outside_the_catalogue_is_reported_with_its_residual(
        ros_node, start_nodes, fast_cell):
    from orienter_interfaces.action import RecognizePart
    # a recognizer of its own: its first grasp is at initial_gripper_angle, 0, where the L
    # lies on its 30 mm side (on its 40 mm side it would read a width the rect has too)
    start_nodes(recognizer_spec('-p', 'gripper_action:=/gripper/execute_plan',
                                '-p', 'jaw_width_topic:=/jaw_width', ns='/unknown',
                                name='recognizer_unknown'), timeout=60.0)
    place_part(ros_node, 'l_shape', L_SHAPE, L_POSE)
    action = action_client(ros_node, RecognizePart, '/unknown/recognize_part')
    try:
        accepted, result = run_action(ros_node, action, recognize_goal(
            catalogue('square', 'rect'), sensor_tolerance=SENSOR_TOLERANCE), timeout=60.0)
    finally:
        action.destroy()
    assert accepted
    assert not result.success, result.message
    assert 'not in the catalogue' in result.message, result.message
    found = RESIDUAL.search(result.message)
    assert found, result.message
    residual, grasp = float(found.group(1)), int(found.group(2))
    assert residual > 0.5 * SENSOR_TOLERANCE * 1e3
    assert 0 <= grasp < len(result.widths)
    # the rect's stable widths are 20 and 40 mm: the reading at that grasp is at least the
    # residual away from the nearer one (its best fit may do worse elsewhere, never better)
    nearest = min(abs(result.widths[grasp] * 1e3 - w) for w in (20.0, 40.0))
    assert residual >= nearest - 1e-3, (residual, nearest, list(result.widths))
    fast_cell.check()


def test_catalogue_parts_at_random_poses_are_identified_not_reported_unknown(
        ros_node, fast_cell, recognize_part_action):
    from orienter_nodes.orchestrator.scenarios.recognition import judge
    rng = np.random.default_rng(12)
    names = sorted(CATALOGUE)
    candidates = catalogue(*names)
    failures = []
    for trial in range(12):
        name = names[trial % len(names)]
        pose = (*rng.uniform(-0.02, 0.02, 2), rng.uniform(0.0, 2 * math.pi))
        place_part(ros_node, name, CATALOGUE[name], pose)
        accepted, result = run_action(ros_node, recognize_part_action, recognize_goal(
            candidates, sensor_tolerance=SENSOR_TOLERANCE), timeout=60.0)
        assert accepted
        ok, why = judge(result, name, ORIENTATION_TOL)
        if not ok:
            failures.append((trial, name, pose, why))
            continue
        fit = FIT.search(result.message)
        assert fit and fit.group(1) == name, result.message
        assert float(fit.group(2)) <= float(fit.group(3)), result.message
    fast_cell.check()
    assert not failures, failures


# --------------------------------------------------------------------------- cancel, SIGINT
def wait_for_a_running_grasp(ros_node, topic: str, timeout: float = 20.0) -> None:
    """Return once the jaws on ``topic`` close (a width below the widest seen by 1 mm)."""
    import rclpy
    from std_msgs.msg import Float64
    from orienter_nodes.nodes.qos import JAW_WIDTH
    widths = []
    sub = ros_node.create_subscription(Float64, topic, lambda m: widths.append(m.data),
                                       JAW_WIDTH)
    try:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            rclpy.spin_once(ros_node, timeout_sec=0.02)
            if widths and widths[-1] < max(widths) - 1e-3:
                return
        pytest.fail(f'the jaws on {topic} did not close within {timeout:g} s')
    finally:
        ros_node.destroy_subscription(sub)


def send_goal(ros_node, client, goal):
    """Send ``goal`` and return its handle once accepted, without waiting for the result; the
    server (often just started) first answers a round trip, so its answer is not dropped."""
    import rclpy
    ready_for_goals(ros_node, client)
    sent = client.send_goal_async(goal)
    rclpy.spin_until_future_complete(ros_node, sent, timeout_sec=20.0)
    assert sent.done() and sent.result().accepted
    return sent.result()


def test_a_recognition_canceled_mid_grasp_ends_promptly_and_leaves_the_gripper_idle(
        ros_node, slow_cell):
    import rclpy
    from action_msgs.msg import GoalStatus
    from orienter_interfaces.action import ExecutePlan, RecognizePart
    place_part(ros_node, 'square', SQUARE, (0.0, 0.0, 0.3), ns='/rt')
    recognize = action_client(ros_node, RecognizePart, '/rt/recognize_part')
    gripper = action_client(ros_node, ExecutePlan, '/rt/gripper/execute_plan')
    try:
        handle = send_goal(ros_node, recognize, recognize_goal(
            catalogue('square', 'rect'), sensor_tolerance=SENSOR_TOLERANCE))
        wait_for_a_running_grasp(ros_node, '/rt/jaw_width')
        asked = time.monotonic()
        cancel = handle.cancel_goal_async()
        done = handle.get_result_async()
        rclpy.spin_until_future_complete(ros_node, done, timeout_sec=3 * CANCEL_BOUND)
        seconds = time.monotonic() - asked
        assert done.done(), f'no result {3 * CANCEL_BOUND:g} s after the cancel'
        rclpy.spin_until_future_complete(ros_node, cancel, timeout_sec=5.0)
        outcome = done.result()
        assert outcome.status == GoalStatus.STATUS_CANCELED, (outcome.status,
                                                              outcome.result.message)
        assert not outcome.result.success and 'canceled' in outcome.result.message
        assert seconds < CANCEL_BOUND, f'the cancel was honoured after {seconds:.2f} s'
        # the gripper's grasp was canceled too: it takes a new goal at once
        accepted, result = run_action(ros_node, gripper, ExecutePlan.Goal(gripper_angles=[0.0]),
                                      timeout=60.0)
        assert accepted and result.success, result and result.message
        assert result.measured_widths[0] == pytest.approx(0.02, rel=5e-3)
    finally:
        recognize.destroy()
        gripper.destroy()
    slow_cell.check()


def test_a_recognition_canceled_while_it_plans_ends_at_once(ros_node, fast_cell,
                                                            recognize_part_action):
    """Ten 64-gons of one size with a coarse tolerance: a plan that outlasts the recognizer's
    budget (5 s), unless the cancel stops it."""
    import rclpy
    from action_msgs.msg import GoalStatus
    gons = inscribed_polygons(np.random.default_rng(1), 10, 64, 0.02)
    handle = send_goal(ros_node, recognize_part_action, recognize_goal(
        [(f'gon{k}', o) for k, o in enumerate(gons)], sensor_tolerance=1e-3))
    end = time.monotonic() + 1.0                     # planning now
    while time.monotonic() < end:
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    asked = time.monotonic()
    handle.cancel_goal_async()
    done = handle.get_result_async()
    rclpy.spin_until_future_complete(ros_node, done, timeout_sec=3 * CANCEL_BOUND)
    seconds = time.monotonic() - asked
    assert done.done(), f'no result {3 * CANCEL_BOUND:g} s after the cancel'
    outcome = done.result()
    assert outcome.status == GoalStatus.STATUS_CANCELED, outcome.result.message
    assert 'canceled' in outcome.result.message and 'budget' not in outcome.result.message, \
        outcome.result.message
    assert seconds < CANCEL_BOUND, f'the cancel was honoured after {seconds:.2f} s'
    fast_cell.check()


def test_sigint_mid_grasp_stops_the_recognizer_cleanly(ros_node, start_nodes, slow_cell):
    from orienter_interfaces.action import RecognizePart
    spec = recognizer_spec('-p', 'gripper_action:=/rt/gripper/execute_plan',
                           '-p', 'jaw_width_topic:=/rt/jaw_width', ns='/sig',
                           name='recognizer_sig')
    proc = start_nodes(spec, timeout=60.0).processes[spec.name]
    place_part(ros_node, 'square', SQUARE, (0.0, 0.0, 0.3), ns='/rt')
    recognize = action_client(ros_node, RecognizePart, '/sig/recognize_part')
    try:
        send_goal(ros_node, recognize, recognize_goal(
            catalogue('square', 'rect'), sensor_tolerance=SENSOR_TOLERANCE))
        wait_for_a_running_grasp(ros_node, '/rt/jaw_width')
        proc.expected_exit = True
        os.kill(proc.pid, signal.SIGINT)
        code, seconds = wait_for_exit(proc, 4 * STOP_BOUND)
    finally:
        recognize.destroy()
    log = proc.last_lines(200)
    assert code is not None, f'still running {4 * STOP_BOUND:g} s after SIGINT'
    assert seconds < STOP_BOUND, f'stopped {seconds:.1f} s after SIGINT'
    assert code == 0, (code, log)
    noise = ('Traceback', 'RCLError', 'exception', '[ERROR]', 'Goal state not set')
    assert not [line for line in log if any(word in line for word in noise)], log
