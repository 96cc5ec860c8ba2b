"""Simulated instrumented parallel-jaw gripper: a top-down 2-D pymunk world (issue 3).

The world holds the gripper (a frame at the gripper centre, rotated to the gripper angle beta,
with one ``JawPair``) and one rigid part on a table.  A squeeze closes the jaws with a limited
force until the jaws stop in force balance and the part is at rest; physics alone decides the
final pose (rao.md 1.1 assumptions 3-8 are the model the physics is checked against, Fact 1 of
rao.md 1.3 the outcome it should reproduce).  The jaw width is read from the jaw bodies'
positions, optionally with Gaussian sensor noise drawn from a generator seeded by the config.

Stepping is the caller's business: ``start_squeeze``/``start_release``/``start_plan`` return
runs that advance one physics step per iteration and yield a ``SimState``, so a node can publish
the jaw width while a squeeze runs, in real time or as fast as possible.  ``squeeze``,
``release`` and ``execute_plan`` run to the end.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Callable, Iterator, NamedTuple, Sequence

import numpy as np
import pymunk

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.sim.config import GripperConfig
from orienter_nodes.sim.jaws import Drive, JawPair
from orienter_nodes.sim.part import (PartPose, build_part_body, check_angle, check_pose,
                                     part_outline)


class SimState(NamedTuple):
    """What a running squeeze or release shows after one physics step."""

    time: float             # s, simulated time since the simulation was made
    phase: str              # 'close' or 'open'
    jaw_width: float        # m, sensor reading (with noise, if configured)
    step_index: int         # index of the plan step (0 for a single squeeze or release)


@dataclass(frozen=True)
class SqueezeResult:
    """Outcome of one squeeze at gripper angle ``gripper_angle``."""

    gripper_angle: float    # rad, beta
    width: float            # m, measured jaw width at rest (with sensor noise)
    true_width: float       # m, width from the jaw bodies' positions, without noise
    pose: PartPose          # final part pose, world frame
    sim_time: float         # s, simulated duration of the squeeze
    steps: int              # physics steps taken
    settled: bool           # False if max_squeeze_time ran out before rest

    @property
    def relative_orientation(self) -> float:
        """Final phi = psi - beta in [0, 2 pi) (the conventions' relative orientation)."""
        return float(wrap(self.pose.psi - self.gripper_angle))


@dataclass(frozen=True)
class ReleaseResult:
    """Outcome of opening the jaws."""

    width: float            # m, true jaw width when the release ended
    sim_time: float
    steps: int
    settled: bool           # False if max_release_time ran out


@dataclass(frozen=True)
class PlanExecution:
    """Outcome of executing a plan: one squeeze and one release per gripper angle."""

    squeezes: tuple[SqueezeResult, ...]
    final_pose: PartPose
    sim_time: float
    steps: int

    @property
    def widths(self) -> tuple[float, ...]:
        """Measured jaw width at the end of each squeeze, in execution order."""
        return tuple(s.width for s in self.squeezes)


class SimRun:
    """A squeeze, release or plan being simulated: iterate it to step, then read ``result``."""

    def __init__(self, steps: Iterator[SimState]) -> None:
        self._steps = steps
        self.result = None

    def __iter__(self) -> Iterator[SimState]:
        self.result = yield from self._steps
        return self.result

    def run(self, on_step: Callable[[SimState], None] | None = None):
        """Step to the end, calling ``on_step`` after every step; return the result."""
        for state in self:
            if on_step is not None:
                on_step(state)
        return self.result


class GripperSim:
    """Top-down pymunk world with a parallel-jaw gripper and one part (issue 3, Deliver 1).

    Changing the gripper angle is a free-space move of the open gripper (the arm turns it about
    its centre): the jaws are put at the new angle only while open and clear of the part's
    circle about the centre, so the move cannot touch the part.  A two-axis gripper adds a
    second ``JawPair(self.space, self.frame, config, axis_offset)`` and closes it after the
    first, with the same ``_squeeze_steps`` logic.
    """

    def __init__(self, config: GripperConfig | None = None,
                 centre: tuple[float, float] = (0.0, 0.0)) -> None:
        self.config = (config or GripperConfig()).validated()
        cfg = self.config
        self.space = pymunk.Space()
        self.space.iterations = int(cfg.solver_iterations)
        self.space.collision_slop = cfg.collision_slop
        self.space.collision_bias = math.exp(-1.0 / cfg.overlap_time)  # overlap left after 1 s
        self.space.solver_mode = pymunk.SolverMode.BASELINE             # pinned: determinism
        self.space.damping = math.exp(-1.0 / cfg.jaw_drag_time)  # jaws; the part has its own
        self.frame = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.frame.position = tuple(float(c) for c in centre)
        self.space.add(self.frame)
        self.jaws = JawPair(self.space, self.frame, cfg)
        self._rng = np.random.default_rng(int(cfg.seed))
        self._part: pymunk.Body | None = None
        self._part_shape: pymunk.Poly | None = None
        self._closed = False
        self.time = 0.0
        self.steps = 0

    # Part ---------------------------------------------------------------------------------

    def place_part(self, outline, pose: Sequence[float]) -> PartPose:
        """Put a part (outline in its own frame, metres) at ``pose`` (x, y, psi) between the jaws.

        The jaws open far enough to clear the part.  Raises InputError for a degenerate or
        out-of-bounds outline, a non-finite pose, or a part out of the jaws' reach.
        """
        points, hull = part_outline(outline, self.config)
        pose = check_pose(pose)
        if self._part is not None:
            self.space.remove(self._part, self._part_shape)
        body, shape = build_part_body(points, hull, pose, self.config)
        self._part, self._part_shape = body, shape
        self.space.add(body, shape)
        try:
            self._open_gripper_at(self.frame.angle)
        except InputError:
            self.space.remove(body, shape)
            self._part = self._part_shape = None
            raise
        return self.part_pose()

    def part_pose(self) -> PartPose:
        """Ground-truth part pose (x, y, psi in [0, 2 pi))."""
        body = self._require_part()
        return PartPose(float(body.position.x), float(body.position.y),
                        float(wrap(body.angle)))

    def jaw_width(self) -> float:
        """Jaw-width sensor reading, m: the jaw bodies' separation plus sensor noise."""
        return self._read(self.jaws.width())

    def _read(self, width: float) -> float:
        """The sensor's reading of a true width: plus seeded Gaussian noise if configured."""
        if self.config.sensor_noise > 0:
            width += float(self._rng.normal(0.0, self.config.sensor_noise))
        return width

    @property
    def gripper_angle(self) -> float:
        """Current gripper angle beta, rad."""
        return float(self.frame.angle)

    # Actions ------------------------------------------------------------------------------

    def start_squeeze(self, gripper_angle: float, step_index: int = 0) -> SimRun:
        """Return the squeeze run at ``gripper_angle`` (not stepped yet; rotates when started)."""
        beta = check_angle(gripper_angle, 'the gripper angle')
        self._require_part()
        return SimRun(self._squeeze_steps(beta, step_index))

    def squeeze(self, gripper_angle: float,
                on_step: Callable[[SimState], None] | None = None) -> SqueezeResult:
        """Squeeze at ``gripper_angle`` until the jaws and the part are at rest."""
        return self.start_squeeze(gripper_angle).run(on_step)

    def start_release(self, step_index: int = 0) -> SimRun:
        """Return the run that opens the jaws until they clear the part (not stepped)."""
        self._require_part()
        return SimRun(self._release_steps(step_index))

    def release(self, on_step: Callable[[SimState], None] | None = None) -> ReleaseResult:
        """Open the jaws until they clear the part's circle about the gripper centre."""
        return self.start_release().run(on_step)

    def start_plan(self, gripper_angles: Sequence[float]) -> SimRun:
        """Validate a plan and return the run that squeezes and releases at each angle."""
        angles = check_plan(gripper_angles)
        self._require_part()
        return SimRun(self._plan_steps(angles))

    def execute_plan(self, gripper_angles: Sequence[float],
                     on_step: Callable[[SimState], None] | None = None) -> PlanExecution:
        """Squeeze and release at each gripper angle in order; return widths and final pose."""
        return self.start_plan(gripper_angles).run(on_step)

    # Internals ----------------------------------------------------------------------------

    def _require_part(self) -> pymunk.Body:
        if self._part is None:
            raise InputError('no part in the gripper: place a part first')
        return self._part

    def _clearance_half_gap(self) -> float:
        """Half-gap at which open jaws clear the part's circle about the gripper centre."""
        shape = self._part_shape
        centre = self.frame.position
        body = self._part
        radius = max((body.local_to_world(v) - centre).length for v in shape.get_vertices())
        return radius + self.config.open_margin

    def _open_gripper_at(self, beta: float) -> None:
        """Move the open gripper to angle beta, jaws at the part's clearance (free-space move)."""
        half_gap = self._clearance_half_gap()
        reach = self.config.jaw_length / 2 - self.config.open_margin
        if half_gap > reach:
            raise InputError(f'the part reaches {half_gap:.4g} m from the gripper centre; the '
                             f'jaws reach {reach:.4g} m (parameter jaw_length): place it nearer')
        self.frame.angle = beta
        self.jaws.place(half_gap)
        self._closed = False

    def _step(self) -> None:
        self.space.step(self.config.time_step)
        self.time += self.config.time_step
        self.steps += 1

    def _squeeze_steps(self, beta: float, step_index: int) -> Iterator[SimState]:
        """Close until the jaws stop in force balance and the part is at rest.

        The servo commands gap 0 with at most ``squeeze_force``.  Rest (``GripperConfig``, rest
        detection): the window means of the part's angle and of the jaw width changed less than
        ``rest_angle`` / ``rest_width`` since the previous window, the part's position at the
        window ends less than ``rest_distance``, and both jaws pressed on the part at the end of
        both windows, so the closing force is balanced by the two contact reactions.  Means, not
        samples, so that zero-mean solver chatter (about 1e-3 rad at most) does not hide rest
        while a slow creep (a part leaving a near equilibrium) does not pass for it.
        ``max_squeeze_time`` ends an unsettled squeeze (``settled`` False).  Nothing but the
        physics moves the part.
        """
        if self._closed:
            yield from self._release_steps(step_index)
        self._open_gripper_at(beta)
        cfg = self.config
        t0, n0 = self.time, self.steps
        max_steps = int(math.ceil(cfg.max_squeeze_time / cfg.time_step))
        window = cfg.rest_steps
        body, jaws = self._part, self.jaws
        settled = False
        previous = None
        sa = sw = 0.0
        jaws.command(Drive.CLOSE)
        for n in range(1, max_steps + 1):
            self._step()
            width = jaws.width()
            sa += body.angle
            sw += width
            yield SimState(self.time, 'close', self._read(width), step_index)
            if n % window:
                continue
            position = body.position
            current = (position.x, position.y, sa / window, sw / window, jaws.presses(body))
            sa = sw = 0.0
            if previous is not None and self._came_to_rest(previous, current):
                settled = True
                break
            previous = current
        self._closed = True
        return SqueezeResult(gripper_angle=beta, width=self.jaw_width(),
                             true_width=jaws.width(), pose=self.part_pose(),
                             sim_time=self.time - t0, steps=self.steps - n0, settled=settled)

    def _came_to_rest(self, before: tuple, after: tuple) -> bool:
        """Rest test between two consecutive window means (see ``_squeeze_steps``)."""
        cfg = self.config
        moved = math.hypot(after[0] - before[0], after[1] - before[1])
        return (before[4] and after[4]
                and moved < cfg.rest_distance
                and abs(after[2] - before[2]) < cfg.rest_angle
                and abs(after[3] - before[3]) < cfg.rest_width)

    def _release_steps(self, step_index: int) -> Iterator[SimState]:
        """Open the jaws until the gap clears the part's circle, then let them stop."""
        cfg = self.config
        t0, n0 = self.time, self.steps
        target = 2 * self._clearance_half_gap()
        max_steps = int(math.ceil(cfg.max_release_time / cfg.time_step))
        stopped_rate = cfg.rest_width / cfg.rest_window
        settled = False
        opened = False
        # Command a little past the target: the servo then crosses it at full opening speed.
        self.jaws.command(Drive.OPEN, target + 2 * cfg.open_margin)
        for _ in range(max_steps):
            self._step()
            if not opened and self.jaws.width() >= target:
                opened = True
                self.jaws.command(Drive.HOLD)
            yield SimState(self.time, 'open', self.jaw_width(), step_index)
            if opened and abs(self.jaws.closing_rate()) < stopped_rate:
                settled = True
                break
        self._closed = False
        return ReleaseResult(width=self.jaws.width(), sim_time=self.time - t0,
                             steps=self.steps - n0, settled=settled)

    def _plan_steps(self, angles: list[float]) -> Iterator[SimState]:
        t0, n0 = self.time, self.steps
        squeezes = []
        for index, beta in enumerate(angles):
            squeezes.append((yield from self._squeeze_steps(beta, index)))
            yield from self._release_steps(index)
        return PlanExecution(squeezes=tuple(squeezes), final_pose=self.part_pose(),
                             sim_time=self.time - t0, steps=self.steps - n0)


def check_plan(gripper_angles: Sequence[float], max_length: int = 1000) -> list[float]:
    """Validate a plan: a non-empty sequence of at most ``max_length`` finite angles (rad)."""
    if isinstance(gripper_angles, (str, bytes)):
        raise InputError('a plan is a sequence of gripper angles in radians, not a string')
    try:
        angles = list(gripper_angles)
    except TypeError:
        raise InputError(f'a plan is a sequence of gripper angles in radians, '
                         f'got {gripper_angles!r}') from None
    if not angles:
        raise InputError('the plan is empty: it needs at least one gripper angle')
    if len(angles) > max_length:
        raise InputError(f'the plan has {len(angles)} steps; at most {max_length} are accepted')
    return [check_angle(a, f'gripper angle {i} of the plan') for i, a in enumerate(angles)]
