"""Node ``recognizer``: identify the part in the simulated gripper from its jaw widths.

Interfaces: the rows of node ``recognizer`` in the README's "Interfaces" table (it serves the
``recognize_part`` action and uses the gripper's ``gripper/execute_plan`` action and
``jaw_width`` topic, relative names; QoS from ``nodes.qos``).

A goal's candidate parts get a recognition tree from the ROS-free core
(``planning.recognition``, Rao 1993, Sec. 2.2; the same ``recognition_*`` limits and
``length_tolerance`` as the planner's ``plan_recognition``), which then runs on-line (Rao 1993,
Sec. 2.2.4): for each grasp node rotate the gripper by the node's ``rotate_by`` (the recognizer
keeps the absolute gripper angle: beta += rotate_by), squeeze through the gripper's
``ExecutePlan`` action (one angle per goal, ``gripper_client``: the reading is the result's
``measured_widths[0]``, cross-checked against ``jaw_width``) and narrow the candidates with
``OnlineRecognizer``.  At the leaf the readings are checked against the identified part's
predicted widths (``planning.recognition.residual``): a part outside the catalogue whose widths
landed in the tree's ranges is reported as not in the catalogue, with the worst residual and
its grasp, instead of as the part it resembles.  One goal at a time (the gripper holds one
part); a second goal is rejected while one runs.

**Cancel and shutdown.**  A cancel request, or the ROS context shutting down (SIGINT, SIGTERM),
ends the recognition within ``gripper_client.WAIT_SLICE`` of it, while planning (the plan's
budget polls it) or while a grasp runs (that grasp's gripper goal is canceled and its end
awaited, ``cancel_timeout``).  Every goal callback runs on a ``MultiThreadedExecutor`` in one
``ReentrantCallbackGroup``; the execute callback waits on futures that other threads complete,
never spins.
"""

from __future__ import annotations

import math
import threading

from orienter_interfaces.action import RecognizePart
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.nodes import gripper_client, qos, recognition_params
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, settle_goal
from orienter_nodes.nodes.conversions import (
    fill_recognition_result, recognition_plan_from_msgs, recognition_plan_summary)
from orienter_nodes.nodes.executable import spin_node
from orienter_nodes.nodes.gripper_client import GripperClient, Interrupted
from orienter_nodes.planning.recognition import (
    check_in_catalogue, OnlineRecognizer, PlanningCancelled)

PARAMS = (
    Param('initial_gripper_angle', 0.0,
          'Gripper angle (rad, world) assumed before the first grasp; the first grasp of a plan '
          'may be made at any angle.', -2 * math.pi, 2 * math.pi),
    Param('max_grasps', 64,
          'Most grasps one recognition may make (a plan is never deeper than its stable '
          'orientations).', 1, 10_000),
    Param('width_reading_error', 2e-5,
          "Largest error (m) of the gripper's width reading of a catalogue part (the simulated "
          'physics reads within about 2 um; add 4 times its sensor_noise). A reading farther '
          'than this, or than half the sensor tolerance, from the identified part\'s predicted '
          'width reports the part as not in the catalogue.', 0.0, 0.01),
    Param('angular_accuracy', math.radians(1.0),
          "The gripper's angle error (rad; the gripper's angular_accuracy): a grasp that close "
          'to a step boundary of the squeeze function may end in either neighbouring stable '
          'orientation, and both are predicted widths.', 0.0, 0.5),
)

NODE_PARAMS = recognition_params.PARAMS + gripper_client.PARAMS + PARAMS
"""Every parameter the node declares: the recognition planner's, the gripper client's and its
own."""


class RecognizerNode(Node):
    """Runs recognition plans on the gripper; all planning happens in the ROS-free core."""

    def __init__(self, **kwargs) -> None:
        super().__init__('recognizer', **kwargs)
        self.params = declare_parameters(self, NODE_PARAMS)
        self.group = ReentrantCallbackGroup()
        self.gripper_angle = float(wrap(self.params['initial_gripper_angle']))
        self._busy = threading.Lock()
        self.gripper = GripperClient(self, self.params, self.group)
        self.server = ActionServer(
            self, RecognizePart, 'recognize_part', execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _: CancelResponse.ACCEPT,
            callback_group=self.group, **qos.ACTION_QOS)
        self.get_logger().info('recognizer ready: recognize_part')

    # ------------------------------------------------------------------ callbacks
    def _on_goal(self, goal) -> GoalResponse:
        if self._busy.locked():
            self.get_logger().warning('rejected a goal: a recognition is already running')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _execute(self, goal_handle):
        result = RecognizePart.Result()
        with self._busy:
            self._recognize(goal_handle, result)     # guarded: a failure fills the result
        try:                        # shut down, the state is set but cannot be published
            settle_goal(goal_handle, result.success)
        except Exception as exc:  # noqa: B902 - rclpy raises RCLError once the context is down
            if self.context.ok():
                self.get_logger().error(f'could not report the goal state: {exc}')
        return result

    def _stop_reason(self, goal_handle) -> str:
        """Why the recognition must stop now ('' to go on)."""
        if not self.context.ok():
            return 'the recognizer is shutting down'
        if goal_handle.is_cancel_requested:
            return 'canceled'
        return ''

    def _feedback(self, goal_handle, feedback) -> None:
        """Publish ``feedback``; the context shutting down meanwhile ends the walk."""
        try:
            goal_handle.publish_feedback(feedback)
        except Exception:  # noqa: B902 - rclpy raises RCLError once the context is shut down
            if self.context.ok():
                raise
            raise Interrupted('the recognizer is shutting down') from None

    # ------------------------------------------------------------------ the on-line walk
    @guarded(fail)
    def _recognize(self, goal_handle, result) -> None:
        try:
            self._walk(goal_handle, result)
        except (Interrupted, PlanningCancelled):   # the goal's end, not a refusal: not logged
            reason = self._stop_reason(goal_handle) or 'stopped'
            fail(result, f'{reason} after {len(result.widths)} grasp(s)')

    def _walk(self, goal_handle, result) -> None:
        def stop() -> str:
            return self._stop_reason(goal_handle)

        goal = goal_handle.request
        plan = recognition_plan_from_msgs(goal.parts, goal.sensor_tolerance, goal.planner,
                                          self.params, cancelled=lambda: bool(stop()))
        self.get_logger().info(recognition_plan_summary(plan))
        run = OnlineRecognizer(plan.tree)
        confirmed = 0
        while not run.finished:
            reason = stop()
            if reason:
                raise Interrupted(reason)
            if len(run.widths) >= self.params['max_grasps']:
                raise InputError(f"the plan needs more than max_grasps="
                                 f"{self.params['max_grasps']} grasps")
            beta = float(wrap(self.gripper_angle + run.next_rotation))
            grasp = self.gripper.grasp(beta, stop)
            self.gripper_angle = beta
            result.widths.append(grasp.width)
            result.gripper_angles.append(beta)
            confirmed += grasp.confirmed
            try:
                remaining = run.observe(grasp.width)
            except InputError as exc:
                raise InputError(f'grasp {len(result.widths) - 1} at '
                                 f'{math.degrees(beta):.2f} deg: {exc}') from None
            self._feedback(goal_handle, RecognizePart.Feedback(
                grasp_index=len(result.widths) - 1, jaw_width=grasp.width, gripper_angle=beta,
                remaining_parts=list(dict.fromkeys(c.part for c in remaining)),
                remaining_states=len(remaining)))
        ident = run.result()
        fit = check_in_catalogue(plan, ident, self.params['width_reading_error'],
                                 self.params['angular_accuracy'], list(result.gripper_angles))
        fill_recognition_result(result, ident, plan.tree.nodes[run.node].reason, grasp.pose,
                                self.gripper_angle)
        result.message += (f'; {result.grasps} grasp(s), {confirmed} confirmed on '
                           f"{self.params['jaw_width_topic']}; the widths fit '{fit.part}' "
                           f'within {fit.worst.value * 1e3:.4f} mm (tolerance '
                           f'{fit.tolerance * 1e3:.4f} mm)')
        self.get_logger().info(result.message)


def main(args=None) -> int:
    """Entry point of the ``recognizer`` executable."""
    return spin_node(RecognizerNode, args, lambda: MultiThreadedExecutor(num_threads=4),
                     doc=__doc__, params=NODE_PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
