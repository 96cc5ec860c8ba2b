"""The recognizer's side of the gripper: one grasp per ``ExecutePlan`` goal, every wait
interruptible.

A grasp is one goal with one gripper angle; its width is the goal result's
``measured_widths[0]`` (the gripper's reading at rest), cross-checked against the ``jaw_width``
stream (``planning.recognition.confirm_reading``): at least one sample must arrive while the
grasp runs (else the sensor is not publishing), and the grasp counts as *confirmed* when a sample
lies within ``width_match_tolerance`` of the reading (``ExecutePlan`` reopens the jaws at the
end, so the closed width is on the stream only when its rate sampled the rest window;
``require_width_match`` makes that mandatory).

**Waits.**  The client runs in an executor's worker thread and never spins: it waits on futures
that other threads complete, in slices of ``WAIT_SLICE`` s, and between slices asks the caller's
``stop()`` whether to give up (the recognition was canceled, the node is shutting down).  So a
wait for the server, for the goal's acceptance or for its result ends within a slice of the
request, whatever ``grasp_timeout`` is.  A grasp goal already accepted is then canceled, and its
end awaited for at most ``cancel_timeout`` s, so the gripper is idle again when the caller
reports the end; once the ROS context is shut down (SIGINT, SIGTERM) nothing can be sent, and the
gripper finishes its one grasp on its own.
"""

from __future__ import annotations

from dataclasses import dataclass
import threading
import time
from typing import Callable

from geometry_msgs.msg import Pose2D
from orienter_interfaces.action import ExecutePlan
from rclpy.action import ActionClient
from std_msgs.msg import Float64

from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import Param
from orienter_nodes.planning.recognition import confirm_reading

WAIT_SLICE = 0.05
"""s between two looks at ``stop()`` while a wait blocks: the latency of a cancel or shutdown."""

PARAMS = (
    Param('gripper_action', 'gripper/execute_plan',
          'ExecutePlan action of the gripper (relative name).'),
    Param('jaw_width_topic', 'jaw_width',
          'Jaw-width topic of the gripper (std_msgs/Float64, m; relative name).'),
    Param('grasp_timeout', 30.0,
          'Seconds to wait for the gripper to accept and finish one grasp.', 0.1, 600.0),
    Param('server_timeout', 10.0,
          'Seconds to wait for the gripper action server to appear.', 0.1, 600.0),
    Param('cancel_timeout', 1.0,
          'Seconds to wait, after a recognition is canceled, for the gripper to end the grasp '
          'it was making (it reopens the jaws).', 0.0, 60.0),
    Param('jaw_width_settle_time', 0.05,
          'Seconds to keep collecting jaw_width samples after a grasp result.', 0.0, 5.0),
    Param('width_match_tolerance', 1e-5,
          'A jaw_width sample within this distance (m) of the reading confirms a grasp.',
          0.0, 0.1),
    Param('require_width_match', False,
          'Fail a grasp that no jaw_width sample confirms.'),
)
"""The parameters of the gripper client (the recognizer declares them)."""


class GraspFailed(InputError):
    """The gripper could not make a grasp (not available, rejected, failed, timed out)."""


class Interrupted(InputError):
    """A wait was given up because ``stop()`` gave a reason (canceled, shutting down)."""


@dataclass(frozen=True)
class Grasp:
    """One grasp's outcome: the reading (m), the part's final pose, confirmed on the stream."""

    width: float
    pose: Pose2D
    confirmed: bool


def wait_until(ready: Callable[[], bool], pause: Callable[[float], object], seconds: float,
               stop: Callable[[], str], timeout_reason: str) -> None:
    """Return once ``ready()``; between looks ``pause(at most WAIT_SLICE)``.  Raise
    ``Interrupted`` as soon as ``stop()`` returns a reason, ``GraspFailed(timeout_reason)``
    after ``seconds``."""
    deadline = time.monotonic() + seconds
    while not ready():
        reason = stop()
        if reason:
            raise Interrupted(reason)
        remaining = deadline - time.monotonic()
        if remaining <= 0.0:
            raise GraspFailed(timeout_reason)
        pause(min(WAIT_SLICE, remaining))


def wait_future(future, timeout: float, what: str, stop: Callable[[], str]):
    """Block this worker thread until ``future`` is done and return its result (``wait_until``,
    woken as soon as it is done)."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    wait_until(done.is_set, done.wait, timeout, stop,
               f'{what} did not complete within {timeout:g} s (parameter grasp_timeout)')
    return future.result()


def _cancel_when_accepted(sent) -> None:
    """Cancel a grasp goal given up on before the gripper answered, once it is accepted."""
    handle = sent.result() if not sent.cancelled() and sent.exception() is None else None
    if handle is not None and handle.accepted:
        handle.cancel_goal_async()


class GripperClient:
    """``ExecutePlan`` client and ``jaw_width`` subscriber of one node (``params``: the values of
    ``PARAMS``); ``grasp(beta, stop)`` makes one grasp."""

    def __init__(self, node, params, callback_group) -> None:
        self.node = node
        self.params = params
        self._lock = threading.Lock()
        self._samples: list[float] | None = None
        self.action = ActionClient(node, ExecutePlan, params['gripper_action'],
                                   callback_group=callback_group, **qos.ACTION_QOS)
        self.subscription = node.create_subscription(
            Float64, params['jaw_width_topic'], self._on_width, qos.JAW_WIDTH,
            callback_group=callback_group)

    def _on_width(self, msg) -> None:
        with self._lock:
            if self._samples is not None:
                self._samples.append(float(msg.data))

    def _wait_for_server(self, stop: Callable[[], str]) -> None:
        wait_until(self.action.server_is_ready, time.sleep, self.params['server_timeout'], stop,
                   f"the gripper action '{self.params['gripper_action']}' is not available: is "
                   'the gripper node running?')

    def grasp(self, beta: float, stop: Callable[[], str]) -> Grasp:
        """One ``ExecutePlan`` goal at gripper angle ``beta`` (rad); ``stop()`` returns a reason
        to give up ('' to go on)."""
        self._wait_for_server(stop)
        timeout = self.params['grasp_timeout']
        with self._lock:
            self._samples = []
        try:
            goal = ExecutePlan.Goal(gripper_angles=[beta], action=ExecutePlan.Goal.ACTION_SQUEEZE)
            sent = self.action.send_goal_async(goal)
            try:
                handle = wait_future(sent, timeout, 'the gripper goal request', stop)
            except Interrupted:
                sent.add_done_callback(_cancel_when_accepted)
                raise
            if not handle.accepted:
                raise GraspFailed('the gripper rejected the grasp goal (is another plan '
                                  'running on it?)')
            outcome = self._result(handle, timeout, stop).result
            time.sleep(self.params['jaw_width_settle_time'])
        finally:
            with self._lock:
                samples, self._samples = self._samples, None
        return self._reading(outcome, samples)

    def _result(self, handle, timeout: float, stop: Callable[[], str]):
        """The result of an accepted grasp goal; interrupted, the goal is canceled first."""
        result = handle.get_result_async()
        try:
            return wait_future(result, timeout, 'the grasp', stop)
        except Interrupted:
            if self.node.context.ok():
                handle.cancel_goal_async()
                try:
                    wait_future(result, self.params['cancel_timeout'], 'the canceled grasp',
                                lambda: '' if self.node.context.ok() else 'shutting down')
                except (GraspFailed, Interrupted):
                    pass            # the caller's reason is what counts
            raise

    def _reading(self, outcome, samples: list[float]) -> Grasp:
        if not outcome.success:
            raise GraspFailed(f'the gripper failed the grasp: {outcome.message}')
        if len(outcome.measured_widths) != 1:
            raise GraspFailed(f'the gripper returned {len(outcome.measured_widths)} widths '
                              'for one grasp')
        width = float(outcome.measured_widths[0])
        matched = confirm_reading(width, samples, self.params['width_match_tolerance'],
                                  self.params['require_width_match'],
                                  self.params['jaw_width_topic'])
        return Grasp(width, outcome.final_pose, matched)
