"""The feeder's accounting and pipeline, on fake stations that fail on purpose (no ROS, no sim).

Every arrival must end in exactly one report, with the reason of the fault injected into it,
and the run must go on after a station dies, a call times out or a port raises.
"""

import math
import threading
import time

import numpy as np
import pytest

from orienter_nodes.cell.belt import Arrival
from orienter_nodes.cell.feeder import (Execution, Feeder, FeedSettings, Plan, POSE, SHAPE_POSE,
                                        StageFailure)
from orienter_nodes.cell.plans import shape_key, split_plan
from orienter_nodes.cell.flow import Reason
from orienter_nodes.cell.totals import feed_totals
from orienter_nodes.cell.verification import CameraReading, MarkPlan
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import rectangle, regular_polygon

SQUARE = regular_polygon(4, 0.02)
FINAL = 0.25        # rad: where the fake plan leaves a part, relative to its last gripper angle


class FakePorts:
    """A perfect cell: each plan leaves the part exactly where it predicts; faults injected."""

    def __init__(self, fault=None, catalogue=('square',)):
        self.fault = fault or (lambda stage, part_id, station: None)
        self.catalogue = catalogue
        self.count = 0
        self.lock = threading.Lock()
        self.where = {}          # station -> part id now in it
        self.plans = 0
        self.marks = 0
        self.last_psi = {}       # part id -> its orientation after its last squeeze

    def draw(self):
        with self.lock:
            part_id, self.count = self.count, self.count + 1
        return Arrival(part_id, 'square', SQUARE, (0.0, 0.0, 0.1 * part_id), float(part_id))

    def sense(self, arrival):
        self.fault('sense', arrival.part_id, None)
        return SQUARE + 0.05

    def recognize(self, arrival, station):
        self.fault('recognize', arrival.part_id, station)
        return 'square', (0.0, 0.0, 0.0)

    def plan(self, outline):
        self.plans += 1
        return Plan(np.asarray(outline), (0.0, 1.0, 2.0), (FINAL,), math.pi / 2,
                    0.02 * math.sqrt(2))

    def transfer(self, part_id, from_station, to_station, pose):
        self.fault('transfer', part_id, to_station)
        self.where[to_station] = part_id
        return pose

    def execute(self, station, angles):
        part_id = self.where[station]
        self.fault('execute', part_id, station)
        width = 0.02 * math.sqrt(2) if self.fault('width', part_id, station) is None else 0.5
        self.last_psi[part_id] = angles[-1] + FINAL
        return Execution(tuple(width for _ in angles), (0.0, 0.0, angles[-1] + FINAL))

    def plan_mark(self, name, outline, gripper_angle, axis_angle, station):
        """Four poses a quarter turn apart (a square's two-axis grasp), one at the plan's."""
        self.marks += 1
        poses = np.array([(0.0, 0.0, gripper_angle + FINAL + k * math.pi / 2) for k in range(4)])
        return MarkPlan((0.005, 0.0), poses, gripper_angle, axis_angle, 0.007)

    def read_pose(self, part_id, station, mark):
        """The camera names the known pose nearest the part's orientation (mod 2 pi)."""
        self.fault('camera', part_id, station)
        psi = self.last_psi[part_id]
        gaps = np.abs(np.angle(np.exp(1j * (mark.poses[:, 2] - psi))))
        k = int(np.argmin(gaps))
        return CameraReading(k, tuple(mark.poses[k]), 1e-5, 0.007, (0.0, 0.0, psi))


def run(ports, parts=12, **settings):
    settings = {'stations': 3, 'catalogue': {'square': SQUARE}, **settings}
    seen = []
    reports = Feeder(ports, FeedSettings(**settings)).run(parts, on_report=seen.append)
    assert sorted(r.part_id for r in seen) == list(range(parts)), 'one report per arrival'
    assert [r.part_id for r in reports] == list(range(parts))
    return {r.part_id: r for r in reports}


@pytest.mark.parametrize('mode', [POSE, SHAPE_POSE])
def test_a_perfect_cell_delivers_every_part_and_plans_each_type_once(mode):
    ports = FakePorts()
    reports = run(ports, mode=mode)
    assert all(r.outcome == 'delivered' and r.verified for r in reports.values())
    assert ports.plans == 1
    assert ports.marks == (0 if mode == POSE else 1), 'one mark per catalogue part type'
    r = reports[5]
    assert r.identity_source == ('hull_sensor' if mode == POSE else 'recognizer')
    stations = [0, 1, 2] if mode == POSE else [1, 2]
    assert sorted(set(r.plan_stations)) == stations and len(r.plan_stations) == 3
    camera = [] if mode == POSE else [2]         # the two-axis grasp at the last station
    assert [s for s, _, _ in r.station_times] == ([] if mode == POSE else [0]) + stations + \
        camera
    assert r.verification.startswith('ground truth' if mode == POSE else 'camera')
    assert all(0 <= t0 <= t1 for _, t0, t1 in r.station_times)
    assert set(r.stage_times) == {'sense' if mode == POSE else 'recognize', 'plan', 'execute',
                                  'verify'}


def test_a_station_that_dies_rejects_its_parts_and_the_run_goes_on():
    def fault(stage, part_id, station):
        if stage == 'execute' and station == 1 and 3 <= part_id < 6:
            raise StageFailure(Reason.STATION_FAILURE, 'station 1 is gone')
    reports = run(FakePorts(fault))
    rejected = {i for i, r in reports.items() if r.outcome == 'rejected'}
    assert rejected == {3, 4, 5}
    assert all(reports[i].reason == 'station_failure' for i in rejected)
    assert all(reports[i].outcome == 'delivered' for i in range(6, 12))


def test_a_part_its_station_fails_once_is_fed_again_and_gets_the_whole_plan_there():
    failed = []

    def fault(stage, part_id, station):
        if stage == 'execute' and station == 1 and part_id == 2 and not failed:
            failed.append(part_id)
            raise StageFailure(Reason.TIMEOUT, 'the plan at station 1 did not complete')
    reports = run(FakePorts(fault), parts=5)
    assert all(r.outcome == 'delivered' for r in reports.values())
    again = reports[2]
    assert 're-fed at station 1' in again.message
    assert again.plan_stations == [0, 1, 1, 1]   # station 0's chunk, then the whole plan
    assert again.gripper_angles == [0.0, 0.0, 1.0, 2.0]
    reports = run(FakePorts(fault), parts=3, refeeds=0)   # fault no longer fires: failed is set
    assert all(r.outcome == 'delivered' for r in reports.values())


def test_a_port_that_raises_anything_costs_only_that_part():
    def fault(stage, part_id, station):
        if part_id == 2 and stage == 'transfer':
            raise RuntimeError('connection reset')
        if part_id == 4 and stage == 'sense':
            raise InputError('no part in the sensor image')
    reports = run(FakePorts(fault), parts=6)
    assert reports[2].reason == 'station_failure' and 'connection reset' in reports[2].message
    assert reports[4].reason == 'station_failure'
    assert [reports[i].outcome for i in (0, 1, 3, 5)] == ['delivered'] * 4


def test_a_part_past_its_timeout_is_rejected_as_timeout():
    """Part 1's sensing takes an hour on its worker thread's clock (no real waiting)."""
    local = threading.local()

    def clock():
        return time.monotonic() + getattr(local, 'skew', 0.0)

    def fault(stage, part_id, station):
        if stage == 'sense':
            local.skew = 3600.0 if part_id == 1 else 0.0
    ports = FakePorts(fault)
    seen = []
    reports = Feeder(ports, FeedSettings(stations=3, part_timeout=60.0), clock=clock).run(
        4, on_report=seen.append)
    assert len(seen) == 4
    assert reports[1].outcome == 'rejected' and reports[1].reason == 'timeout'
    assert 'part_timeout' in reports[1].message
    assert [reports[i].outcome for i in (0, 2, 3)] == ['delivered'] * 3


def test_a_wrong_final_pose_or_width_is_a_verification_mismatch():
    def fault(stage, part_id, station):
        return 'bad' if stage == 'width' and part_id == 1 else None

    class Turned(FakePorts):
        def execute(self, station, angles):
            done = super().execute(station, angles)
            if self.where[station] == 2:            # 20 deg off: not a square's symmetry
                done = Execution(done.widths, (0.0, 0.0, done.final_pose[2] + 0.35))
            return done
    reports = run(Turned(fault), parts=4)
    assert {i for i, r in reports.items() if r.reason == 'verification_mismatch'} == {1, 2}
    assert not reports[1].verified and 'width' in reports[1].message
    assert reports[0].verified and reports[3].verified


def test_a_catalogue_part_the_camera_sees_elsewhere_is_a_verification_mismatch():
    """The plan (of a part without symmetry) leaves part 1 a quarter turn off, so the camera
    names another pose, and part 3 where the camera finds no mark: both are rejected, with the
    camera's numbers."""
    class Slipped(FakePorts):
        def plan(self, outline):
            return Plan(np.asarray(outline), (0.0, 1.0, 2.0), (FINAL,), 2 * math.pi,
                        0.02 * math.sqrt(2))

        def execute(self, station, angles):
            done = super().execute(station, angles)
            part_id = self.where[station]
            if part_id == 1:
                self.last_psi[1] += math.pi / 2
            return done

    def fault(stage, part_id, station):
        if stage == 'camera' and part_id == 3:
            raise StageFailure(Reason.VERIFICATION_MISMATCH, 'camera: no mark in the image')
    reports = run(Slipped(fault), parts=5, mode=SHAPE_POSE)
    assert {i for i, r in reports.items() if r.outcome == 'rejected'} == {1, 3}
    assert reports[1].reason == reports[3].reason == 'verification_mismatch'
    assert 'camera and registration mark' in reports[1].message and '90.000 deg' in \
        reports[1].message
    assert 'no mark' in reports[3].message
    assert all(reports[i].verified and 'pose 0 of 4' in reports[i].verification
               for i in (0, 2, 4))


def test_a_plan_shorter_than_the_pipeline_is_carried_to_the_camera_station():
    class Short(FakePorts):
        def plan(self, outline):
            self.plans += 1
            return Plan(np.asarray(outline), (0.5,), (FINAL,), math.pi / 2, 0.02 * math.sqrt(2))
    reports = run(Short(), parts=3, mode=SHAPE_POSE, stations=4)
    assert all(r.outcome == 'delivered' for r in reports.values())
    assert [s for s, _, _ in reports[1].station_times] == [0, 1, 3]


@pytest.mark.parametrize('stage,reason', [('recognize', Reason.UNRECOGNIZED),
                                          ('recognize', Reason.INDISTINGUISHABLE)])
def test_recognition_failures_are_rejected_with_their_reason(stage, reason):
    def fault(s, part_id, station):
        if s == stage and part_id % 2:
            raise StageFailure(reason, 'no catalogue part fits')
    reports = run(FakePorts(fault), parts=6, mode=SHAPE_POSE)
    assert [r.reason for r in reports.values()] == ['', reason.value] * 3
    totals = feed_totals(list(reports.values()), 60.0)
    assert (totals.fed, totals.delivered, totals.rejected) == (6, 3, 3)
    assert totals.reasons == {reason.value: 3} and totals.parts_per_minute == 3.0


def test_a_name_outside_the_catalogue_or_an_empty_plan_is_rejected_with_the_reason():
    class Confused(FakePorts):
        def recognize(self, arrival, station):
            return ('gear' if arrival.part_id == 1 else 'square'), (0.0, 0.0, 0.0)
    reports = run(Confused(), parts=3, mode=SHAPE_POSE)
    assert reports[1].reason == 'unrecognized' and 'gear' in reports[1].message
    assert reports[0].outcome == reports[2].outcome == 'delivered'

    class Lazy(FakePorts):
        def plan(self, outline):
            return Plan(np.asarray(outline), (), (), math.pi, 0.0)
    reports = run(Lazy(), parts=2)
    assert {r.reason for r in reports.values()} == {'unplannable'}


def test_parts_are_pipelined_over_the_stations():
    """While one part is at station 1, the next is squeezed at station 0 (waits, no timing)."""
    second_at_station_0 = threading.Event()

    class Pipelined(FakePorts):
        def execute(self, station, angles):
            part_id = self.where[station]
            if part_id == 1 and station == 0:
                second_at_station_0.set()
            if part_id == 0 and station == 1:
                assert second_at_station_0.wait(10.0), 'part 1 never reached station 0'
            return super().execute(station, angles)
    reports = run(Pipelined(), parts=3, stations=2)
    assert all(r.outcome == 'delivered' for r in reports.values())


def test_a_belt_that_delivers_nothing_ends_the_run_with_the_reason():
    class NoBelt(FakePorts):
        def draw(self):
            raise StageFailure(Reason.BELT_FAILURE, 'belt/next_part is not available')
    with pytest.raises(InputError, match='belt delivered no part'):
        Feeder(NoBelt(), FeedSettings(stations=2)).run(3)


def test_split_plan_spreads_consecutive_squeezes_over_the_stations():
    for n in range(1, 9):
        for k in range(1, 5):
            angles = [0.1 * i for i in range(n)]
            chunks = split_plan(angles, list(range(10, 10 + k)))
            assert [a for _, c in chunks for a in c] == angles
            assert [s for s, _ in chunks] == list(range(10, 10 + min(n, k)))
            sizes = [len(c) for _, c in chunks]
            assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1
    assert split_plan([], [0, 1]) == []


def test_shape_key_ignores_pose_and_start_vertex_and_tells_shapes_apart():
    rng = np.random.default_rng(5)
    rect = rectangle(0.04, 0.02)
    key = shape_key(rect, 5e-4)
    for _ in range(20):
        psi = rng.uniform(0, 2 * math.pi)
        c, s = math.cos(psi), math.sin(psi)
        moved = np.roll(rect @ np.array([[c, s], [-s, c]]) + rng.uniform(-1, 1, 2),
                        int(rng.integers(4)), axis=0).astype(np.float32)
        assert shape_key(moved, 5e-4) == key
    assert shape_key(rectangle(0.04, 0.03), 5e-4) != key
    assert shape_key(SQUARE, 5e-4) != key


def test_settings_refuse_what_cannot_run():
    for bad in ({'mode': 'fast'}, {'stations': 0}, {'mode': SHAPE_POSE},
                {'part_timeout': 0.0}, {'pose_tolerance': math.nan}):
        with pytest.raises(InputError):
            FeedSettings(**bad)
    with pytest.raises(InputError, match='number of parts or a duration'):
        Feeder(FakePorts(), FeedSettings()).run()


def test_a_duration_feeds_the_parts_that_arrive_within_it():
    """On a clock that moves one second per part drawn, 5 s feed exactly 5 parts."""
    now = [0.0]

    class Ticking(FakePorts):
        def draw(self):
            now[0] += 1.0
            return super().draw()
    ports = Ticking()
    reports = Feeder(ports, FeedSettings(stations=2, part_timeout=1e9),
                     clock=lambda: now[0]).run(duration=4.5)
    assert [r.part_id for r in reports] == [0, 1, 2, 3, 4]
    assert all(r.outcome == 'delivered' for r in reports)


def test_a_cancel_stops_the_feed_and_every_part_fed_still_gets_one_report():
    canceled = threading.Event()
    seen = []

    def on_report(report):
        seen.append(report)
        if len(seen) == 2:
            canceled.set()
    reports = Feeder(FakePorts(), FeedSettings(stations=2)).run(
        100, on_report=on_report, cancel=canceled.is_set)
    assert 2 <= len(reports) < 100 and len(seen) == len(reports)
    assert [r.part_id for r in reports] == list(range(len(reports)))
    assert {r.reason for r in reports} <= {'', 'canceled'}
