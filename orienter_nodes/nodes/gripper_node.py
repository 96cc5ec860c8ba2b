"""Node ``gripper``: the simulated instrumented parallel-jaw gripper.

Its topics, action and services, their QoS and the two modes (``real_time``) are in the README
(sections "Interfaces" and "Simulated gripper"); ``--help`` lists every parameter.  The physics,
the rest events that end a squeeze and the real-time pacing are the ROS-free
``orienter_nodes.sim``; this node declares the parameters, converts messages and publishes.
Jobs run in the action's or service's executor thread; the publish timer has its own callback
group and reads only what ``sim.LiveGripper`` caches for it.
"""

from __future__ import annotations

import math
import sys
import traceback

from geometry_msgs.msg import Pose2D
from orienter_interfaces.action import ExecutePlan
from orienter_interfaces.msg import PartShape
from orienter_interfaces.srv import GraspTwoAxis, PlacePart
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, settle_goal
from orienter_nodes.nodes.executable import spin_node
from orienter_nodes.nodes.conversions import joint_state_msg, part_geometry, pose2d_msg
from orienter_nodes.nodes.diagnostics import health_of
from orienter_nodes.sim import GripperConfig, GripperSim, LiveGripper, SHUTTING_DOWN, Stopped

PARAMS = (
    Param('publish_rate', 50.0, 'Rate (Hz, wall clock) of jaw_width, gripper/joint_states and '
          'gripper/part_pose.', 0.1, 1000.0),
    Param('real_time', True, 'Pace the simulation to the wall clock (true) or run it as fast '
          'as possible (false).'),
    Param('max_plan_length', 100, 'Most gripper angles one ExecutePlan goal may hold.',
          1, 100_000),
    Param('centre_x', 0.0, 'World x of the gripper centre, m.'),
    Param('centre_y', 0.0, 'World y of the gripper centre, m.'),
) + tuple(Param(name, default, description)     # ranges: GripperConfig
          for name, default, description in GripperConfig.parameters())


class GripperNode(Node):
    """Serves the simulated gripper; all physics happens in ``orienter_nodes.sim``."""

    def __init__(self, **kwargs) -> None:
        super().__init__('gripper', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        try:
            self.sim = GripperSim(GripperConfig.from_values(p),
                                  centre=(p['centre_x'], p['centre_y']))
        except InputError:
            self.destroy_node()
            raise
        self.live = LiveGripper(self.sim, p['real_time'], 1.0 / p['publish_rate'],
                                alive=self.context.ok)
        self.context.on_shutdown(self.live.stop)
        group = ReentrantCallbackGroup()
        self.width_pub = self.create_publisher(Float64, 'jaw_width', qos.JAW_WIDTH)
        self.joint_pub = self.create_publisher(JointState, 'gripper/joint_states', qos.JAW_WIDTH)
        self.pose_pub = self.create_publisher(Pose2D, 'gripper/part_pose', qos.PART_POSE)
        self.shape_pub = self.create_publisher(PartShape, 'gripper/part_shape', qos.PART_SHAPE)
        self.width_pub, self.joint_pub = health_of(self).watch(       # part_pose: once placed
            p['publish_rate'], self.width_pub, self.joint_pub)
        self.create_service(PlacePart, 'gripper/place_part', self._on_place, callback_group=group,
                            qos_profile=qos.SERVICE_QOS)
        self.create_service(GraspTwoAxis, 'gripper/grasp_two_axis', self._on_two_axis,
                            callback_group=group, qos_profile=qos.SERVICE_QOS)
        self.server = ActionServer(
            self, ExecutePlan, 'gripper/execute_plan', execute_callback=self._execute,
            goal_callback=lambda _: GoalResponse.ACCEPT,
            cancel_callback=lambda _: CancelResponse.ACCEPT, callback_group=group,
            **qos.ACTION_QOS)
        self.create_timer(1.0 / p['publish_rate'], self._publish_state,
                          callback_group=MutuallyExclusiveCallbackGroup())
        self.get_logger().info(
            f"gripper ready ({'real time' if p['real_time'] else 'as fast as possible'}, "
            f"{p['publish_rate']:g} Hz, friction {self.sim.config.contact_friction:g}, noise "
            f'{self.sim.config.sensor_noise:g} m): gripper/execute_plan, gripper/place_part, '
            'gripper/grasp_two_axis')

    def destroy_node(self) -> None:
        if hasattr(self, 'live'):
            self.live.stop()
        super().destroy_node()

    def _publish_state(self) -> None:
        """Timer: publish the jaw width (a held rest reading first), joint states, part pose."""
        width, pose = self.live.sample()
        self.width_pub.publish(Float64(data=float(width)))
        now = self.get_clock().now().to_msg()
        self.joint_pub.publish(joint_state_msg(width, now, self.live.jaw_frame()))
        if pose is not None:
            self.pose_pub.publish(pose2d_msg(pose))

    def _pose_changed(self) -> Pose2D:
        msg = pose2d_msg(self.live.part_pose())     # at once, after a place, plan or grasp
        self.pose_pub.publish(msg)
        return msg

    @guarded(fail)
    def _on_place(self, request, response):
        with self.live.exclusive('place the part'):
            name = request.part.name or 'part'
            outline, bulges = part_geometry(request.part, f"outline of part '{name}'",
                                            self.sim.config.max_vertices, 'max_vertices')
            pose = self.live.place_part(outline, (request.pose.x, request.pose.y,
                                                  request.pose.theta), bulges)
            opened = self.sim.jaws.width()
            self.shape_pub.publish(request.part)
            self._pose_changed()
        response.success = True
        response.message = (f"placed '{name}' ({len(outline)} outline points) at "
                            f'({pose.x:.4f}, {pose.y:.4f}) m, {math.degrees(pose.psi):.2f} deg; '
                            f'jaws open at {opened * 1000:.2f} mm')
        self.get_logger().info(response.message)
        return response

    @guarded(fail)
    def _on_two_axis(self, request, response):
        with self.live.exclusive('send the grasp'):
            run = self.sim.start_two_axis(request.gripper_angle, request.axis_angle)
            try:
                grasp = self.live.drive(run)
            except Stopped:
                return fail(response, SHUTTING_DOWN)
            response.final_pose = self._pose_changed()
        response.first_pair_width = float(grasp.first_width)
        response.second_pair_width = float(grasp.second_width)
        response.success = grasp.settled
        response.message = grasp.summary(self.sim.config.max_squeeze_time)
        self.get_logger().info(response.message)
        return response

    def _execute(self, goal_handle):
        result = ExecutePlan.Result()
        ok, message = False, ('refused: another plan or grasp is running on the gripper; send '
                              'the goal when it has finished')
        if self.live.busy.acquire(blocking=False):
            try:
                ok, message = self._run_plan(goal_handle, result)
            except InputError as exc:
                message = f'refused: {exc}'
            except Stopped:
                message = self.live.stopped()
                if not self.live.stopping.is_set():
                    self._pose_changed()        # the jaws opened: the part is free
            except Exception as exc:  # noqa: B902 - a node must never die on one goal
                self.get_logger().error(f'internal error: {exc}\n{traceback.format_exc()}')
                message = f'internal error: {type(exc).__name__}: {exc}'
            finally:
                self.live.busy.release()
        result.success, result.message = ok, message
        log = self.get_logger()
        if self.live.stopping.is_set():
            pass                # the context has shut down: rosout takes no more logging
        elif ok:                # rclpy: one call site, one severity
            log.info(f'execute_plan: {message}')
        else:
            log.warning(f'execute_plan: {message}')
        try:
            settle_goal(goal_handle, ok, self, 'gripper/execute_plan', message)
        except Exception as exc:  # noqa: B902 - e.g. the context is already shut down
            log.debug(f'could not report the goal state: {exc}')
        return result

    def _run_plan(self, goal_handle, result) -> tuple[bool, str]:
        goal = goal_handle.request
        run = self.sim.start_plan(list(goal.gripper_angles), self.params['max_plan_length'],
                                  goal.action or goal.ACTION_SQUEEZE, goal.push_distance)

        def send(state) -> None:
            goal_handle.publish_feedback(ExecutePlan.Feedback(
                step_index=state.step_index, jaw_width=float(state.jaw_width)))

        execution = self.live.drive(run, on_rest=send, feedback=send,
                                    cancel=lambda: goal_handle.is_cancel_requested)
        result.measured_widths = [float(w) for w in execution.widths]
        result.final_pose = self._pose_changed()
        return execution.settled, execution.summary(self.sim.config.max_squeeze_time)


def main(args=None) -> int:
    """Entry point of the ``gripper`` executable."""
    try:
        return spin_node(GripperNode, args, lambda: MultiThreadedExecutor(num_threads=4),
                         doc=__doc__, params=PARAMS)
    except InputError as exc:
        print(f'gripper: cannot start: {exc}', file=sys.stderr)
        return 2


if __name__ == '__main__':
    raise SystemExit(main())
