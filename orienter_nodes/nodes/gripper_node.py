"""Node ``gripper``: the simulated instrumented parallel-jaw gripper (issue 3, Deliver 2).

The physics is the ROS-free ``orienter_nodes.sim.GripperSim`` (pymunk); this node only declares
parameters, converts messages and drives the simulation in steps, publishing as it goes.

Publications (relative names; with no namespace they are the absolute names below):

* ``jaw_width`` (std_msgs/Float64, m): the jaw-width sensor reading, published continuously at
  ``publish_rate`` Hz of **wall-clock time** in both modes (sample and hold: each tick publishes
  the latest reading, except that the first tick after a squeeze ends publishes that squeeze's
  reading at rest, so a subscriber sees it even when, as fast as possible, the jaws have
  already reopened).  QoS reliable + volatile, depth 10: reliable and best-effort subscribers
  both receive it.
* ``gripper/joint_states`` (sensor_msgs/JointState): two prismatic joints, ``left_jaw_joint``
  and ``right_jaw_joint``, each at half the jaw width (m, the jaw face's distance from the
  gripper centre line of its pair), published with every ``jaw_width`` sample.  QoS reliable +
  volatile, depth 10.
* ``gripper/part_pose`` (geometry_msgs/Pose2D): ground-truth part pose (x, y in m, theta = psi in
  rad, world frame), a debug topic: at ``publish_rate`` while a part is placed and at once after
  every change (place, end of a plan or grasp).  QoS reliable + volatile, depth 1.
* ``gripper/part_shape`` (orienter_interfaces/PartShape): the placed part's outline (part frame,
  m), once per ``place_part``.  QoS reliable + transient_local, depth 1 (late joiners get it).

Action and services:

* ``gripper/execute_plan`` (orienter_interfaces/action/ExecutePlan): rotate to each gripper angle,
  squeeze until the jaws and the part are at rest, read the width, release.  Feedback (step
  index, jaw width) at ``publish_rate`` and at the end of every squeeze; result: the width read
  at the end of each squeeze and the final ground-truth pose.  Cancelable (the jaws then open).
* ``gripper/place_part`` (orienter_interfaces/srv/PlacePart): put a part at a pose between the
  open jaws (replacing any part there).
* ``gripper/grasp_two_axis`` (orienter_interfaces/srv/GraspTwoAxis): one grasp of the two-axis
  gripper (rao.md App. B; ``GripperSim.start_two_axis``): the first pair squeezes at
  ``gripper_angle`` and is centred, then the second pair at ``gripper_angle + axis_angle``;
  the answer holds both pairs' widths and the final pose.  The jaws stay closed until the next
  squeeze or place_part.  Paced like a plan (``real_time``).

Refusals (``success: false`` / goal aborted, always with the reason): a degenerate or
out-of-bounds part, a non-finite pose or angle, an empty plan or one longer than
``max_plan_length``, an unknown action kind (``push_grasp`` is not supported yet), no part
placed, and anything sent while a plan or grasp runs (one at a time: the gripper holds one part).

**Modes** (parameter ``real_time``).  Real time: the simulation is paced to the wall clock (one
simulated second per second), so ``jaw_width`` shows the jaws closing at their physical speed.
As fast as possible (``real_time: false``): the simulation runs unpaced (a squeeze takes ~10 ms
of wall time); the topics keep their wall-clock rate, so a squeeze is seen by few samples (its
rest reading always among them).  Physics and readings are the same in both modes: they
depend only on the seed, the time step and the inputs, never on the pacing or on who listens.

The simulation runs in the action's (or service's) executor thread (a ``MultiThreadedExecutor``;
the publish timer has its own callback group), which owns the simulation while it runs; the
timer publishes a cached state and never touches the simulation (nor its noise generator).
"""

from __future__ import annotations

from dataclasses import fields
import contextlib
import math
import sys
import threading
import time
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
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, spin_node
from orienter_nodes.nodes.conversions import polygon_to_array
from orienter_nodes.sim import GripperConfig, GripperSim

JOINT_NAMES = ('left_jaw_joint', 'right_jaw_joint')
SQUEEZE = ExecutePlan.Goal.ACTION_SQUEEZE
PUSH_GRASP = ExecutePlan.Goal.ACTION_PUSH_GRASP
CACHE_STEPS = 16
"""Physics steps between refreshes of the cached part pose and cancel checks."""
MIN_SLEEP = 0.002
"""s: in real-time mode the simulation sleeps once it is this far ahead of the wall clock."""


PARAMS = (
    Param('publish_rate', 50.0, 'Rate (Hz, wall clock) of jaw_width, gripper/joint_states and '
          'gripper/part_pose.', 0.1, 1000.0, read_only=True),
    Param('real_time', True, 'Pace the simulation to the wall clock (true) or run it as fast '
          'as possible (false).', read_only=True),
    Param('max_plan_length', 100, 'Most gripper angles one ExecutePlan goal may hold.',
          1, 100_000, read_only=True),
    Param('centre_x', 0.0, 'World x of the gripper centre, m.', read_only=True),
    Param('centre_y', 0.0, 'World y of the gripper centre, m.', read_only=True),
)

SIM_DESCRIPTIONS = {
    'time_step': 'Fixed physics time step, s.',
    'solver_iterations': 'pymunk contact/constraint solver iterations per step.',
    'collision_slop': 'Allowed overlap of part and jaws, m.',
    'overlap_time': 'e-folding time of overlap removal, s.',
    'seed': 'Seed of the sensor-noise generator (a fixed seed and time step give a '
            'deterministic run).',
    'squeeze_force': 'Jaw force: closing (and opening) force between the two jaws, N.',
    'closing_speed': 'Jaw speed: free closing speed of the jaws, m/s.',
    'jaw_mass': 'Mass of each jaw, kg.',
    'jaw_length': 'Length of each jaw along its face, m.',
    'jaw_thickness': 'Thickness of each jaw, m.',
    'open_margin': 'Open jaws clear the part by this much, m.',
    'areal_density': 'Areal density of the part (uniform), kg/m^2.',
    'drag_time': 'e-folding time of the part velocity on the table (quasi-static sliding), s.',
    'jaw_drag_time': 'e-folding time of the jaw velocity in their guides, s.',
    'contact_friction': 'Coulomb friction coefficient jaw/part (0 = frictionless).',
    'modified_grasp_delta': "Rao's modified grasp (rao.md App. A.1), rad: each squeeze at beta "
                            'is three, at beta, beta - delta and beta (0 = off); keep it below '
                            "the parts' smallest stable-unstable separation.",
    'rest_window': 'Window of the rest test that ends a squeeze, s.',
    'rest_width': 'Rest test: largest change of the mean jaw width between windows, m.',
    'rest_angle': 'Rest test: largest change of the mean part angle between windows, rad.',
    'rest_distance': 'Rest test: largest move of the mean part position between windows, m.',
    'max_squeeze_time': 'Simulated seconds before an unsettled squeeze gives up.',
    'max_release_time': 'Simulated seconds before an unfinished release gives up.',
    'sensor_noise': 'Standard deviation of the jaw-width reading, m (0 = exact).',
    'min_part_size': 'Smallest part diameter accepted, m.',
    'max_part_size': 'Largest part diameter accepted, m.',
    'min_part_width': 'Thinnest part accepted (smallest jaw width), m.',
    'max_vertices': 'Largest part outline (points) accepted.',
}


def sim_params() -> tuple[Param, ...]:
    """One read-only parameter per ``GripperConfig`` field, same name, same default.

    Ranges are left to ``GripperConfig.validated()`` (one place checks them); a field without a
    description here still becomes a parameter.
    """
    default = GripperConfig()
    return tuple(Param(f.name, getattr(default, f.name),
                       SIM_DESCRIPTIONS.get(f.name, f'GripperConfig.{f.name} '
                                                    '(orienter_nodes/sim/config.py).'),
                       read_only=True)
                 for f in fields(GripperConfig))


def pose_msg(pose) -> Pose2D:
    """``geometry_msgs/Pose2D`` from a (x, y, psi) pose."""
    return Pose2D(x=float(pose[0]), y=float(pose[1]), theta=float(pose[2]))


class Stopped(Exception):
    """The node is shutting down or the goal was canceled while the simulation ran."""


class GripperNode(Node):
    """Serves the simulated gripper; all physics happens in ``orienter_nodes.sim``."""

    def __init__(self, **kwargs) -> None:
        super().__init__('gripper', **kwargs)
        self._busy = threading.Lock()
        self._stopping = threading.Event()
        self.params = p = declare_parameters(self, PARAMS + sim_params())
        try:
            self.sim = GripperSim(GripperConfig.from_values(p),
                                  centre=(p['centre_x'], p['centre_y']))
        except InputError:
            self.destroy_node()
            raise
        self.context.on_shutdown(self._stopping.set)
        self._width = self.sim.jaw_width()       # cached reading (the timer publishes it)
        self._held: float | None = None          # rest reading of a squeeze not yet published
        self._held_lock = threading.Lock()
        self._pose: Pose2D | None = None         # cached ground-truth pose, None = no part
        self._period = 1.0 / p['publish_rate']
        self.group = ReentrantCallbackGroup()
        self.width_pub = self.create_publisher(Float64, 'jaw_width', qos.JAW_WIDTH)
        self.joint_pub = self.create_publisher(JointState, 'gripper/joint_states', qos.JAW_WIDTH)
        self.pose_pub = self.create_publisher(Pose2D, 'gripper/part_pose', qos.PART_POSE)
        self.shape_pub = self.create_publisher(PartShape, 'gripper/part_shape', qos.PART_SHAPE)
        self.place_srv = self.create_service(PlacePart, 'gripper/place_part', self._on_place,
                                             callback_group=self.group, qos_profile=qos.SERVICE_QOS)
        self.two_axis_srv = self.create_service(GraspTwoAxis, 'gripper/grasp_two_axis',
                                                self._on_two_axis, callback_group=self.group,
                                                qos_profile=qos.SERVICE_QOS)
        self.server = ActionServer(
            self, ExecutePlan, 'gripper/execute_plan', execute_callback=self._execute,
            goal_callback=lambda _: GoalResponse.ACCEPT,
            cancel_callback=lambda _: CancelResponse.ACCEPT, callback_group=self.group)
        self.timer = self.create_timer(self._period, self._publish_state,
                                       callback_group=MutuallyExclusiveCallbackGroup())
        mode = 'real time' if p['real_time'] else 'as fast as possible'
        self.get_logger().info(
            f"gripper ready ({mode}, {p['publish_rate']:g} Hz, friction "
            f"{self.sim.config.contact_friction:g}, noise {self.sim.config.sensor_noise:g} m): "
            'gripper/execute_plan, gripper/place_part, gripper/grasp_two_axis')

    # ------------------------------------------------------------------ publishing
    def _publish_state(self) -> None:
        """Timer: publish the cached (or held rest) jaw width, joint states and part pose."""
        with self._held_lock:
            width = self._width if self._held is None else self._held
            self._held = None
        self._publish_width(width)
        if self._pose is not None:
            self.pose_pub.publish(self._pose)

    def _publish_width(self, width: float) -> None:
        self.width_pub.publish(Float64(data=float(width)))
        joints = JointState(name=list(JOINT_NAMES), position=[width / 2, width / 2])
        joints.header.stamp = self.get_clock().now().to_msg()
        self.joint_pub.publish(joints)

    def _pose_changed(self) -> Pose2D:
        """Refresh the cached pose from the simulation and publish it at once."""
        self._pose = pose_msg(self.sim.part_pose())
        self.pose_pub.publish(self._pose)
        return self._pose

    # ------------------------------------------------------------------ driving the simulation
    def drive(self, run, on_rest=None, feedback=None, cancel=None):
        """Step ``run`` to its end, paced as configured, publishing as it goes; its result.

        ``on_rest(state)`` is called with the last state of every squeeze (the jaws at rest),
        ``feedback(state)`` at most at ``publish_rate`` (wall clock), ``cancel()`` (True to stop)
        every ``CACHE_STEPS`` steps.  Raises ``Stopped`` on cancel or shutdown.  Only the thread
        holding ``self._busy`` may call it.
        """
        real_time = self.params['real_time']
        wall0 = time.monotonic()
        next_feedback = wall0
        sim0 = None
        last = None
        for n, state in enumerate(run, start=1):
            if sim0 is None:
                sim0 = state.time - self.sim.config.time_step
            if last is not None and last.phase == 'close' and (
                    state.phase != 'close' or state.step_index != last.step_index):
                self._rest(last, on_rest)
            last = state
            self._width = state.jaw_width
            now = None
            if n % CACHE_STEPS == 0:
                self._pose = pose_msg(self.sim.part_pose())
                self._check_running()
                if cancel is not None and cancel():
                    raise Stopped()
                now = time.monotonic()
                if feedback is not None and now >= next_feedback:
                    feedback(state)
                    next_feedback = now + self._period
            if real_time:
                ahead = (state.time - sim0) - ((now or time.monotonic()) - wall0)
                if ahead > MIN_SLEEP:
                    self._pose = pose_msg(self.sim.part_pose())
                    if self._stopping.wait(ahead):
                        raise Stopped()
        if last is not None and last.phase == 'close':
            self._rest(last, on_rest)
        return run.result

    def _check_running(self) -> None:
        """Raise ``Stopped`` once the node shuts down (Ctrl-C)."""
        if not self.context.ok():
            self._stopping.set()
        if self._stopping.is_set():
            raise Stopped()

    def destroy_node(self) -> None:
        self._stopping.set()
        super().destroy_node()

    def _rest(self, state, on_rest) -> None:
        """End of a squeeze: hold its rest reading for the next tick (which may come late)."""
        with self._held_lock:
            self._held = state.jaw_width
        if on_rest is not None:
            on_rest(state)

    def open_jaws(self) -> None:
        """After a cancel: open the jaws (a release) so the part is free, unless shutting down."""
        if not self._stopping.is_set():
            try:
                self.drive(self.sim.start_release())
            except Stopped:
                pass
        self._width = self.sim.jaws.width()

    @contextlib.contextmanager
    def _exclusive(self, retry: str):
        """Hold the gripper for one service request; refuse while a plan or grasp has it."""
        if not self._busy.acquire(blocking=False):
            raise InputError(f'the gripper is executing a plan or grasp; {retry} when it has '
                             'finished')
        try:
            yield
        finally:
            self._busy.release()

    # ------------------------------------------------------------------ place_part
    @guarded(fail)
    def _on_place(self, request, response):
        with self._exclusive('place the part'):
            name = request.part.name or 'part'
            outline = polygon_to_array(request.part.outline, f"outline of part '{name}'")
            pose = self.sim.place_part(outline, (request.pose.x, request.pose.y,
                                                 request.pose.theta))
            self._width = self.sim.jaws.width()
            self.shape_pub.publish(request.part)
            self._pose_changed()
        response.success = True
        response.message = (f"placed '{name}' ({len(outline)} outline points) at "
                            f'({pose.x:.4f}, {pose.y:.4f}) m, {math.degrees(pose.psi):.2f} deg; '
                            f'jaws open at {self._width * 1000:.2f} mm')
        self.get_logger().info(response.message)
        return response

    # ------------------------------------------------------------------ grasp_two_axis
    @guarded(fail)
    def _on_two_axis(self, request, response):
        with self._exclusive('send the grasp'):
            run = self.sim.start_two_axis(request.gripper_angle, request.axis_angle)
            try:
                grasp = self.drive(run)
            except Stopped:
                return fail(response, 'the gripper node is shutting down')
            response.final_pose = self._pose_changed()
        response.first_pair_width = float(grasp.first_width)
        response.second_pair_width = float(grasp.second_width)
        pose = grasp.pose
        summary = (f'two-axis grasp at {math.degrees(grasp.gripper_angle):.2f} deg / '
                   f'{math.degrees(grasp.axis_angle):.2f} deg in {grasp.sim_time:.2f} s '
                   f'simulated: widths {grasp.first_width * 1000:.3f} and '
                   f'{grasp.second_width * 1000:.3f} mm; final pose ({pose.x:.4f}, '
                   f'{pose.y:.4f}) m, {math.degrees(pose.psi):.2f} deg')
        response.success = grasp.settled
        response.message = summary if grasp.settled else (
            f'a stage did not come to rest within max_squeeze_time='
            f'{self.sim.config.max_squeeze_time:g} s; ' + summary)
        self.get_logger().info(response.message)
        return response

    # ------------------------------------------------------------------ execute_plan
    def _execute(self, goal_handle):
        result = ExecutePlan.Result()
        if not self._busy.acquire(blocking=False):
            return self._finish(goal_handle, result, False, 'refused: another plan or grasp is '
                                'running on the gripper; send the goal when it has finished')
        try:
            ok, message = self._run_plan(goal_handle, result)
        except InputError as exc:
            ok, message = False, f'refused: {exc}'
        except Stopped:
            ok, message = False, ('canceled' if not self._stopping.is_set()
                                  else 'the gripper node is shutting down')
            if not self._stopping.is_set():
                self.open_jaws()
                self._pose_changed()
        except Exception as exc:  # noqa: B902 - a node must never die on one goal
            self.get_logger().error(f'internal error: {exc}\n{traceback.format_exc()}')
            ok, message = False, f'internal error: {type(exc).__name__}: {exc}'
        finally:
            self._busy.release()
        return self._finish(goal_handle, result, ok, message)

    def _finish(self, goal_handle, result, ok: bool, message: str):
        result.success, result.message = ok, message
        log = self.get_logger()
        if self._stopping.is_set():
            pass                # the context is gone: no more logging to rosout
        elif ok:                # rclpy: one call site, one severity
            log.info(f'execute_plan: {message}')
        else:
            log.warning(f'execute_plan: {message}')
        try:
            if ok:
                goal_handle.succeed()
            elif goal_handle.is_cancel_requested:
                goal_handle.canceled()
            else:
                goal_handle.abort()
        except Exception as exc:  # noqa: B902 - e.g. the context is already shut down
            log.debug(f'could not report the goal state: {exc}')
        return result

    def _run_plan(self, goal_handle, result) -> tuple[bool, str]:
        goal = goal_handle.request
        if goal.action == PUSH_GRASP:
            raise InputError("action 'push_grasp' is not supported yet by the simulated "
                             "gripper; use 'squeeze'")
        if goal.action != SQUEEZE:
            raise InputError(f"unknown action kind '{goal.action}'; the gripper knows "
                             f"'{SQUEEZE}' ('{PUSH_GRASP}' is not supported yet)")
        run = self.sim.start_plan(list(goal.gripper_angles), self.params['max_plan_length'])

        def send(state) -> None:
            self._check_running()
            try:
                goal_handle.publish_feedback(ExecutePlan.Feedback(
                    step_index=state.step_index, jaw_width=float(state.jaw_width)))
            except Exception:   # noqa: B902 - publishing fails once Ctrl-C shut the context
                self._check_running()
                raise

        execution = self.drive(run, on_rest=send, feedback=send,
                               cancel=lambda: goal_handle.is_cancel_requested)
        result.measured_widths = [float(w) for w in execution.widths]
        result.final_pose = self._pose_changed()
        unsettled = [i for i, s in enumerate(execution.squeezes) if not s.settled]
        pose = execution.final_pose
        summary = (f'{len(goal.gripper_angles)} squeeze(s) in {execution.sim_time:.2f} s '
                   'simulated; widths '
                   + ', '.join(f'{w * 1000:.3f}' for w in execution.widths)
                   + f' mm; final pose ({pose.x:.4f}, {pose.y:.4f}) m, '
                   f'{math.degrees(pose.psi):.2f} deg')
        if unsettled:
            return False, (f'squeeze(s) {unsettled} did not come to rest within '
                           f'max_squeeze_time={self.sim.config.max_squeeze_time:g} s; '
                           + summary)
        return True, summary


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
