"""Node ``recognizer``: identify the part in the simulated gripper from its jaw widths.

Interfaces: the rows of node ``recognizer`` in the README's "Interfaces" table; what a goal does
is in the README's "Recognizing a part".  The candidates get a recognition tree from the ROS-free
core (``planning.recognition``, Rao 1993, Sec. 2.2, with the planner's ``recognition_*``
limits), walked on-line (Sec. 2.2.4) by ``OnlineRecognizer``: per grasp node the gripper angle
grows by ``rotate_by`` (beta += rotate_by) and one ``ExecutePlan`` goal squeezes there.  One goal
at a time; cancelable between grasps.

**Which width is read.** A grasp's width is its ``ExecutePlan`` result's ``measured_widths[0]``,
the gripper's reading at rest.  The ``jaw_width`` stream cross-checks it
(``planning.recognition.confirm_reading``): at least one sample must arrive during the grasp,
and one within ``width_match_tolerance`` confirms it (not guaranteed as fast as possible: the
jaws reopen before the result); ``require_width_match`` makes an unconfirmed grasp an error.

Callbacks run on a ``MultiThreadedExecutor``, one ``ReentrantCallbackGroup``; ``_execute`` waits
(``grasp_timeout``) on futures that other threads complete, never spinning.
"""

from __future__ import annotations

import math
import threading
import time

from geometry_msgs.msg import Pose2D
from orienter_interfaces.action import ExecutePlan, RecognizePart
from rclpy.action import ActionClient, ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float64

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.nodes import qos, recognition_params
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, settle_goal
from orienter_nodes.nodes.executable import spin_node
from orienter_nodes.nodes.conversions import (
    fill_recognition_result, recognition_plan_from_msgs, recognition_plan_summary)
from orienter_nodes.planning.recognition import confirm_reading, OnlineRecognizer

PARAMS = (
    Param('gripper_action', 'gripper/execute_plan',
          'ExecutePlan action of the gripper (relative name).'),
    Param('jaw_width_topic', 'jaw_width',
          'Jaw-width topic of the gripper (std_msgs/Float64, m; relative name).'),
    Param('initial_gripper_angle', 0.0,
          'Gripper angle (rad, world) assumed before the first grasp; the first grasp of a plan '
          'may be made at any angle.', -2 * math.pi, 2 * math.pi),
    Param('grasp_timeout', 30.0,
          'Seconds to wait for the gripper to accept and finish one grasp.', 0.1, 600.0),
    Param('server_timeout', 10.0,
          'Seconds to wait for the gripper action server to appear.', 0.1, 600.0),
    Param('jaw_width_settle_time', 0.05,
          'Seconds to keep collecting jaw_width samples after a grasp result.', 0.0, 5.0),
    Param('width_match_tolerance', 1e-5,
          'A jaw_width sample within this distance (m) of the reading confirms a grasp.',
          0.0, 0.1),
    Param('require_width_match', False,
          'Fail a grasp that no jaw_width sample confirms.'),
    Param('max_grasps', 64,
          'Most grasps one recognition may make (a plan is never deeper than its stable '
          'orientations).', 1, 10_000),
)

NODE_PARAMS = recognition_params.PARAMS + PARAMS
"""Every parameter the node declares: the recognition planner's and its own."""


class GraspFailed(InputError):
    """The gripper could not make a grasp (not available, rejected, failed, timed out)."""


def wait_future(future, timeout: float, what: str):
    """Block this (worker) thread until ``future`` is done; never spins the executor."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        raise GraspFailed(f'{what} did not complete within {timeout:g} s (parameter '
                          'grasp_timeout)')
    return future.result()


class RecognizerNode(Node):
    """Runs recognition plans on the gripper; all planning happens in the ROS-free core."""

    def __init__(self, **kwargs) -> None:
        super().__init__('recognizer', **kwargs)
        self.params = declare_parameters(self, NODE_PARAMS)
        self.group = ReentrantCallbackGroup()
        self.gripper_angle = float(wrap(self.params['initial_gripper_angle']))
        self._busy, self._samples_lock = threading.Lock(), threading.Lock()
        self._samples: list[float] | None = None
        self.gripper = ActionClient(self, ExecutePlan, self.params['gripper_action'],
                                    callback_group=self.group, **qos.ACTION_QOS)
        self.width_sub = self.create_subscription(
            Float64, self.params['jaw_width_topic'], self._on_width, qos.JAW_WIDTH,
            callback_group=self.group)
        self.server = ActionServer(
            self, RecognizePart, 'recognize_part', execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _: CancelResponse.ACCEPT,
            callback_group=self.group, **qos.ACTION_QOS)
        self.get_logger().info('recognizer ready: recognize_part')

    def _on_width(self, msg: Float64) -> None:
        with self._samples_lock:
            if self._samples is not None:
                self._samples.append(float(msg.data))

    def _on_goal(self, goal) -> GoalResponse:
        if self._busy.locked():
            self.get_logger().warning('rejected a goal: a recognition is already running')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _execute(self, goal_handle):
        result = RecognizePart.Result()
        with self._busy:
            self._recognize(goal_handle, result)     # guarded: a failure fills the result
        settle_goal(goal_handle, result.success)
        return result

    @guarded(fail)
    def _recognize(self, goal_handle, result) -> None:
        goal = goal_handle.request
        plan = recognition_plan_from_msgs(goal.parts, goal.sensor_tolerance, goal.planner,
                                          self.params)
        self.get_logger().info(recognition_plan_summary(plan))
        run = OnlineRecognizer(plan.tree)
        confirmed = 0
        pose = Pose2D()
        while not run.finished:
            if goal_handle.is_cancel_requested:
                raise InputError(f'canceled after {len(run.widths)} grasp(s)')
            if len(run.widths) >= self.params['max_grasps']:
                raise InputError(f"the plan needs more than max_grasps="
                                 f"{self.params['max_grasps']} grasps")
            beta = float(wrap(self.gripper_angle + run.next_rotation))
            width, pose, matched = self._grasp(beta)
            self.gripper_angle = beta
            result.widths.append(width)
            result.gripper_angles.append(beta)
            confirmed += matched
            try:
                remaining = run.observe(width)
            except InputError as exc:
                raise InputError(f'grasp {len(result.widths) - 1} at '
                                 f'{math.degrees(beta):.2f} deg: {exc}') from None
            goal_handle.publish_feedback(RecognizePart.Feedback(
                grasp_index=len(result.widths) - 1, jaw_width=width, gripper_angle=beta,
                remaining_parts=list(dict.fromkeys(c.part for c in remaining)),
                remaining_states=len(remaining)))
        fill_recognition_result(result, run.result(), plan.tree.nodes[run.node].reason, pose,
                                self.gripper_angle)
        result.message += (f'; {result.grasps} grasp(s), {confirmed} confirmed on '
                           f"{self.params['jaw_width_topic']}")
        self.get_logger().info(result.message)

    def _grasp(self, beta: float) -> tuple[float, Pose2D, bool]:
        """One ExecutePlan goal at ``beta``: (reading, final pose, confirmed on jaw_width)."""
        timeout = self.params['grasp_timeout']
        if not self.gripper.wait_for_server(timeout_sec=self.params['server_timeout']):
            raise GraspFailed(f"the gripper action '{self.gripper._action_name}' is not "
                              'available: is the gripper node running?')
        with self._samples_lock:
            self._samples = []
        try:
            goal = ExecutePlan.Goal(gripper_angles=[beta],
                                    action=ExecutePlan.Goal.ACTION_SQUEEZE)
            handle = wait_future(self.gripper.send_goal_async(goal), timeout,
                                 'the gripper goal request')
            if not handle.accepted:
                raise GraspFailed('the gripper rejected the grasp goal (is another plan '
                                  'running on it?)')
            outcome = wait_future(handle.get_result_async(), timeout, 'the grasp').result
            time.sleep(self.params['jaw_width_settle_time'])
        finally:
            with self._samples_lock:
                samples, self._samples = self._samples, None
        if not outcome.success:
            raise GraspFailed(f'the gripper failed the grasp: {outcome.message}')
        if len(outcome.measured_widths) != 1:
            raise GraspFailed(f'the gripper returned {len(outcome.measured_widths)} widths '
                              'for one grasp')
        width = float(outcome.measured_widths[0])
        matched = confirm_reading(width, samples, self.params['width_match_tolerance'],
                                  self.params['require_width_match'],
                                  self.params['jaw_width_topic'])
        return width, outcome.final_pose, matched


def main(args=None) -> int:
    """Entry point of the ``recognizer`` executable."""
    return spin_node(RecognizerNode, args, lambda: MultiThreadedExecutor(num_threads=4),
                     doc=__doc__, params=NODE_PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
