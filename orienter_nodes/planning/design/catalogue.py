"""The catalogue check: what the cell designer needs to know about every part before the feeder
is built, and about the catalogue as a whole.

Per part (``check_part``):

* the class of every orientation and the grasp quality of the stable ones (Rao 1993,
  Secs. 1.4.2-1.4.3, ``orientation_classes``);
* the shortest squeeze and push-grasp plans (Algorithm A, Sec. 3.1.1; Algorithm A' on Gamma and
  on Gamma o p, Secs. 3.2-3.4, ``part_plan.plan_part``) and the largest gripper-angle error each
  absorbs: the smallest step margin of Eq. 3.1 (the first squeeze acts on an unknown
  orientation, so a plan of one squeeze absorbs any error);
* the registration mark for a two-axis grasp (App. B, Sec. 3.6, Eqs. 3.2-3.3), its centre kept
  the printed mark's radius inside the outline, and the smallest distance between its images
  over the grasp's final poses.

For the catalogue (``check_catalogue``): one recognition plan over its polygons (Ch. 2,
``plan_recognition``) at the sensor tolerance, with its depth, the exact groups of parts with one
diameter function (Theorem 4: no plan of any length separates them), the groups no plan at this
tolerance separates and the pseudo-twins (Sec. 2.2.1, Lemma 6); and one verdict per part.

The parts are checked in worker processes (``concurrent.futures.ProcessPoolExecutor``), the
recognition plan in one of them while the others take the parts: the planners hold the
interpreter lock, so threads would not help (``bench/results/catalogue.md``).
"""

from __future__ import annotations

import math
import multiprocessing
import os
import signal
import threading
import time
from concurrent.futures import Executor, ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL, covering_length_tol
from orienter_nodes.planning.design.orientation_classes import (
    OrientationClass, grasp_qualities, orientation_classes, polygon_runs)
from orienter_nodes.planning.part_plan import PUSH_GRASP, SQUEEZE, plan_part
from orienter_nodes.planning.recognition import plan_recognition
from orienter_nodes.planning.recognition.budget import PlanningBudget
from orienter_nodes.planning.recognition.twins import CONSTANT_REASON
from orienter_nodes.planning.registration import place_registration_mark
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.planning.two_axis import two_axis_poses

MAX_PARTS = 10_000
"""Most parts one catalogue may hold (the size bound of every input)."""
MAX_OUTLINE_POINTS = 10_000
"""Most outline points of one part."""
CHUNK_PARTS = 16
"""Parts sent to a worker process at a time: large enough that pickling is small beside the
planning, small enough that both workers stay busy to the end."""


@dataclass(frozen=True)
class CataloguePart:
    """One part of a catalogue: its name, outline (m, part frame) and per-vertex bulges (DXF
    convention; all zero for a polygon)."""

    name: str
    points: np.ndarray
    bulges: tuple[float, ...] = ()

    @property
    def curved(self) -> bool:
        return any(b != 0.0 for b in self.bulges)


@dataclass(frozen=True)
class CheckSettings:
    """What the check assumes about the cell: tolerances (m, rad) and the two-axis grasp."""

    sensor_tolerance: float = 1e-4        # m: eps of the recognition plan (Sec. 2.2.3)
    angular_tolerance: float = 0.0        # rad: gripper-angle error every plan must absorb
    length_tol: float = DEFAULT_LENGTH_TOL
    symmetry_tol: float = 1e-5
    coordinate_rtol: float = 0.0          # FLOAT32_RTOL for outlines that came as float32
    min_width: float = 0.0
    sensor_accuracy: float = 0.0          # m: the camera's accuracy for the mark
    mark_radius: float = 0.002            # m: the printed mark, kept inside the part (camera.yaml)
    gripper_angle: float = 0.0            # rad: the two-axis grasp (App. B)
    axis_angle: float = math.pi / 2
    max_poses: int = 12                   # poses a mark is placed for: O(k^6) candidates, 0.1 s
                                          # at 12, 0.4 s at 14 (/plan_registration_mark: 16)
    recognition_budget: float = math.inf  # s

    def __post_init__(self):
        for name in ('sensor_tolerance', 'angular_tolerance', 'length_tol', 'symmetry_tol',
                     'coordinate_rtol', 'min_width', 'sensor_accuracy', 'mark_radius'):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise InputError(f'{name} must be a finite number >= 0; got {value!r}')


@dataclass(frozen=True)
class PlanSummary:
    """A sensorless plan's length and the largest gripper-angle error (rad) it absorbs
    (``math.inf``: any), or why there is none (``reason``)."""

    length: int = 0
    max_angle_error: float = 0.0
    reason: str = ''

    @property
    def found(self) -> bool:
        return not self.reason


@dataclass(frozen=True)
class MarkSummary:
    """The registration mark (m, part frame) and its images' smallest separation (m) over the
    final poses of the two-axis grasp; ``separation`` 0 with a ``reason`` when there is none."""

    position: tuple[float, float] = (0.0, 0.0)
    separation: float = 0.0
    poses: int = 0
    admissible: bool = False
    reason: str = ''


@dataclass(frozen=True)
class PartCheck:
    """Everything the catalogue check found about one part."""

    name: str
    curved: bool
    period: float                         # rad: of the squeeze function (0: constant width)
    stable_orientations: int              # per period
    classes: dict[str, int]               # point orientations of each class over [0, pi)
    grasp_quality: float                  # rad: the best stable orientation's quality
    squeeze: PlanSummary
    push_grasp: PlanSummary
    mark: MarkSummary
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class Verdict:
    """Can the cell feed the part: oriented by a plan and told apart by the jaw-width sensor
    (or alone in the catalogue); ``reason`` says why not, or names the limiting number."""

    part: str
    feedable: bool
    reason: str


@dataclass
class CatalogueCheck:
    """The catalogue check's answer (``check_catalogue``)."""

    parts: list[PartCheck]
    verdicts: list[Verdict]
    twins: list[tuple[str, ...]]          # Theorem 4: one diameter function, exact
    unseparated: list[tuple[tuple[str, ...], str]]  # other groups no plan separates, and why
    pseudo_twins: list[tuple[str, str]]
    recognition_depth: int
    recognition_note: str
    settings: CheckSettings
    seconds: float = 0.0
    outlines: dict[str, np.ndarray] = field(default_factory=dict)


# ------------------------------------------------------------------- one part
def _length_tol(part: CataloguePart, settings: CheckSettings) -> float:
    if settings.coordinate_rtol <= 0.0:
        return settings.length_tol
    return covering_length_tol(settings.length_tol, float(np.abs(part.points).max()),
                               settings.coordinate_rtol)


def plan_summary(part: CataloguePart, action: str, settings: CheckSettings) -> PlanSummary:
    """The shortest ``action`` plan of ``part`` at the settings' angular tolerance, or the
    planner's reason why there is none."""
    try:
        plan, _ = plan_part(part.points[:, 0], part.points[:, 1], part.bulges, action=action,
                            angle_tolerance=settings.angular_tolerance,
                            symmetry_tol=settings.symmetry_tol, length_tol=settings.length_tol,
                            coordinate_rtol=settings.coordinate_rtol,
                            max_points=MAX_OUTLINE_POINTS, min_width=settings.min_width)
    except InputError as exc:
        return PlanSummary(reason=str(exc))
    return PlanSummary(plan.length, float(min(plan.margins, default=math.inf)))


def mark_summary(part: CataloguePart, settings: CheckSettings) -> MarkSummary:
    """The registration mark for the settings' two-axis grasp (polygons; Sec. 3.6)."""
    if part.curved:
        return MarkSummary(reason='the mark placement is exact for polygons only; this part '
                                  'has arcs')
    try:
        grasp = two_axis_poses(part.points, settings.gripper_angle, settings.axis_angle,
                               length_tol=settings.length_tol,
                               coordinate_rtol=settings.coordinate_rtol)
        poses = grasp.pose_array()
        if len(poses) < 2:
            return MarkSummary(poses=len(poses),
                               reason='the grasp leaves a single pose: no mark is needed')
        if len(poses) > settings.max_poses:
            return MarkSummary(poses=len(poses), reason=f'the grasp leaves {len(poses)} poses; '
                               f'marks are placed for at most {settings.max_poses}')
        placed = place_registration_mark(part.points, poses,
                                         sensor_accuracy=settings.sensor_accuracy,
                                         max_poses=settings.max_poses,
                                         inset=settings.mark_radius,
                                         min_width=settings.min_width)
    except InputError as exc:
        return MarkSummary(reason=str(exc))
    return MarkSummary((float(placed.point[0]), float(placed.point[1])),
                       float(placed.min_separation), len(poses), bool(placed.admissible))


def _runs_and_period(part: CataloguePart, settings: CheckSettings):
    """(monotone runs of d over [0, pi), the squeeze function's period)."""
    length_tol = _length_tol(part, settings)
    if not part.curved:
        hull = convex_hull(part.points, max_points=MAX_OUTLINE_POINTS)
        squeeze = SqueezeFunction(hull, symmetry_tol=settings.symmetry_tol,
                                  length_tol=length_tol)
        return polygon_runs(DiameterFunction(hull, length_tol=length_tol)), squeeze.period
    shape = GPPart.from_bulges(part.points, part.bulges, max_features=MAX_OUTLINE_POINTS)
    fn, diameter = squeeze_function(shape, length_tol, settings.symmetry_tol)
    return diameter.monotone_runs(), (fn.period if fn.has_steps else 0.0)


def check_part(part: CataloguePart, settings: CheckSettings = CheckSettings()) -> PartCheck:
    """The per-part check (module docstring); never raises for a part the planners refuse:
    what could not be found is said in the summaries' reasons and the ``notes``."""
    notes = []
    classes: dict[str, int] = {}
    stable, quality, period = 0, 0.0, 0.0
    try:
        runs, period = _runs_and_period(part, settings)
        regions = orientation_classes(runs) if runs else []
        for r in regions:
            if r.is_point:
                classes[r.kind.value] = classes.get(r.kind.value, 0) + 1
        qualities = grasp_qualities(runs)
        quality = max((q.quality for q in qualities), default=0.0)
        in_half_turn = classes.get(OrientationClass.STABLE.value, 0)
        stable = int(round(in_half_turn * period / math.pi)) if period > 0 else 0
    except InputError as exc:
        notes.append(f'classes: {exc}')
    return PartCheck(part.name, part.curved, float(period), stable, classes, float(quality),
                     plan_summary(part, SQUEEZE, settings),
                     plan_summary(part, PUSH_GRASP, settings),
                     mark_summary(part, settings), tuple(notes))


def check_parts(parts: Sequence[CataloguePart], settings: CheckSettings) -> list[PartCheck]:
    """``check_part`` for each part, in order (one worker's chunk)."""
    return [check_part(p, settings) for p in parts]


# ------------------------------------------------------------------- the catalogue
@dataclass(frozen=True)
class RecognitionSummary:
    """What the recognition plan says about the catalogue's polygons."""

    depth: int
    twins: list[tuple[str, ...]]
    unseparated: list[tuple[tuple[str, ...], str]]
    pseudo_twins: list[tuple[str, str]]
    note: str
    failure: str = ''                     # why there is no plan (a budget, a refused part)


def recognition_summary(parts: Sequence[CataloguePart], settings: CheckSettings
                        ) -> RecognitionSummary:
    """One recognition plan over the catalogue's polygons (Rao 1993, Ch. 2) at the sensor
    tolerance: its depth, the exact Theorem 4 groups, the other groups no plan at this
    tolerance separates, and the pseudo-twins.  Parts with arcs are left out (the planner takes
    polygons), and said so in ``note``."""
    polygons = [p for p in parts if not p.curved]
    left_out = [p.name for p in parts if p.curved]
    note = (f"left out of the recognition plan (arcs): {', '.join(left_out)}. "
            if left_out else '')
    if len(polygons) < 2:
        return RecognitionSummary(0, [], [], [], note + 'fewer than two polygons: nothing to '
                                  'tell apart')
    length_tol = max(_length_tol(p, settings) for p in polygons)
    try:
        plan = plan_recognition([(p.name, p.points) for p in polygons],
                                tolerance=settings.sensor_tolerance,
                                max_parts=len(polygons), max_faces=MAX_OUTLINE_POINTS,
                                max_total_faces=MAX_PARTS * MAX_OUTLINE_POINTS,
                                symmetry_tol=settings.symmetry_tol, length_tol=length_tol,
                                min_width=settings.min_width,
                                budget=PlanningBudget(settings.recognition_budget))
    except InputError as exc:
        return RecognitionSummary(0, [], [], [], note + f'no recognition plan: {exc}', str(exc))
    twins = [tuple(g.parts) for g in plan.groups if g.exact and g.reason != CONSTANT_REASON]
    unseparated = [(tuple(g.parts), g.reason) for g in plan.groups if tuple(g.parts) not in twins]
    pseudo = sorted({tuple(sorted((pair.part_a, pair.part_b))) for pair in plan.pseudo_twins})
    return RecognitionSummary(plan.depth, twins, unseparated, pseudo,
                              note + f'{plan.n_stable} stable orientations, '
                              f'{len(plan.tree.nodes)} tree nodes')


def _verdict(check: PartCheck, recognition: RecognitionSummary, alone: bool) -> Verdict:
    twins, unseparated = recognition.twins, recognition.unseparated
    oriented = [s for s in (check.squeeze, check.push_grasp) if s.found]
    if not oriented:
        return Verdict(check.name, False, f'no orienting plan: {check.squeeze.reason}')
    for group in twins:
        if check.name in group:
            others = ', '.join(n for n in group if n != check.name)
            return Verdict(check.name, False, f'indistinguishable from {others} (Theorem 4: '
                           'the same diameter function)')
    for group, reason in unseparated:
        if check.name in group:
            others = ', '.join(n for n in group if n != check.name)
            return Verdict(check.name, False, f'not told apart from {others}: {reason}')
    best = check.squeeze if check.squeeze.found else check.push_grasp
    action = 'squeeze' if best is check.squeeze else 'push-grasp'
    error = ('any angle error' if math.isinf(best.max_angle_error) else
             f'absorbs {math.degrees(best.max_angle_error):.2f} deg')
    how = 'needs no recognition (alone)' if alone else 'recognized'
    if check.curved and not alone:
        how = 'not in the recognition plan (arcs)'
    elif recognition.failure and not alone:
        return Verdict(check.name, False, f'{best.length} {action}(s), {error}; but no '
                       f'recognition plan for the catalogue: {recognition.failure}')
    return Verdict(check.name, True, f'{best.length} {action}(s), {error}; {how}')


ORPHAN_POLL = 1.0
"""s between a worker's looks at whether the process that started it is still there."""


def _worker_start(parent: int) -> None:
    """In each worker: a Ctrl-C of the caller's process group is the caller's to handle, and a
    worker whose caller is gone (killed, crashed) exits instead of waiting forever."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(ORPHAN_POLL)
        os._exit(0)

    threading.Thread(target=watch, name='orphan-watch', daemon=True).start()


def process_pool(workers: int) -> Executor:
    """``workers`` worker processes for ``check_catalogue`` (started fresh: no threads or
    sockets of the caller are inherited)."""
    return ProcessPoolExecutor(max_workers=workers,
                               mp_context=multiprocessing.get_context('spawn'),
                               initializer=_worker_start, initargs=(os.getpid(),))


def check_catalogue(parts: Sequence[CataloguePart], settings: CheckSettings = CheckSettings(),
                    *, workers: int = 2, executor: Executor | None = None) -> CatalogueCheck:
    """The catalogue check (module docstring) of ``parts`` (unique names, at most
    ``MAX_PARTS``).  ``workers`` > 1 plans in that many worker processes (or in ``executor``,
    which the caller owns); ``workers`` = 1 plans in this process."""
    start = time.perf_counter()
    parts = validate_parts(parts)
    own = None
    if executor is None and workers > 1 and len(parts) > CHUNK_PARTS:
        executor = own = process_pool(workers)
    try:
        if executor is None:
            recognition = recognition_summary(parts, settings)
            checks = check_parts(parts, settings)
        else:
            pending = executor.submit(recognition_summary, parts, settings)
            chunks = [parts[i:i + CHUNK_PARTS] for i in range(0, len(parts), CHUNK_PARTS)]
            futures = [executor.submit(check_parts, c, settings) for c in chunks]
            checks = [c for f in futures for c in f.result()]
            recognition = pending.result()
    finally:
        if own is not None:
            own.shutdown(cancel_futures=True)
    alone = len(parts) == 1
    verdicts = [_verdict(c, recognition, alone) for c in checks]
    return CatalogueCheck(checks, verdicts, recognition.twins, recognition.unseparated,
                          recognition.pseudo_twins, recognition.depth, recognition.note,
                          settings, time.perf_counter() - start,
                          {p.name: p.points for p in parts})


def validate_parts(parts: Sequence[CataloguePart]) -> list[CataloguePart]:
    """The parts as arrays, or ``InputError``: 1..MAX_PARTS parts with unique, non-empty names,
    each 3..MAX_OUTLINE_POINTS finite points and one bulge per point (or none)."""
    parts = list(parts)
    if not 1 <= len(parts) <= MAX_PARTS:
        raise InputError(f'a catalogue holds 1 to {MAX_PARTS} parts; got {len(parts)}')
    names = [p.name for p in parts]
    if any(not n for n in names):
        raise InputError('every part of the catalogue needs a name')
    seen: set[str] = set()
    repeated = sorted({n for n in names if n in seen or seen.add(n)})
    if repeated:
        raise InputError(f"part names must be unique; repeated: {', '.join(repeated[:5])}")
    out = []
    for p in parts:
        points = np.asarray(p.points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 2 \
                or not 3 <= len(points) <= MAX_OUTLINE_POINTS:
            raise InputError(f"part '{p.name}': an outline needs 3 to {MAX_OUTLINE_POINTS} "
                             f'(x, y) points; got shape {points.shape}')
        if not np.all(np.isfinite(points)):
            raise InputError(f"part '{p.name}': the outline has a coordinate that is not finite")
        bulges = tuple(float(b) for b in p.bulges)
        if bulges and len(bulges) != len(points):
            raise InputError(f"part '{p.name}': {len(bulges)} bulges for {len(points)} points; "
                             'give one per point or none')
        if bulges and not all(math.isfinite(b) for b in bulges):
            raise InputError(f"part '{p.name}': a bulge is not finite")
        out.append(replace(p, points=points, bulges=bulges if any(bulges) else ()))
    return out
