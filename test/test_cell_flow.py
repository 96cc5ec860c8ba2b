"""The per-part state machine of the feeding cell (Rao 1993, Fig. 3.2): transitions and times."""

import pytest

from orienter_nodes.cell.flow import (PartFlow, Reason, Stage, TIMED_STAGES, TRANSITIONS,
                                      TransitionError)


class FakeClock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


@pytest.mark.parametrize('first', [Stage.SENSE, Stage.RECOGNIZE])
def test_a_part_walks_its_stages_and_is_delivered_with_each_stage_timed(first):
    clock = FakeClock()
    flow = PartFlow(7, clock=clock)
    for stage, seconds in [(first, 1.0), (Stage.PLAN, 2.0), (Stage.EXECUTE, 3.0),
                           (Stage.VERIFY, 0.5)]:
        flow.enter(stage)
        clock.t += seconds
    flow.deliver('ok')
    assert flow.finished and flow.stage == Stage.DELIVERED and flow.reason is None
    assert flow.stage_times == {first: 1.0, Stage.PLAN: 2.0, Stage.EXECUTE: 3.0,
                                Stage.VERIFY: 0.5}
    assert flow.history == [Stage.ARRIVED, first, Stage.PLAN, Stage.EXECUTE, Stage.VERIFY,
                            Stage.DELIVERED]
    assert flow.elapsed == pytest.approx(6.5)


def test_every_transition_outside_the_table_is_refused():
    for source in Stage:
        for target in Stage:
            if target == Stage.REJECTED:
                continue
            flow = PartFlow(0)
            flow.stage = source
            if target in TRANSITIONS[source]:
                flow.enter(target)
                assert flow.stage == target
            else:
                with pytest.raises(TransitionError):
                    flow.enter(target)
                assert flow.stage == source


@pytest.mark.parametrize('at', [Stage.ARRIVED, Stage.SENSE, Stage.PLAN, Stage.EXECUTE,
                                Stage.VERIFY])
def test_any_open_stage_can_reject_once_and_a_terminal_part_takes_nothing_more(at):
    clock = FakeClock()
    flow = PartFlow(3, clock=clock)
    path = [Stage.SENSE, Stage.PLAN, Stage.EXECUTE, Stage.VERIFY]
    for stage in path[:path.index(at) + 1] if at != Stage.ARRIVED else []:
        flow.enter(stage)
    clock.t += 2.0
    flow.reject(Reason.TIMEOUT, 'too slow')
    assert flow.stage == Stage.REJECTED and flow.reason == Reason.TIMEOUT
    if at in TIMED_STAGES:
        assert flow.stage_times[at] == 2.0
    for again in (lambda: flow.reject(Reason.STATION_FAILURE, 'twice'),
                  lambda: flow.deliver(), lambda: flow.enter(Stage.PLAN)):
        with pytest.raises(TransitionError):
            again()
    assert flow.reason == Reason.TIMEOUT and flow.history.count(Stage.REJECTED) == 1


def test_rejecting_needs_a_known_reason():
    flow = PartFlow(1)
    with pytest.raises(TransitionError):
        flow.enter(Stage.REJECTED)
    with pytest.raises(ValueError):
        flow.reject('bored', 'not a reason')
    assert not flow.finished
