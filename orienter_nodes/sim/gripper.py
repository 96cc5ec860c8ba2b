"""Simulated instrumented parallel-jaw gripper: a top-down 2-D pymunk world.

The world holds the gripper (a frame at the gripper centre, rotated to the gripper angle beta,
with one ``JawPair``) and one rigid part on a table.  A squeeze closes the jaws with a limited
force until the jaws stop in force balance and the part is at rest; physics alone decides the
final pose (the assumptions of Rao 1993, Sec. 1.4 are the model the physics is checked against,
Fact 1 of Sec. 1.4.1 the outcome it should reproduce).  The jaw width is read from the jaw
bodies' positions, optionally with Gaussian sensor noise drawn from a generator seeded by the
config.

Stepping is the caller's business: ``start_squeeze``/``start_release``/``start_plan`` return
runs that advance one physics step per ``SimState`` they yield and yield a ``RestEvent`` when a
squeeze comes to rest, so a node can publish the jaw width while a squeeze runs, in real time
(``pacing.RealTimePacer``) or as fast as possible.  ``squeeze``, ``release`` and
``execute_plan`` run to the end.  ``start_two_axis``/``grasp_two_axis`` add a second jaw pair
for one two-axis grasp (Rao 1993, App. B).  A plan of push-grasps (Rao 1993, Sec. 3.4;
``start_plan(..., action='push_grasp')``) pushes the part with the lower jaw far enough to
bring a stable edge flush on it, then squeezes (``_push_grasp_steps``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Callable, Iterable, Iterator, NamedTuple, Sequence, Union

import numpy as np
import pymunk

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import check_angle, wrap
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.push_distance import hull_push_distance
from orienter_nodes.geometry.transforms import check_axis_angle, MIN_AXIS_SINE
from orienter_nodes.sim.config import GripperConfig
from orienter_nodes.sim.jaws import Drive, JawPair
from orienter_nodes.sim.part import (PartPose, build_part_body, check_angle, check_pose,
                                     exact_outline, part_outline, squeeze_force)


CENTRE_TOL = 1e-9
"""m: a carried jaw pair whose midpoint is this close to the gripper centre has arrived."""
WIDTH_SLACK = 1e-4
"""m: how far past the part's diameter a reading at rest may lie (contact overlap, solver
chatter); the sensor noise is allowed for on top (``NOISE_SIGMAS``)."""
NOISE_SIGMAS = 6.0
"""Sensor-noise standard deviations a possible reading may lie past the part's diameter."""


class SimState(NamedTuple):
    """What a running squeeze or release shows after one physics step."""

    time: float             # s, simulated time since the simulation was made
    phase: str              # 'close' or 'open'
    jaw_width: float        # m, sensor reading (with noise, if configured)
    step_index: int         # index of the plan step (0 for a single squeeze or release)


class RestEvent(NamedTuple):
    """A squeeze has ended: the jaws press the part at rest, its reading is taken.

    Yielded by a run after the last ``SimState`` of every squeeze (no physics step of its own):
    once per squeeze of a plan, three times per step with the modified grasp, and after each
    pair's squeeze of a two-axis grasp.  ``settled`` is False when ``max_squeeze_time`` ran out
    first.
    """

    time: float             # s, simulated time (that of the squeeze's last step)
    jaw_width: float        # m, the reading at rest (a squeeze's ``SqueezeResult.width``)
    step_index: int         # index of the plan step
    settled: bool


SimEvent = Union[SimState, RestEvent]
"""What a run yields: a state after each physics step, a rest event at the end of a squeeze."""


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

    @property
    def settled(self) -> bool:
        """True if every squeeze came to rest."""
        return all(s.settled for s in self.squeezes)

    def summary(self, max_squeeze_time: float) -> str:
        """One line for a person: squeezes, widths, final pose; first, which did not settle."""
        pose = self.final_pose
        text = (f'{len(self.squeezes)} squeeze(s) in {self.sim_time:.2f} s simulated; widths '
                + ', '.join(f'{w * 1000:.3f}' for w in self.widths)
                + f' mm; final pose ({pose.x:.4f}, {pose.y:.4f}) m, '
                f'{math.degrees(pose.psi):.2f} deg')
        unsettled = [i for i, s in enumerate(self.squeezes) if not s.settled]
        if unsettled:
            return (f'squeeze(s) {unsettled} did not come to rest within '
                    f'max_squeeze_time={max_squeeze_time:g} s; ' + text)
        return text


@dataclass(frozen=True)
class TwoAxisResult:
    """Outcome of one two-axis grasp (Rao 1993, App. B): pair 1 at beta, pair 2 at beta + alpha."""

    gripper_angle: float        # rad, beta of the first pair
    axis_angle: float           # rad, alpha: the second pair's angle relative to the first
    first_width: float          # m, reading of the first pair at the end (with sensor noise)
    second_width: float         # m, reading of the second pair at the end (with sensor noise)
    first_true_width: float     # m, from the jaw bodies' positions
    second_true_width: float    # m
    pose: PartPose              # final part pose, world frame
    sim_time: float             # s, simulated duration of the grasp
    steps: int
    settled: bool               # False if a stage ran out of max_squeeze_time

    def summary(self, max_squeeze_time: float) -> str:
        """One line for a person: angles, widths, final pose; first, whether a stage hung."""
        pose = self.pose
        text = (f'two-axis grasp at {math.degrees(self.gripper_angle):.2f} deg / '
                f'{math.degrees(self.axis_angle):.2f} deg in {self.sim_time:.2f} s simulated: '
                f'widths {self.first_width * 1000:.3f} and {self.second_width * 1000:.3f} mm; '
                f'final pose ({pose.x:.4f}, {pose.y:.4f}) m, {math.degrees(pose.psi):.2f} deg')
        if self.settled:
            return text
        return (f'a stage did not come to rest within max_squeeze_time={max_squeeze_time:g} s; '
                + text)


class SimRun:
    """A squeeze, release or plan being simulated: iterate it to step, then read ``result``.

    Iterating yields ``SimEvent``s: a ``SimState`` after every physics step and a ``RestEvent``
    at the end of every squeeze.
    """

    def __init__(self, steps: Iterator[SimEvent]) -> None:
        self._steps = steps
        self.result = None

    def __iter__(self) -> Iterator[SimEvent]:
        self.result = yield from self._steps
        return self.result

    def run(self, on_step: Callable[[SimState], None] | None = None,
            on_rest: Callable[[RestEvent], None] | None = None,
            pace: Callable[[Iterable[SimEvent]], Iterable[SimEvent]] | None = None):
        """Step to the end and return the result.

        ``on_step`` is called after every physics step, ``on_rest`` at the end of every squeeze;
        ``pace`` (e.g. ``RealTimePacer.pace``) may hold the events back to the wall clock.
        """
        for event in self if pace is None else pace(self):
            if isinstance(event, RestEvent):
                if on_rest is not None:
                    on_rest(event)
            elif on_step is not None:
                on_step(event)
        return self.result


MAX_PLAN_LENGTH = 1000
"""Default bound on the gripper angles of one plan (``check_plan``)."""
SQUEEZE, PUSH_GRASP = 'squeeze', 'push_grasp'
"""Action kinds of a plan step (the planner's and ExecutePlan's names): a squeeze, or Rao's
push-grasp (Rao 1993, Sec. 3.4)."""


class GripperSim:
    """Top-down pymunk world with a parallel-jaw gripper and one part.

    Changing the gripper angle is a free-space move of the open gripper (the arm turns it about
    its centre): the jaws are put at the new angle only while open and clear of the part's
    circle about the centre, so the move cannot touch the part.  The two-axis grasp
    (``start_two_axis``) puts a second ``JawPair`` at ``axis_angle`` into the world, closes it
    after the first with the same rest logic (``_press_until_rest``) and takes it out again
    when the jaws open, so single-axis squeezes never pay for it.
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
        self.home = tuple(float(c) for c in centre)
        """The gripper centre (m, world) where every part is placed; a push-grasp moves the
        gripper over the part, ``place_part`` brings it back."""
        self.frame.position = self.home
        self.space.add(self.frame)
        self.jaws = JawPair(self.space, self.frame, cfg)
        self.second: JawPair | None = None      # second pair, in the space only while in use
        self._rng = np.random.default_rng(int(cfg.seed))
        self._part: pymunk.Body | None = None
        self._part_shape: pymunk.Poly | None = None
        self._part_size = 0.0                   # m, diameter of the part's hull
        self._outline: GPPart | None = None     # the part as placed (arcs exact)
        self._push_bound: float | None = None   # m, own_push_distance once computed
        self._closed = False
        self.time = 0.0
        self.steps = 0

    # Part ---------------------------------------------------------------------------------

    def place_part(self, outline, pose: Sequence[float], bulges=None) -> PartPose:
        """Put a part (outline in its own frame, metres) at ``pose`` (x, y, psi) between the jaws.

        The pose is the part frame's: its origin goes to (x, y) and the outline is turned by psi
        about it, so a part-frame point v lies at R(psi) v + (x, y); ``part_pose`` reads that
        pose back.  The jaws open far enough to clear the part and squeeze it with
        ``part.squeeze_force``.  Raises InputError for a degenerate or out-of-bounds outline, a
        non-finite pose, or a part (as placed) out of the jaws' reach; the new part is built and
        checked before it replaces the old one, so a refused part leaves the simulation as it was.
        ``bulges`` (one per outline point, DXF convention) make edges circular arcs.
        """
        points, hull, size = part_outline(outline, self.config, bulges)
        pose = check_pose(pose)
        body, shape, mass = build_part_body(points, hull, size, pose, self.config)
        moved, self.frame.position = self.frame.position, self.home
        try:
            self._check_reach(self._clearance_half_gap(body, shape))
        except InputError:
            self.frame.position = moved
            raise
        if self._part is not None:
            self.space.remove(self._part, self._part_shape)
        self._part, self._part_shape, self._part_size = body, shape, size
        self._outline = exact_outline(outline, hull, bulges)
        self._push_bound = None
        self.space.add(body, shape)
        self.jaws.set_force(squeeze_force(mass, self.config))
        self._open_gripper_at(self.frame.angle)
        return self.part_pose()

    def part_pose(self) -> PartPose:
        """Ground-truth part pose: the part-frame origin (x, y) and psi in [0, 2 pi)."""
        body = self._require_part()
        return PartPose(float(body.position.x), float(body.position.y),
                        float(wrap(body.angle)))

    def jaw_width(self) -> float:
        """Jaw-width sensor reading, m: the jaw bodies' separation plus sensor noise."""
        return self._read(self.jaws.width())

    def width_fault(self, widths: Iterable[float]) -> str:
        """'' if every reading (m) is one a squeeze of the placed part can end with, else why not.

        Jaws at rest on the part are apart by its width across them, more than 0 and at most
        its diameter (Rao 1993, Sec. 1.4.1), within ``WIDTH_SLACK`` and ``NOISE_SIGMAS`` sensor
        noise, and never farther than the jaws open (jaw_length - 2 open_margin).  A reading
        outside means the simulation failed, so no answer may report it as a success.
        """
        cfg = self.config
        opening = cfg.jaw_length - 2 * cfg.open_margin
        most = min(opening, self._part_size + WIDTH_SLACK + NOISE_SIGMAS * cfg.sensor_noise)
        for i, width in enumerate(widths):
            if not (math.isfinite(width) and 0.0 < width <= most):
                value = f'{width * 1000:.4g} mm' if math.isfinite(width) else 'not finite'
                return (f'reading {i} of the jaw width, {value}, is impossible for this part '
                        f'(it must lie in (0, {most * 1000:.4g}] mm: the part\'s '
                        f'diameter {self._part_size * 1000:.4g} mm, at most the jaws\' opening '
                        f'{opening * 1000:.4g} mm); the simulation failed')
        return ''

    def _actual_angle(self, beta: float) -> float:
        """Where the jaws really turn for a commanded angle ``beta``: off by a seeded error
        uniform in +-``angle_error`` (the gripper's real angle error) when configured."""
        if self.config.angle_error > 0:
            beta += float(self._rng.uniform(-self.config.angle_error, self.config.angle_error))
        return beta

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
        """Squeeze at ``gripper_angle`` until the jaws and the part are at rest.

        With ``modified_grasp_delta`` > 0 this is Rao's modified grasp (Rao 1993, App. A.1): three
        squeezes, at beta, beta - delta and beta (see ``_squeeze_steps``).
        """
        return self.start_squeeze(gripper_angle).run(on_step)

    def start_release(self, step_index: int = 0) -> SimRun:
        """Return the run that opens the jaws until they clear the part (not stepped)."""
        self._require_part()
        return SimRun(self._release_steps(step_index))

    def release(self, on_step: Callable[[SimState], None] | None = None) -> ReleaseResult:
        """Open the jaws until they clear the part's circle about the gripper centre."""
        return self.start_release().run(on_step)

    def start_plan(self, gripper_angles: Sequence[float], max_length: int = MAX_PLAN_LENGTH,
                   action: str = SQUEEZE, push_distance: float = 0.0) -> SimRun:
        """Validate a plan (its ``action`` kind, then ``check_plan``) and return the run that
        squeezes (or push-grasps) and releases at each angle.  ``push_distance`` (m): how far
        each push-grasp pushes the part once the jaw touches it; 0 = the part's own bound
        (``own_push_distance``)."""
        check_action(action)
        angles = check_plan(gripper_angles, max_length)
        self._require_part()
        distance = self._checked_push_distance(push_distance) if action == PUSH_GRASP else 0.0
        return SimRun(self._plan_steps(angles, action, distance))

    def execute_plan(self, gripper_angles: Sequence[float],
                     on_step: Callable[[SimState], None] | None = None,
                     max_length: int = MAX_PLAN_LENGTH, action: str = SQUEEZE,
                     push_distance: float = 0.0) -> PlanExecution:
        """Squeeze (or push-grasp) and release at each gripper angle in order; return widths and
        final pose."""
        return self.start_plan(gripper_angles, max_length, action, push_distance).run(on_step)

    def own_push_distance(self) -> float:
        """The push distance (m) that brings the placed part within ``geometry.push_distance``'s
        alignment of a stable edge from any start clear of the radius function's maxima (Rao
        1993, Sec. 3.4, after Peshkin 1986), from the exact outline (arcs, not their chords)."""
        self._require_part()
        if self._push_bound is None:
            self._push_bound = hull_push_distance(gp_convex_hull(self._outline),
                                                  tuple(self._part.center_of_gravity))
        return self._push_bound

    def _checked_push_distance(self, distance: float) -> float:
        """``distance`` (0: ``own_push_distance``) if finite, >= 0 and within the table."""
        try:
            distance = float(distance)
        except (TypeError, ValueError):
            raise InputError(f'push_distance is a distance in metres, got {distance!r}') from None
        if not math.isfinite(distance) or distance < 0.0:
            raise InputError(f'push_distance must be finite and >= 0 m (0: the gripper\'s own '
                             f'bound for the part), got {distance!r}')
        what = 'push_distance'
        if distance == 0.0:
            distance, what = self.own_push_distance(), "the part's push-distance bound"
        if distance > self.config.max_push_distance:
            raise InputError(f'{what} of {distance:.4g} m is beyond the table: a push may carry '
                             f'the part at most {self.config.max_push_distance:g} m (parameter '
                             'max_push_distance)')
        return distance

    def start_two_axis(self, gripper_angle: float, axis_angle: float | None = None) -> SimRun:
        """Return the run of one two-axis grasp (Rao 1993, App. B); ``axis_angle`` defaults to the
        configured ``second_axis_angle``.

        1. The first pair, at ``gripper_angle``, squeezes as a floating pair (the pure squeeze
           of ``_squeeze_steps``): the part turns to a stable orientation, as Fact 1 says.
        2. The pair is braked (its separation locked, ``JawPair.lock``) and its carriage
           carries it, part clamped, until the jaws are centred on the gripper centre; it then
           holds the part there.
        3. The second pair, at ``gripper_angle + axis_angle``, squeezes the part (floating, as
           in 1) where the first pair holds it, is braked, and its carriage carries it, the
           part sliding along the frictionless first jaws, until the part's extent across the
           second pair is centred too.
        App. B's pairs close symmetrically toward the centre; here each pair squeezes first and
        centres after, which reaches the same centred extents without a one-jaw push that could
        turn the part.  The final pose is then what ``planning.two_axis.grasp_two_axis``
        predicts (the first pair holds, the second centres): orientation
        beta + Gamma(psi - beta), extents across both pairs centred on the gripper centre.
        """
        beta = check_angle(gripper_angle, 'the gripper angle')
        alpha = self.config.second_axis_angle if axis_angle is None else check_angle(
            axis_angle, 'the axis angle')
        check_axis_angle(alpha, f'; |sin(axis_angle)| must be at least {MIN_AXIS_SINE}')
        self._require_part()
        return SimRun(self._two_axis_steps(beta, alpha))

    def grasp_two_axis(self, gripper_angle: float, axis_angle: float | None = None,
                       on_step: Callable[[SimState], None] | None = None) -> TwoAxisResult:
        """One two-axis grasp to the end (see ``start_two_axis``)."""
        return self.start_two_axis(gripper_angle, axis_angle).run(on_step)

    # Internals ----------------------------------------------------------------------------

    def _two_axis_steps(self, beta: float, alpha: float) -> Iterator[SimEvent]:
        t0, n0 = self.time, self.steps
        beta = self._actual_angle(beta)
        first = yield from self._squeeze_steps(beta, 0)
        jaws = self.jaws
        jaws.lock()
        self.space.iterations = int(self.config.two_axis_iterations)
        centred = yield from self._carry_steps(jaws, 0)
        second = self._attach_second(alpha)
        second.command(Drive.CLOSE)
        closed, reading = yield from self._press_until_rest(second, 1)
        yield RestEvent(self.time, reading, 1, closed)
        second.lock()
        closed &= yield from self._carry_steps(second, 1)
        return TwoAxisResult(
            gripper_angle=beta, axis_angle=alpha, first_width=self.jaw_width(),
            second_width=self._read(second.width()), first_true_width=jaws.width(),
            second_true_width=second.width(), pose=self.part_pose(),
            sim_time=self.time - t0, steps=self.steps - n0,
            settled=first.settled and centred and closed)

    def _carry_steps(self, pair: JawPair, step_index: int) -> Iterator[SimState]:
        """Carry the braked ``pair`` (and the part) onto the gripper centre; True if it got there.

        Ends one rest window after the pair arrived, so that the part settles against the
        jaws; bounded by ``max_squeeze_time``.
        """
        cfg = self.config
        arrived_at = None
        for n in range(int(math.ceil(cfg.max_squeeze_time / cfg.time_step))):
            left = pair.carry(cfg.centring_speed)
            self._step()
            yield SimState(self.time, 'centre', self._read(self.jaws.width()), step_index)
            if arrived_at is None and left <= CENTRE_TOL:
                arrived_at = n
            if arrived_at is not None and n - arrived_at >= cfg.rest_steps:
                pair.carry(0.0)
                return True
        pair.carry(0.0)
        return False

    def _attach_second(self, alpha: float) -> JawPair:
        """Put the open second pair at ``alpha`` into the world, clear of the part."""
        half_gap = self._clearance_half_gap()
        if self.second is None:
            self.second = JawPair(self.space, self.frame, self.config, alpha)
        elif self.second.low.space is None:
            self.space.add(*self.second.items())
        self.second.set_force(self.jaws.force)
        self.second.set_axis_offset(alpha, half_gap)
        return self.second

    def _float_pairs(self) -> None:
        """Back to the single-axis gripper: the first pair floats, the usual solver effort."""
        self.jaws.float_free()
        self.space.iterations = int(self.config.solver_iterations)

    def _detach_second(self) -> None:
        """Take the (open or idle) second pair out of the world."""
        pair = self.second
        if pair is not None and pair.low.space is not None:
            pair.float_free()
            self.space.remove(*pair.items())

    def _open_second_steps(self, step_index: int) -> Iterator[SimState]:
        """Open the second pair (floating) until it clears the part's circle; then remove it."""
        pair = self.second
        if pair is None or pair.low.space is None:
            return
        cfg = self.config
        target = 2 * self._clearance_half_gap()
        pair.float_free()
        pair.command(Drive.OPEN, target + 2 * cfg.open_margin)
        for _ in range(int(math.ceil(cfg.max_release_time / cfg.time_step))):
            self._step()
            yield SimState(self.time, 'open', self.jaw_width(), step_index)
            if pair.width() >= target:
                break
        self._detach_second()


    def _require_part(self) -> pymunk.Body:
        if self._part is None:
            raise InputError('no part in the gripper: place a part first')
        return self._part

    def _clearance_half_gap(self, body: pymunk.Body | None = None,
                            shape: pymunk.Poly | None = None) -> float:
        """Half-gap at which open jaws clear the circle about the gripper centre of the placed
        part (or of ``body`` with ``shape``, not yet in the world)."""
        if body is None:
            body, shape = self._part, self._part_shape
        centre = self.frame.position
        offsets = [body.local_to_world(v) - centre for v in shape.get_vertices()]
        # Vec2d.length squares with **, which raises OverflowError for a part 1e300 m away;
        # x * x is the same product and overflows to inf instead: then hypot says how far.
        radius = max(math.sqrt(d.x * d.x + d.y * d.y) for d in offsets)
        if math.isinf(radius):
            radius = max(math.hypot(d.x, d.y) for d in offsets)
        return radius + self.config.open_margin

    def _check_reach(self, half_gap: float) -> None:
        """Raise InputError if jaws open to ``half_gap`` would reach past their length."""
        reach = self.config.jaw_length / 2 - self.config.open_margin
        if not half_gap <= reach:
            far = f'{half_gap:.4g} m' if math.isfinite(half_gap) else 'beyond 1e+308 m'
            raise InputError(f'the part reaches {far} from the gripper centre; the jaws reach '
                             f'{reach:.4g} m (parameter jaw_length): place it nearer')

    def _open_gripper_at(self, beta: float) -> None:
        """Move the open gripper to angle beta, jaws at the part's clearance (free-space move)."""
        half_gap = self._clearance_half_gap()
        self._check_reach(half_gap)
        self._detach_second()
        self._float_pairs()
        self.frame.angle = beta
        self.jaws.place(half_gap)
        self._closed = False

    def _step(self) -> None:
        self.space.step(self.config.time_step)
        self.time += self.config.time_step
        self.steps += 1

    def _squeeze_steps(self, beta: float, step_index: int) -> Iterator[SimEvent]:
        """One squeeze at beta: a single one, or Rao's modified grasp (Rao 1993, App. A.1).

        With ``modified_grasp_delta`` = delta > 0 the squeeze at beta becomes three squeezes,
        at beta, beta - delta and beta again (App. A.1: grasp at alpha, turn by -delta and
        grasp, turn by +delta and grasp); between them the jaws open and the gripper turns as
        for any squeeze (``_single_squeeze_steps``).  Why: at a unilaterally unstable
        orientation (Rao 1993, Sec. 1.4.4: an edge flush, the opposite contact exactly over one
        of its ends) d' is 0 on one side, so the squeeze torque vanishes there and frictionless
        physics may leave the part at rest, although it is no equilibrium (Lemma 1) and Gamma
        sends it on.  Of the two later squeezes one sees the part delta off that point on its sloped
        side, so it moves on to Gamma's stable orientation (a real cell's vibration does the
        same).  A part at a stable orientation s is not moved by them as long as delta is
        below its distance to the nearest unstable equilibrium (App. A.1's delta' = min
        |stable - unstable|); a larger delta would tip it over into the next step, so delta
        must stay below the smallest such separation of the parts in use.  The last squeeze is
        at beta again, so the final pose keeps the single squeeze's convention (psi = beta +
        Gamma(psi0 - beta)) and the measured width is the last squeeze's.  The result covers
        the three squeezes and the releases between them (``sim_time``, ``steps``; ``settled``
        if all three settled).
        """
        delta = self.config.modified_grasp_delta
        if delta == 0:
            return (yield from self._single_squeeze_steps(beta, step_index))
        t0, n0 = self.time, self.steps
        settled = True
        for angle in (beta, beta - delta):
            settled &= (yield from self._single_squeeze_steps(angle, step_index)).settled
        last = yield from self._single_squeeze_steps(beta, step_index)
        return replace(last, sim_time=self.time - t0, steps=self.steps - n0,
                       settled=settled and last.settled)

    def _single_squeeze_steps(self, beta: float, step_index: int) -> Iterator[SimEvent]:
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
        t0, n0 = self.time, self.steps
        jaws = self.jaws
        jaws.command(Drive.CLOSE)
        settled, _ = yield from self._press_until_rest(jaws, step_index)
        self._closed = True
        result = SqueezeResult(gripper_angle=beta, width=self.jaw_width(),
                               true_width=jaws.width(), pose=self.part_pose(),
                               sim_time=self.time - t0, steps=self.steps - n0, settled=settled)
        yield RestEvent(self.time, result.width, step_index, settled)
        return result

    def _push_grasp_steps(self, beta: float, step_index: int,
                          distance: float) -> Iterator[SimEvent]:
        """One push-grasp at beta (Rao 1993, Sec. 3.4): push, then squeeze.

        The open gripper first moves over the part (its centre onto the part's centre of mass, a
        free-space move of the arm), so repeated pushes never carry the part out of reach.  The
        pair is braked and the gripper moves along its +y axis at ``push_speed``: the lower jaw
        reaches the part and pushes it ``distance`` further; the part turns (frictionless jaw,
        quasi-static table) towards a stable orientation of the push, where its centre of mass
        lies on the normal at the contact, a minimum of the radius function (Fact 2), which
        ``distance`` is long enough to reach (``own_push_distance``).  The jaws at that
        separation never touch the part from above: each is a clearance radius from the centre
        of mass.  Then the gripper stops, the pair floats and closes as in a squeeze (Fact 3),
        so the part ends at beta + (Gamma o p)(psi - beta).
        """
        if self._closed:
            yield from self._release_steps(step_index)
        body = self._require_part()
        self.frame.position = body.local_to_world(body.center_of_gravity)
        self._open_gripper_at(beta)
        t0, n0 = self.time, self.steps
        jaws = self.jaws
        jaws.lock()
        speed = self.config.push_speed
        jaws.push(speed)
        axis = jaws.axis()
        self.frame.velocity = (axis.x * speed, axis.y * speed)
        pushed = yield from self._push_steps(jaws, step_index, distance)
        self.frame.velocity = (0.0, 0.0)
        jaws.push(0.0)
        jaws.float_free()
        jaws.command(Drive.CLOSE)
        settled, _ = yield from self._press_until_rest(jaws, step_index)
        self._closed = True
        result = SqueezeResult(gripper_angle=beta, width=self.jaw_width(),
                               true_width=jaws.width(), pose=self.part_pose(),
                               sim_time=self.time - t0, steps=self.steps - n0,
                               settled=settled and pushed)
        yield RestEvent(self.time, result.width, step_index, result.settled)
        return result

    def _push_steps(self, pair: JawPair, step_index: int, distance: float
                    ) -> Iterator[SimState]:
        """Step the pushing ``pair`` until its lower jaw touches the part (within the open gap,
        at most twice the clearance half-gap of travel), then ``distance`` further; True if it
        touched."""
        cfg = self.config
        travel = cfg.push_speed * cfg.time_step
        approach = int(math.ceil(2 * self._clearance_half_gap() / travel))
        for _ in range(approach):
            self._step()
            yield SimState(self.time, 'push', self.jaw_width(), step_index)
            if pair.touches(self._part):
                break
        else:
            return False
        for _ in range(int(math.ceil(distance / travel))):
            self._step()
            yield SimState(self.time, 'push', self.jaw_width(), step_index)
        return True

    def _press_until_rest(self, pair: JawPair, step_index: int) -> Iterator[SimState]:
        """Step until ``pair`` presses the part at rest (see ``_single_squeeze_steps``).

        The states (phase 'close') carry the reading of the primary pair (the instrumented
        one).  ``max_squeeze_time`` bounds it.  Returns (settled, the last state's reading).
        """
        cfg = self.config
        max_steps = int(math.ceil(cfg.max_squeeze_time / cfg.time_step))
        window = cfg.rest_steps
        body = self._part
        previous = None
        sa = sw = 0.0
        reading = math.nan
        for n in range(1, max_steps + 1):
            self._step()
            width = pair.width()
            sa += body.angle
            sw += width
            reading = self._read(width if pair is self.jaws else self.jaws.width())
            yield SimState(self.time, 'close', reading, step_index)
            if n % window:
                continue
            position = body.position
            current = (position.x, position.y, sa / window, sw / window, pair.presses(body))
            sa = sw = 0.0
            if previous is not None and self._came_to_rest(previous, current):
                return True, reading
            previous = current
        return False, reading

    def _came_to_rest(self, before: tuple, after: tuple) -> bool:
        """Rest test between two consecutive window means (see ``_single_squeeze_steps``)."""
        cfg = self.config
        moved = math.hypot(after[0] - before[0], after[1] - before[1])
        return (before[4] and after[4]
                and moved < cfg.rest_distance
                and abs(after[2] - before[2]) < cfg.rest_angle
                and abs(after[3] - before[3]) < cfg.rest_width)

    def _release_steps(self, step_index: int) -> Iterator[SimState]:
        """Open the jaws until the gap clears the part's circle, then let them stop.

        After a two-axis grasp the second pair opens first (and leaves the world), then the
        first pair, floating again.
        """
        cfg = self.config
        t0, n0 = self.time, self.steps
        yield from self._open_second_steps(step_index)
        self._float_pairs()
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

    def _plan_steps(self, angles: list[float], action: str = SQUEEZE,
                    push_distance: float = 0.0) -> Iterator[SimEvent]:
        t0, n0 = self.time, self.steps
        squeezes = []
        for index, beta in enumerate(angles):
            actual = self._actual_angle(beta)
            squeezes.append((yield from (self._push_grasp_steps(actual, index, push_distance)
                                         if action == PUSH_GRASP
                                         else self._squeeze_steps(actual, index))))
            yield from self._release_steps(index)
        return PlanExecution(squeezes=tuple(squeezes), final_pose=self.part_pose(),
                             sim_time=self.time - t0, steps=self.steps - n0)


def check_action(kind: str) -> None:
    """Raise InputError unless ``kind`` is an action the simulated gripper executes."""
    if kind not in (SQUEEZE, PUSH_GRASP):
        raise InputError(f"unknown action kind '{kind}'; the gripper knows '{SQUEEZE}' and "
                         f"'{PUSH_GRASP}'")


def check_plan(gripper_angles: Sequence[float],
               max_length: int = MAX_PLAN_LENGTH) -> list[float]:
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
