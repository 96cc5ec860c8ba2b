"""The simulated gripper run live: one job at a time, paced, watched by a publishing thread.

A node serving the gripper runs squeezes in one thread while a timer in another publishes the
jaw width and the part pose.  ``LiveGripper`` keeps the two apart: the running thread owns the
simulation and caches what the publisher may read (the latest reading, the part pose, and the
rest reading of a squeeze that has ended, which ``sample`` hands out once so that the rest
reading is published even when the jaws have already reopened); the publisher never touches
the simulation (nor its noise generator).
"""

from __future__ import annotations

import contextlib
import threading
import time
from typing import Callable, Iterator

from orienter_nodes.errors import InputError
from orienter_nodes.sim.gripper import GripperSim, RestEvent, SimRun, SimState
from orienter_nodes.sim.pacing import RealTimePacer
from orienter_nodes.sim.part import PartPose

CACHE_STEPS = 16
"""Physics steps between refreshes of the cached part pose and stop checks."""


SHUTTING_DOWN = 'the gripper node is shutting down'
"""Why a job stopped when the gripper itself is stopping."""


class Stopped(Exception):
    """The run was canceled or the gripper is shutting down."""


class LiveGripper:
    """A ``GripperSim`` run for observers (see the module docstring).

    ``real_time`` paces runs to the wall clock (``RealTimePacer``); ``feedback_period`` (s, wall
    clock) spaces the feedback calls of ``drive``; ``alive()`` False (e.g. the middleware has
    shut down) stops a running job as ``stop()`` does.  ``clock`` is injectable for tests.
    """

    def __init__(self, sim: GripperSim, real_time: bool, feedback_period: float,
                 alive: Callable[[], bool] = lambda: True,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.sim = sim
        self.feedback_period = float(feedback_period)
        self.stopping = threading.Event()
        self.pacer = RealTimePacer(sim.config.time_step, real_time, clock=clock, sleep=self._wait)
        self._alive = alive
        self._clock = clock
        self.busy = threading.Lock()             # held by the running job
        self._cache = threading.Lock()
        self._width = sim.jaw_width()          # latest reading
        self._held: float | None = None        # rest reading not yet sampled
        self._pose: PartPose | None = None     # latest part pose, None = no part
        self._frame = self._jaw_frame()        # latest (beta, jaw pair centre offset x, y)

    # Observer side ----------------------------------------------------------------------------

    def sample(self) -> tuple[float, PartPose | None]:
        """(jaw width to publish now, part pose or None): a held rest reading comes first."""
        with self._cache:
            width = self._width if self._held is None else self._held
            self._held = None
        return width, self._pose

    def jaw_frame(self) -> tuple[float, float, float]:
        """(gripper angle beta rad, x, y m): the jaws' angle and the point midway between their
        faces relative to the gripper's home centre, as last cached by the running job."""
        return self._frame

    def _jaw_frame(self) -> tuple[float, float, float]:
        (x, y), (hx, hy) = self.sim.jaws.centre(), self.sim.home
        return self.sim.gripper_angle, x - hx, y - hy

    # Job side ---------------------------------------------------------------------------------

    @contextlib.contextmanager
    def exclusive(self, retry: str) -> Iterator[None]:
        """Hold the gripper for one job; InputError while another job has it (``retry`` says
        what to do again when it has finished)."""
        if not self.busy.acquire(blocking=False):
            raise InputError(f'the gripper is executing a plan or grasp; {retry} when it has '
                             'finished')
        try:
            yield
        finally:
            self.busy.release()

    def place_part(self, outline, pose, bulges=None) -> PartPose:
        """``GripperSim.place_part``, then cache the open jaws' width and the part pose."""
        placed = self.sim.place_part(outline, pose, bulges)
        self._width, self._frame = self.sim.jaws.width(), self._jaw_frame()
        self._pose = placed
        return placed

    def part_pose(self) -> PartPose:
        """The part's current pose (cached for the observer too)."""
        self._pose, self._frame = self.sim.part_pose(), self._jaw_frame()
        return self._pose

    def drive(self, run: SimRun, on_rest: Callable[[RestEvent], None] | None = None,
              feedback: Callable[[SimState], None] | None = None,
              cancel: Callable[[], bool] | None = None):
        """Run ``run`` to its end, paced, caching what the observer reads; its result.

        At the end of every squeeze its reading is held for the next ``sample`` and
        ``on_rest(event)`` called; ``feedback(state)`` is called at most once per
        ``feedback_period`` and ``cancel()`` (True to stop) every ``CACHE_STEPS`` steps.
        Raises ``Stopped`` on cancel, ``stop()`` or ``alive()`` False, also when a callback
        fails because the gripper is stopping (publishing fails once the middleware is down).
        """
        steps, next_feedback = 0, self._clock()
        feedback, on_rest = self._observer(feedback), self._observer(on_rest)

        def on_step(state: SimState) -> None:
            nonlocal steps, next_feedback
            self._width, steps = state.jaw_width, steps + 1
            if steps % CACHE_STEPS:
                return
            self._pose, self._frame = self.sim.part_pose(), self._jaw_frame()
            self.check()
            if cancel is not None and cancel():
                raise Stopped()
            now = self._clock()
            if feedback is not None and now >= next_feedback:
                feedback(state)
                next_feedback = now + self.feedback_period

        def at_rest(event: RestEvent) -> None:
            with self._cache:
                self._held = event.jaw_width
            if on_rest is not None:
                on_rest(event)

        return run.run(on_step, at_rest, self.pacer.pace)

    def _observer(self, callback: Callable | None) -> Callable | None:
        """``callback`` that raises ``Stopped`` instead when the gripper is stopping."""
        if callback is None:
            return None

        def observe(item) -> None:
            self.check()
            try:
                callback(item)
            except Exception:   # noqa: B902 - the callback failed: stopping explains it
                self.check()
                raise

        return observe

    def open_jaws(self) -> None:
        """After a cancel: open the jaws (a release) so the part is free, unless stopping."""
        if not self.stopping.is_set():
            with contextlib.suppress(Stopped):
                self.drive(self.sim.start_release())
        self._width, self._frame = self.sim.jaws.width(), self._jaw_frame()

    def stopped(self) -> str:
        """After a job raised ``Stopped``: why, for its result; a cancel also opens the jaws."""
        if self.stopping.is_set():
            return SHUTTING_DOWN
        self.open_jaws()
        return 'canceled'

    def check(self) -> None:
        """Raise ``Stopped`` once the gripper is stopping (``stop()`` or ``alive()`` False)."""
        if not self._alive():
            self.stopping.set()
        if self.stopping.is_set():
            raise Stopped()

    def stop(self) -> None:
        """Stop any running job (it raises ``Stopped``) and every later one."""
        self.stopping.set()

    def _wait(self, seconds: float) -> None:
        """The pacer's sleep: refresh the cached pose, then wait unless stopping."""
        self._pose = self.sim.part_pose()
        if self.stopping.wait(seconds):
            raise Stopped()
