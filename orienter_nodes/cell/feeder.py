"""The feeder F of Rao 1993, Fig. 3.2: every part from the belt through its stages, pipelined.

``Feeder.run`` draws parts from the belt and drives each through ``flow.PartFlow``:

* POSE mode (unknown parts): the hull sensor measures the outline; the plan is made on-line for
  it (Rao 1993, Sec. 3.1, Fig. 3.2) and cached per shape (``shape_key``: the hull's cyclic edge
  lengths and turning angles, quantised), then the stations execute it.
* SHAPE+POSE mode (a known catalogue): the part goes to station 0, whose instrumented gripper
  recognizes it from jaw widths (Rao 1993, Ch. 2); the plan is the catalogue part's, cached by
  name, and runs on the remaining stations.

A plan of N squeezes is split into consecutive chunks over the stations (``split_plan``); each
station holds one part at a time, and a part takes the next station before it leaves the
current one, so while one part is squeezed at station k the next is at station k - 1: one part
per station cycle, whatever the plan length.  A part whose station fails (dies, or does not
answer in time) is fed into that station again once it is back and gets the whole plan there
(``refeeds`` times at most); then it is rejected with the reason.

Verification, at the last station, compares the last measured jaw width with the plan's final
width and the part's orientation with the plan's prediction:

* a catalogue part (SHAPE+POSE) by what the cell sees (Rao 1993, Sec. 3.6): the last station's
  gripper grasps it once with two axes at the plan's last gripper angle, which leaves it in one
  of k known poses (App. B); the camera reads the registration mark and names the pose
  (``CameraReading``); ``verification.check_camera_pose`` compares its orientation with the
  plan's.  The mark is placed once per part type (``MarkPlan``, cached like the plans).
* an unknown part (POSE) has no mark: its final outline is compared with the plan's prediction
  on the belt's ground-truth pose (``verification.check_final_pose``).
The report's ``verification`` says which, with the numbers.

The ROS-free ``CellPorts`` does the work of each stage; the node implements it with ROS calls,
the tests with fakes that fail on purpose.  Whatever a port raises, the part ends in exactly one
``PartReport``: ``StageFailure`` carries its reason, anything else is a station failure.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
import math
import threading
import time
from typing import Callable, Protocol

import numpy as np

from orienter_nodes.cell.belt import Arrival, SENSING_SPOT
from orienter_nodes.cell.flow import PartFlow, Reason, Stage, TIMED_STAGES
from orienter_nodes.cell.plans import PlanCache, shape_key, split_plan
from orienter_nodes.cell.verification import (CameraReading, check_camera_pose,
                                              check_final_pose, MarkPlan)
from orienter_nodes.errors import InputError

POSE = 'pose'
SHAPE_POSE = 'shape_pose'
MODES = (POSE, SHAPE_POSE)
OUTPUT = 'output'
REFEED_REASONS = frozenset({Reason.STATION_FAILURE, Reason.TIMEOUT})
"""Failures of a station that a re-feed into the restarted station may cure."""


class StageFailure(Exception):
    """A stage could not be done for one part: the reason and a sentence for the report."""

    def __init__(self, reason: Reason, message: str) -> None:
        super().__init__(message)
        self.reason = Reason(reason)


@dataclass(frozen=True)
class Plan:
    """An orienting plan for one outline (the outline's frame is the one it was planned in)."""

    outline: np.ndarray
    gripper_angles: tuple[float, ...]
    final_orientations: tuple[float, ...]
    period: float
    final_width: float


@dataclass(frozen=True)
class Execution:
    """What a station reports: the width read after each squeeze and the part's final pose."""

    widths: tuple[float, ...]
    final_pose: tuple[float, float, float]


class CellPorts(Protocol):
    """The work of each stage (the node: ROS calls; the tests: fakes)."""

    def draw(self) -> Arrival: ...
    def sense(self, arrival: Arrival) -> np.ndarray: ...
    def recognize(self, arrival: Arrival, station: int) -> tuple[str, tuple]: ...
    def plan(self, outline: np.ndarray) -> Plan: ...
    def transfer(self, part_id: int, from_station: int, to_station: int, pose) -> tuple: ...
    def execute(self, station: int, gripper_angles: list[float]) -> Execution: ...
    def plan_mark(self, name: str, outline: np.ndarray, gripper_angle: float,
                  axis_angle: float, station: int) -> MarkPlan: ...
    def read_pose(self, part_id: int, station: int, mark: MarkPlan) -> CameraReading: ...


@dataclass(frozen=True)
class FeedSettings:
    """How the feeder runs: mode, stations, catalogue, tolerances and timeouts (SI units)."""

    mode: str = POSE
    stations: int = 2
    catalogue: dict = field(default_factory=dict)
    pose_tolerance: float = 0.001          # m, outline distance of a verified part
    width_tolerance: float = 0.001         # m, last width vs the plan's final width
    part_timeout: float = 120.0            # s from arrival to the end of verification
    station_timeout: float = 60.0          # s a part may wait for a free station
    shape_quantum: float = 0.0005          # m, edge lengths of one cached shape
    max_in_flight: int = 0                 # parts in the cell at once; 0 = stations + 1
    refeeds: int = 1                       # times a part a station failed is fed again
    orientation_tolerance: float = 0.01    # rad, camera's pose vs the plan's (catalogue parts)
    axis_angle: float = math.pi / 2        # rad, the verifying grasp's second pair vs its first

    def __post_init__(self):
        if self.mode not in MODES:
            raise InputError(f"unknown mode '{self.mode}'; use one of {', '.join(MODES)}")
        if not (isinstance(self.stations, int) and 1 <= self.stations <= 64):
            raise InputError(f'the cell needs 1..64 stations; got {self.stations!r}')
        if not (isinstance(self.refeeds, int) and 0 <= self.refeeds <= 10):
            raise InputError(f'refeeds must be a whole number 0..10; got {self.refeeds!r}')
        if self.mode == SHAPE_POSE and not self.catalogue:
            raise InputError('SHAPE+POSE mode needs a catalogue of known parts')
        for name in ('pose_tolerance', 'width_tolerance', 'part_timeout', 'station_timeout',
                     'shape_quantum', 'orientation_tolerance'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f'{name} must be positive; got {value!r}')

    @property
    def in_flight(self) -> int:
        """Parts the feeder keeps in the cell at once."""
        return self.max_in_flight or self.stations + 1


@dataclass
class PartReport:
    """Everything the cell says about one part, once."""

    part_id: int
    arrival_time: float
    true_name: str
    identity: str                    # recognized name, or '' for a sensed (unknown) part
    identity_source: str             # 'hull_sensor' or 'recognizer'
    outline: np.ndarray | None       # the outline planned for (measured or catalogue)
    gripper_angles: list[float]      # the squeezes executed (rad, world), in order
    plan_stations: list[int]         # the station of each
    final_pose: tuple | None
    verified: bool
    verification: str
    stage_times: dict[str, float]
    station_times: list[tuple[int, float, float]]   # (station, start, end), s since run start
    outcome: str                     # 'delivered' or 'rejected'
    reason: str
    message: str


class Feeder:
    """Drives parts through the cell; one ``PartReport`` per arrival, by ``on_report``."""

    def __init__(self, ports: CellPorts, settings: FeedSettings,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.ports = ports
        self.settings = settings
        self.clock = clock
        self.cache = PlanCache()
        self.stations = [threading.Lock() for _ in range(settings.stations)]
        self.t0 = clock()

    # ------------------------------------------------------------------ the run
    def run(self, parts: int = 0, duration: float = 0.0,
            on_report: Callable[[PartReport], None] = lambda r: None,
            cancel: Callable[[], bool] = lambda: False) -> list[PartReport]:
        """Feed ``parts`` parts, or as many as arrive within ``duration`` s (wall clock)."""
        if parts <= 0 and duration <= 0:
            raise InputError('give a number of parts or a duration (s) to feed')
        self.t0 = self.clock()
        reports: list[PartReport] = []
        lock = threading.Lock()
        slots = threading.Semaphore(self.settings.in_flight)

        def finish(report: PartReport) -> None:
            with lock:
                reports.append(report)
            slots.release()
            on_report(report)

        with ThreadPoolExecutor(self.settings.in_flight, thread_name_prefix='part') as pool:
            fed = 0
            while not cancel() and (parts <= 0 or fed < parts) and (
                    duration <= 0 or self.clock() - self.t0 < duration):
                slots.acquire()
                try:
                    arrival = self.ports.draw()
                except (StageFailure, InputError) as exc:
                    slots.release()
                    raise InputError(f'the belt delivered no part: {exc}') from None
                fed += 1
                pool.submit(self._guarded_part, arrival, cancel, finish)
        return sorted(reports, key=lambda r: r.part_id)

    def _guarded_part(self, arrival: Arrival, cancel, finish) -> None:
        flow = PartFlow(arrival.part_id, clock=self.clock)
        record = _Record()
        try:
            self._part(arrival, flow, record, cancel)
        except StageFailure as exc:
            flow.reject(exc.reason, str(exc))
        except InputError as exc:
            flow.reject(Reason.STATION_FAILURE, str(exc))
        except Exception as exc:  # noqa: B902 - every part gets its report, whatever happened
            flow.reject(Reason.STATION_FAILURE, f'internal error: {type(exc).__name__}: {exc}')
        finally:
            for station in record.held:
                self.stations[station].release()
            record.held.clear()
        finish(self._report(arrival, flow, record))

    # ------------------------------------------------------------------ one part
    def _part(self, arrival: Arrival, flow: PartFlow, rec: '_Record', cancel) -> None:
        s = self.settings
        rec.pose, rec.at = arrival.pose, SENSING_SPOT
        if s.mode == POSE:
            self._enter(flow, Stage.SENSE, cancel)
            rec.outline = self.ports.sense(arrival)
            rec.source = 'hull_sensor'
            key = ('shape', shape_key(rec.outline, s.shape_quantum))
            stations = list(range(s.stations))
        else:
            self._enter(flow, Stage.RECOGNIZE, cancel)
            self._move(arrival, 0, rec)
            start = self.clock()
            rec.identity, rec.pose = self.ports.recognize(arrival, 0)
            rec.station_times.append((0, start - self.t0, self.clock() - self.t0))
            rec.source = 'recognizer'
            if rec.identity not in s.catalogue:
                raise StageFailure(Reason.UNRECOGNIZED, f"recognized '{rec.identity}', which is "
                                   'not in the catalogue')
            rec.outline = s.catalogue[rec.identity]
            key = ('part', rec.identity)
            stations = list(range(1, s.stations)) or [0]
        self._enter(flow, Stage.PLAN, cancel)
        rec.plan = plan = self.cache.get(key, lambda: self.ports.plan(rec.outline))
        if not plan.gripper_angles:
            raise StageFailure(Reason.UNPLANNABLE, 'the planner answered an empty plan')
        self._enter(flow, Stage.EXECUTE, cancel)
        widths: list[float] = []
        for station, chunk in split_plan(plan.gripper_angles, stations):
            self._move(arrival, station, rec)
            try:
                widths += self._squeeze(station, chunk, rec)
            except StageFailure as exc:
                if exc.reason not in REFEED_REASONS or rec.refeeds >= s.refeeds:
                    raise
                widths = self._refeed(arrival, station, plan, rec, exc)
                break
            if flow.elapsed > s.part_timeout:
                raise StageFailure(Reason.TIMEOUT, f'still executing after {flow.elapsed:.1f} s '
                                   f'(part_timeout {s.part_timeout:g} s)')
        self._enter(flow, Stage.VERIFY, cancel)
        if s.mode == SHAPE_POSE:
            self._verify_by_camera(arrival, plan, widths, rec)
        else:
            self._verify(arrival, plan, widths, rec)
        self._move(arrival, OUTPUT, rec)
        flow.deliver('; '.join([rec.verification] + rec.notes))

    def _squeeze(self, station: int, angles, rec: '_Record') -> list[float]:
        """One station executes ``angles`` on the part it holds; the widths it read."""
        start = self.clock()
        done = self.ports.execute(station, list(angles))
        rec.station_times.append((station, start - self.t0, self.clock() - self.t0))
        rec.executed += [float(a) for a in angles]
        rec.plan_stations += [station] * len(angles)
        rec.pose = done.final_pose
        return list(done.widths)

    def _refeed(self, arrival: Arrival, station: int, plan: Plan, rec: '_Record',
                failure: StageFailure) -> list[float]:
        """The station failed the part: the belt puts it into the (restarted) station again
        and the whole plan runs there.  A squeeze plan orients the part from any orientation
        (Goldberg 1993), so where the failed station left it does not matter."""
        rec.refeeds += 1
        rec.notes.append(f're-fed at station {station} after: {failure}')
        rec.pose = self.ports.transfer(arrival.part_id, station, station, rec.pose)
        return self._squeeze(station, plan.gripper_angles, rec)

    def _enter(self, flow: PartFlow, stage: Stage, cancel) -> None:
        if cancel():
            raise StageFailure(Reason.CANCELED, f'the run was canceled before {stage.value}')
        if flow.elapsed > self.settings.part_timeout:
            raise StageFailure(Reason.TIMEOUT, f'{flow.elapsed:.1f} s after arrival, before '
                               f'{stage.value} (part_timeout {self.settings.part_timeout:g} s)')
        flow.enter(stage)

    def _move(self, arrival: Arrival, station, rec: '_Record') -> None:
        """The belt carries the part to ``station`` (or the output), taking the station first."""
        if station == rec.at:
            return
        if station != OUTPUT:
            if not self.stations[station].acquire(timeout=self.settings.station_timeout):
                raise StageFailure(Reason.TIMEOUT, f'station {station} stayed busy for '
                                   f'{self.settings.station_timeout:g} s (station_timeout)')
            rec.held.append(station)
        to = SENSING_SPOT if station == OUTPUT else station
        if station != OUTPUT:
            rec.pose = self.ports.transfer(arrival.part_id, rec.at, to, rec.pose)
        for held in [h for h in rec.held if h != station]:
            self.stations[held].release()
            rec.held.remove(held)
        rec.at = station

    def _verify(self, arrival: Arrival, plan: Plan, widths: list[float], rec: '_Record') -> None:
        s = self.settings
        check = check_final_pose(arrival.outline, rec.pose[2], plan.outline,
                                 plan.gripper_angles[-1], plan.final_orientations, plan.period,
                                 s.pose_tolerance)
        rec.verification = (f'ground truth (no mark on an unknown part): outline '
                            f'{check.distance * 1000:.3f} mm from the planned pose '
                            f'(<= {s.pose_tolerance * 1000:g} mm), '
                            + self._width_note(plan, widths))
        self._conclude(rec, check.verified, plan, widths)

    def _verify_by_camera(self, arrival: Arrival, plan: Plan, widths: list[float],
                          rec: '_Record') -> None:
        """Two-axis grasp at the last station, camera, registration mark (Rao 1993, Sec. 3.6)."""
        s, station = self.settings, self.settings.stations - 1
        self._move(arrival, station, rec)          # a short plan may end before the camera
        beta = plan.gripper_angles[-1]
        mark = self.cache.get(('mark', rec.identity), lambda: self.ports.plan_mark(
            rec.identity, plan.outline, beta, s.axis_angle, station))
        start = self.clock()
        reading = self.ports.read_pose(arrival.part_id, station, mark)
        rec.station_times.append((station, start - self.t0, self.clock() - self.t0))
        rec.pose = reading.true_pose
        check = check_camera_pose(reading.pose[2], beta, plan.final_orientations, plan.period,
                                  s.orientation_tolerance)
        rec.verification = (
            f'camera and registration mark: pose {reading.index} of {len(mark.poses)} at '
            f'{math.degrees(reading.pose[2]):.2f} deg (mark residual '
            f'{reading.residual * 1000:.3f} mm, margin {reading.margin * 1000:.3f} mm), '
            f'{math.degrees(check.distance):.3f} deg from the plan\'s '
            f'{math.degrees(check.orientation):.2f} deg '
            f'(<= {math.degrees(s.orientation_tolerance):.2f} deg), '
            + self._width_note(plan, widths))
        self._conclude(rec, check.verified, plan, widths)

    def _width_note(self, plan: Plan, widths: list[float]) -> str:
        return (f'last width {_width_error(plan, widths) * 1000:.3f} mm from the plan\'s '
                f'(<= {self.settings.width_tolerance * 1000:g} mm)')

    def _conclude(self, rec: '_Record', pose_ok: bool, plan: Plan, widths: list[float]) -> None:
        """Verified when the pose and the last jaw width agree with the plan; else a mismatch."""
        rec.verified = pose_ok and _width_error(plan, widths) <= self.settings.width_tolerance
        if not rec.verified:
            raise StageFailure(Reason.VERIFICATION_MISMATCH, rec.verification)

    def _report(self, arrival: Arrival, flow: PartFlow, rec: '_Record') -> PartReport:
        return PartReport(
            part_id=arrival.part_id, arrival_time=arrival.time, true_name=arrival.name,
            identity=rec.identity, identity_source=rec.source, outline=rec.outline,
            gripper_angles=rec.executed,
            plan_stations=rec.plan_stations, final_pose=rec.pose, verified=rec.verified,
            verification=rec.verification,
            stage_times={st.value: flow.stage_times[st] for st in TIMED_STAGES
                         if st in flow.stage_times},
            station_times=rec.station_times, outcome=flow.stage.value,
            reason=flow.reason.value if flow.reason else '', message=flow.message)


def _width_error(plan: Plan, widths: list[float]) -> float:
    """The last measured jaw width's distance (m) from the plan's final width."""
    return abs(widths[-1] - plan.final_width) if widths else math.inf


@dataclass
class _Record:
    """What the feeder learns about one part as it goes (filled stage by stage)."""

    pose: tuple | None = None
    at: object = SENSING_SPOT
    held: list[int] = field(default_factory=list)
    identity: str = ''
    source: str = ''
    outline: np.ndarray | None = None
    plan: Plan | None = None
    executed: list[float] = field(default_factory=list)
    plan_stations: list[int] = field(default_factory=list)
    station_times: list[tuple[int, float, float]] = field(default_factory=list)
    verified: bool = False
    verification: str = ''
    refeeds: int = 0
    notes: list[str] = field(default_factory=list)
