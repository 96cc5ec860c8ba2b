"""Node ``recognizer``: identify the part in the simulated gripper from its jaw widths.

Interfaces: the rows of node ``recognizer`` in the README's "Interfaces" table (it serves the
``recognize_part`` action and uses the gripper's ``gripper/execute_plan`` action and
``jaw_width`` topic, relative names; QoS from ``nodes.qos``).

A goal's candidate parts get a recognition tree from the ROS-free core
(``planning.recognition``, Rao 1993, Sec. 2.2; the same ``recognition_*`` limits as the planner's
``plan_recognition``), which then runs on-line (Rao 1993, Sec. 2.2.4): for each grasp node rotate
the gripper by the node's ``rotate_by`` (the recognizer keeps the absolute gripper angle:
beta += rotate_by), squeeze through the gripper's ``ExecutePlan`` action (one angle per goal),
read the width and narrow the candidates with ``OnlineRecognizer``.  One goal at a time (the
gripper holds one part); a second goal is rejected while one runs.  Cancelable between grasps.

**Which width is read.** The width of a grasp is the ``measured_widths[0]`` of that grasp's
``ExecutePlan`` result: the gripper's own reading at the end of the squeeze, once the jaws and
the part are at rest.  The ``jaw_width`` stream is the cross-check: it must deliver at least one
sample while the grasp runs (else the grasp fails: the sensor is not publishing), and a grasp
counts as *confirmed* when a sample within ``width_match_tolerance`` of the reading arrived
(``ExecutePlan`` releases the jaws at the end, so the last sample is the open width; a sample of
the closed jaws arrives only when the topic's rate samples the rest window, which is not
guaranteed in the gripper's as-fast-as-possible mode).  The result message says how many grasps
were confirmed; ``require_width_match`` makes an unconfirmed grasp an error.

Every goal callback runs on a ``MultiThreadedExecutor`` in one ``ReentrantCallbackGroup``: the
execute callback waits (bounded by ``grasp_timeout``) on futures that other threads complete; it
never spins.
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
from orienter_nodes.nodes import common, qos, recognition_params
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, spin_node
from orienter_nodes.nodes.conversions import recognition_plan_from_msgs, recognition_plan_summary
from orienter_nodes.planning.recognition import OnlineRecognizer

PARAMS = (
    Param('gripper_action', 'gripper/execute_plan',
          'ExecutePlan action of the gripper (relative name).', read_only=True),
    Param('jaw_width_topic', 'jaw_width',
          'Jaw-width topic of the gripper (std_msgs/Float64, m; relative name).', read_only=True),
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
    """``common.wait_future`` that fails the grasp when the gripper does not answer in time."""
    return common.wait_future(future, timeout, what, GraspFailed, ' (parameter grasp_timeout)')


class RecognizerNode(Node):
    """Runs recognition plans on the gripper; all planning happens in the ROS-free core."""

    def __init__(self, **kwargs) -> None:
        super().__init__('recognizer', **kwargs)
        self.params = declare_parameters(self, NODE_PARAMS)
        self.group = ReentrantCallbackGroup()
        self.gripper_angle = float(wrap(self.params['initial_gripper_angle']))
        self._busy = threading.Lock()
        self._samples_lock = threading.Lock()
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

    # ------------------------------------------------------------------ callbacks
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
        if goal_handle.is_cancel_requested and not result.success:
            goal_handle.canceled()
        elif result.success:
            goal_handle.succeed()
        else:
            goal_handle.abort()
        return result

    # ------------------------------------------------------------------ the on-line walk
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
        self._fill_result(result, run.result(), plan.tree.nodes[run.node].reason, pose)
        result.message += (f'; {result.grasps} grasp(s), {confirmed} confirmed on '
                           f"{self.params['jaw_width_topic']}")
        self.get_logger().info(result.message)

    def _fill_result(self, result, ident, reason: str, pose) -> None:
        result.success = True
        result.identified = ident.identified
        result.part = ident.part or ''
        result.candidate_parts = [c.part for c in ident.candidates]
        result.candidate_orientations = [float(c.orientation) for c in ident.candidates]
        result.candidate_periods = [float(c.period) for c in ident.candidates]
        result.reason = reason
        result.grasps = ident.grasps
        result.final_pose = pose
        if ident.orientation is not None:
            c = ident.candidates[0]
            result.orientation_known = True
            result.orientation = float(c.orientation)
            result.period = float(c.period)
            result.world_orientation = float(wrap(self.gripper_angle + c.orientation, c.period))
        if ident.identified:
            what = f"identified '{ident.part}'"
            if result.orientation_known:
                what += (f' at {math.degrees(result.orientation):.2f} deg to the gripper '
                         f'(mod {math.degrees(result.period):.1f} deg)')
            else:
                what += f' (orientation one of {len(ident.candidates)})'
        else:
            what = 'indistinguishable: ' + ', '.join(ident.parts) + (f' ({reason})' if reason
                                                                     else '')
        result.message = what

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
        if not samples:
            raise GraspFailed(f"no {self.params['jaw_width_topic']} sample arrived during the "
                              'grasp: is the gripper publishing the jaw width?')
        matched = min(abs(s - width) for s in samples) <= self.params['width_match_tolerance']
        if not matched and self.params['require_width_match']:
            closest = min(samples, key=lambda s: abs(s - width))
            raise GraspFailed(f"no {self.params['jaw_width_topic']} sample matches the reading "
                              f'{width:.6g} m (closest {closest:.6g} m)')
        return width, outcome.final_pose, matched


def main(args=None) -> int:
    """Entry point of the ``recognizer`` executable."""
    return spin_node(RecognizerNode, args, lambda: MultiThreadedExecutor(num_threads=4),
                     doc=__doc__, params=NODE_PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
