"""What a simulation run shows while it runs: rest events, real-time pacing, the live gripper."""

import math
import threading

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import default_part_set, regular_polygon
from orienter_nodes.sim import (GripperConfig, GripperSim, LiveGripper, RealTimePacer,
                                RestEvent, SHUTTING_DOWN, SimState, Stopped)

PENTAGON = regular_polygon(5, 0.015)
PLAN = [0.0, 1.0, 2.2]


def _plan_events(config=GripperConfig(), angles=PLAN):
    sim = GripperSim(config)
    sim.place_part(PENTAGON, (0.001, 0.0, 0.4))
    run = sim.start_plan(angles)
    return list(run), run.result


def _rests(events):
    return [e for e in events if isinstance(e, RestEvent)]


@pytest.mark.parametrize('noise', [0.0, 1e-4])
def test_one_rest_event_per_squeeze_of_a_plan_carries_its_reading(noise):
    events, execution = _plan_events(GripperConfig(sensor_noise=noise, seed=4))
    rests = _rests(events)
    assert [r.step_index for r in rests] == list(range(len(PLAN)))
    assert [r.jaw_width for r in rests] == list(execution.widths)    # the SqueezeResult widths
    assert all(r.settled for r in rests) and execution.settled
    states = [e for e in events if isinstance(e, SimState)]
    assert len(states) == execution.steps                            # no step of their own


def test_a_rest_event_follows_the_last_close_state_and_precedes_the_release():
    events, _ = _plan_events()
    for i, event in enumerate(events):
        if isinstance(event, RestEvent):
            before = events[i - 1]
            assert before.phase == 'close' and before.step_index == event.step_index
            assert before.time == event.time
            after = events[i + 1:]
            assert after and after[0].phase == 'open'                # the release comes next
            assert not any(isinstance(e, SimState) and e.phase == 'close'
                           and e.step_index == event.step_index for e in after)


def test_the_modified_grasp_rests_three_times_per_step_and_ends_on_the_step_reading():
    delta = math.radians(0.1)
    events, execution = _plan_events(GripperConfig(modified_grasp_delta=delta), PLAN[:2])
    rests = _rests(events)
    assert [r.step_index for r in rests] == [0, 0, 0, 1, 1, 1]
    assert [rests[2].jaw_width, rests[5].jaw_width] == list(execution.widths)


def test_a_two_axis_grasp_rests_after_each_pair():
    sim = GripperSim()
    sim.place_part(default_part_set()['l_shape'], (0.0, 0.0, 0.4))
    run = sim.start_two_axis(0.3, math.pi / 2)
    rests = _rests(run)
    assert [r.step_index for r in rests] == [0, 1] and all(r.settled for r in rests)
    assert rests[0].jaw_width == pytest.approx(run.result.first_width, abs=1e-5)


def test_run_calls_on_step_for_states_and_on_rest_for_rest_events():
    sim = GripperSim()
    sim.place_part(PENTAGON, (0.0, 0.0, 0.4))
    states, rests = [], []
    execution = sim.start_plan(PLAN).run(states.append, rests.append)
    assert all(isinstance(s, SimState) for s in states) and len(states) == execution.steps
    assert [r.jaw_width for r in rests] == list(execution.widths)


class FakeClock:
    """Wall clock of a test: ``sleep`` and ``work`` advance it, nothing waits."""

    def __init__(self):
        self.now = 100.0
        self.sleeps = []

    def __call__(self):
        return self.now

    def sleep(self, seconds):
        self.sleeps.append(seconds)
        self.now += seconds


def _states(n, dt, t0=3.0):
    return [SimState(t0 + k * dt, 'close', 0.01, 0) for k in range(1, n + 1)]


@pytest.mark.parametrize('work', [0.0, 0.0005, 0.0019])
def test_real_time_pacing_keeps_sim_time_on_the_wall_clock(work):
    """A consumer faster than the physics step: every event is handed on no earlier than its
    simulated time (less the pacer's sleep threshold) and no later than one step of work."""
    dt = 0.002
    clock = FakeClock()
    pacer = RealTimePacer(dt, True, clock=clock, sleep=clock.sleep)
    events = _states(500, dt)
    start = clock.now
    seen = []
    for event in pacer.pace(events):
        sim_elapsed = event.time - (events[0].time - dt)
        wall_elapsed = clock.now - start
        assert sim_elapsed - pacer.min_sleep <= wall_elapsed <= sim_elapsed + work + 1e-12
        seen.append(event)
        clock.now += work
    assert seen == events
    assert clock.sleeps and min(clock.sleeps) > pacer.min_sleep
    assert clock.now - start == pytest.approx(500 * dt, abs=pacer.min_sleep + work)


def test_a_consumer_slower_than_the_physics_is_never_held_back():
    dt = 0.002
    clock = FakeClock()
    pacer = RealTimePacer(dt, True, clock=clock, sleep=clock.sleep)
    for _ in pacer.pace(_states(100, dt)):
        clock.now += 1.5 * dt
    assert clock.sleeps == []


def test_as_fast_as_possible_never_sleeps():
    dt = 0.002
    clock = FakeClock()
    pacer = RealTimePacer(dt, False, clock=clock, sleep=clock.sleep)
    events = _states(1000, dt)
    assert list(pacer.pace(events)) == events
    assert clock.sleeps == [] and clock.now == 100.0


def test_a_paced_run_yields_what_the_run_yields_and_keeps_its_result():
    clock = FakeClock()
    results = []
    for real_time in (True, False):
        sim = GripperSim()
        sim.place_part(PENTAGON, (0.0, 0.0, 0.4))
        pacer = RealTimePacer(sim.config.time_step, real_time, clock=clock, sleep=clock.sleep)
        rests = []
        results.append(sim.start_plan(PLAN).run(on_rest=rests.append, pace=pacer.pace))
        assert len(rests) == len(PLAN)
    assert results[0] == results[1]                  # pacing never touches the physics
    assert clock.now - 100.0 == pytest.approx(results[0].sim_time, abs=0.002)


def test_the_live_gripper_hands_out_the_rest_reading_once_then_the_latest():
    live = LiveGripper(GripperSim(GripperConfig(sensor_noise=1e-5, seed=2)), False, 0.02)
    placed = live.place_part(PENTAGON, (0.0, 0.0, 0.4))
    assert live.sample() == (live.sim.jaws.width(), placed)
    rests = []
    execution = live.drive(live.sim.start_squeeze(0.3), on_rest=rests.append)
    width, pose = live.sample()
    assert width == rests[-1].jaw_width == execution.width     # the held rest reading ...
    assert live.sample()[0] != width                           # ... once; then the latest
    assert pose == live.part_pose()


def test_the_live_gripper_runs_one_job_at_a_time_and_stops_on_request():
    live = LiveGripper(GripperSim(), False, 0.02)
    live.place_part(PENTAGON, (0.0, 0.0, 0.4))
    with live.exclusive('place the part'):
        with pytest.raises(InputError, match='executing a plan or grasp; place the part'):
            with live.exclusive('place the part'):
                pass
    with pytest.raises(Stopped):
        live.drive(live.sim.start_squeeze(0.3), cancel=lambda: True)
    live.open_jaws()
    assert live.sim.release().settled
    alive = threading.Event()
    stopped = LiveGripper(GripperSim(), False, 0.02, alive=alive.is_set)
    stopped.place_part(PENTAGON, (0.0, 0.0, 0.4))
    with pytest.raises(Stopped):
        stopped.drive(stopped.sim.start_squeeze(0.3))
    assert stopped.stopping.is_set()


def test_a_stopped_job_says_why_and_a_cancel_opens_the_jaws():
    live = LiveGripper(GripperSim(), False, 0.02)
    live.place_part(PENTAGON, (0.0, 0.0, 0.4))
    opened = live.sim.jaws.width()
    with pytest.raises(Stopped):
        live.drive(live.sim.start_squeeze(0.3), cancel=lambda: True)
    assert live.sim.jaws.width() < opened
    assert live.stopped() == 'canceled'
    assert live.sim.jaws.width() == pytest.approx(opened, rel=1e-3)    # the part is free
    live.stop()
    assert live.stopped() == SHUTTING_DOWN
