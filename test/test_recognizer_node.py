"""Integration: the ``recognizer`` node's ``/recognize_part`` action, with no gripper.

Bad goals fail with a reason before any grasp, a missing gripper is reported, and a second goal
is rejected while one runs.  ``test_recognition_e2e`` runs it with the simulated gripper.
"""

import time

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import regular_polygon
from orienter_nodes.orchestrator.ros_client import run_action
from support import recognize_goal as goal, recognizer_spec

pytestmark = pytest.mark.ros

SQUARE = regular_polygon(4, 0.02)
TRIANGLE = np.array([(0.0, 0.0), (0.03, 0.0), (0.005, 0.02)])


# --------------------------------------------------------------------------- without a gripper
@pytest.fixture(scope='module')
def lonely(ros_node, start_nodes):
    """A recognizer with no gripper on the domain (short server timeout)."""
    return start_nodes(recognizer_spec('-p', 'server_timeout:=1.0'))


@pytest.mark.parametrize('parts, fields, reason', [
    ([], {}, 'empty'),
    ([('a', SQUARE), ('a', TRIANGLE)], {}, 'duplicate part names: a'),
    ([('rod', [(0, 0), (0.01, 0.01), (0.02, 0.02)])], {}, "'rod'"),
    ([('sq', SQUARE)], {'planner': 'greedy'}, 'unknown planner'),
    ([('sq', SQUARE)], {'sensor_tolerance': -1.0}, 'sensor_tolerance'),
    ([('sq', SQUARE), ('tri', TRIANGLE)], {}, 'not available'),
])
def test_goals_that_cannot_run_fail_with_a_reason(ros_node, lonely, recognize_part_action,
                                                  parts, fields, reason):
    accepted, result = run_action(ros_node, recognize_part_action, goal(parts, **fields),
                                  timeout=20.0)
    assert accepted
    assert not result.success
    assert reason.lower() in result.message.lower(), result.message
    assert result.grasps == 0 and len(result.widths) == 0
    lonely.check()


def test_a_second_goal_is_rejected_while_one_runs(ros_node, lonely, recognize_part_action):
    import rclpy
    action = recognize_part_action
    first = action.send_goal_async(goal([('sq', SQUARE), ('tri', TRIANGLE)]))
    rclpy.spin_until_future_complete(ros_node, first, timeout_sec=10.0)
    assert first.result().accepted
    end = time.monotonic() + 0.3          # let the first goal start executing
    while time.monotonic() < end:
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    accepted, _ = run_action(ros_node, action, goal([('sq', SQUARE)]), timeout=10.0)
    assert not accepted
    result = first.result().get_result_async()
    rclpy.spin_until_future_complete(ros_node, result, timeout_sec=10.0)
    assert 'not available' in result.result().result.message
    lonely.check()
