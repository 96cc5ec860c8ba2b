"""The gathered-round protocol of a distributed run: handshake, deadlines, steps and the end."""

import pytest

from orienter_nodes.swarm.controller import ModuleController, Move
from orienter_nodes.swarm.gathering import GatheredRun, HANDSHAKE_DONE, ROUND_GATHERED
from orienter_nodes.swarm.goals import default_goal
from orienter_nodes.swarm.lattice import SE
from orienter_nodes.swarm.run import ReconfigurationRun

EX1 = [(k, -k) for k in range(6)]


class Clock:
    """A clock the test advances by hand."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def _gathered(goal=EX1, max_logged=0, **run_args):
    clock = Clock()
    run = ReconfigurationRun(goal, **run_args)
    return GatheredRun(7, run, assignment_timeout=5.0, round_timeout=1.0,
                       max_logged_violations=max_logged, clock=clock), clock


def _handshake(g):
    for i in range(g.run.n):
        g.round.add(i, None)
    assert g.close_round(lambda: True)[0] == HANDSHAKE_DONE


def _drive(g, heuristic='prefer_se'):
    """Gather every module's intent every round, as the ROS world does, until the run ends."""
    controllers = [ModuleController(i, c, g.run.goal, g.run.n, heuristic)
                   for i, c in enumerate(g.run.start)]
    _handshake(g)
    while g.ending is None:
        r = g.next_round()
        for i, ctrl in enumerate(controllers):
            g.round.add(i, ctrl.decide(r, *g.run.sensing(i)))
        kind, gathered = g.close_round(lambda: True)
        assert kind == ROUND_GATHERED and gathered.round == r
        g.step(gathered, lambda move: move)
    return g


@pytest.mark.parametrize('goal, rounds, moves', [(EX1, 22, 30), (list(default_goal()), 37, 102)])
def test_gathered_rounds_give_the_runs_of_the_in_process_driver(goal, rounds, moves):
    g = _drive(_gathered(goal)[0])
    assert g.ending.success and g.ending.unresponsive == []
    assert g.ending.message.startswith(f'goal reached in {rounds} rounds, {moves} moves')
    assert (g.run.round, g.run.world.moves, g.run.world.violations) == (rounds, moves, 0)
    assert g.round is None and not g.accepts(7, g.run.round + 1)


def test_the_handshake_waits_for_every_module_and_every_sensing_channel():
    g, clock = _gathered()
    assert g.accepts(7, 0) and not g.accepts(8, 0) and not g.accepts(7, 1)
    for i in range(g.run.n - 1):
        g.round.add(i, None)
    assert g.close_round(lambda: True) is None                  # one module is missing
    g.round.add(g.run.n - 1, None)
    assert g.close_round(lambda: False) is None                 # a channel is not connected
    kind, gathered = g.close_round(lambda: True)
    assert kind == HANDSHAKE_DONE and gathered.round == 0 and g.ending is None
    assert g.run.round == 0                                     # nobody moved


def test_a_module_that_never_acknowledges_fails_the_run_before_any_move():
    g, clock = _gathered()
    for i in (0, 1, 3, 4):
        g.round.add(i, None)
    clock.now += 4.9
    assert g.close_round(lambda: True) is None and g.ending is None
    clock.now += 0.2
    assert g.close_round(lambda: True) is None
    assert not g.ending.success and g.ending.unresponsive == [2, 5]
    assert 'did not acknowledge' in g.ending.message and 'assignment_timeout' in g.ending.message
    assert g.run.world.moves == 0 and g.round is None


def test_unconnected_sensing_channels_fail_the_handshake_at_its_deadline():
    g, clock = _gathered()
    for i in range(g.run.n):
        g.round.add(i, None)
    clock.now += 6.0
    assert g.close_round(lambda: False) is None
    assert not g.ending.success and 'sensing topic' in g.ending.message
    assert g.ending.unresponsive == []


def test_a_module_that_stops_answering_aborts_the_run_and_is_named():
    g, clock = _gathered()
    _handshake(g)
    assert g.next_round() == 1
    for i in range(g.run.n):
        if i != 4:
            g.round.add(i, None)
    assert g.close_round(lambda: True) is None and g.ending is None
    clock.now += 1.5
    g.close_round(lambda: True)
    assert not g.ending.success and g.ending.unresponsive == [4]
    assert 'stopped answering' in g.ending.message and 'round 1' in g.ending.message


def test_a_cancel_ends_the_run_after_its_round_and_the_first_ending_counts():
    g, _ = _gathered()
    _handshake(g)
    g.next_round()
    for i in range(g.run.n):
        g.round.add(i, None)
    g.step(g.close_round(lambda: True)[1], lambda move: move, canceled=True)
    assert g.ending.message == 'canceled at round 1' and not g.ending.success
    g.finish(True, 'later')
    assert g.ending.message == 'canceled at round 1'


def test_rejected_moves_are_handed_back_to_log_up_to_the_runs_budget():
    g, _ = _gathered(max_logged=3)
    _handshake(g)
    reported = []
    for _ in range(2):
        g.next_round()
        for i in range(g.run.n):                # everybody tries to move: all are illegal
            g.round.add(i, Move(i, SE, (0, i)))
        report, to_log = g.step(g.close_round(lambda: True)[1], lambda move: move)
        assert len(report.rejected) == g.run.n
        reported.append(len(to_log))
    assert reported == [3, 0] and g.run.world.violations == 2 * g.run.n


def test_the_round_limit_ends_a_gathered_run_unsuccessfully():
    g = _drive(_gathered(max_rounds=3)[0])
    assert not g.ending.success and g.run.round == 3
    assert g.ending.message == 'round limit 3 reached before the goal'


def _round_one_without(g, silent):
    _handshake(g)
    g.next_round()
    for i in range(g.run.n):
        if i not in silent:
            g.round.add(i, None)


def test_a_lost_host_is_named_at_the_round_timeout_with_all_its_modules():
    """Modules 3..5 share a process that died: 4 and 5 are silent, 3 had answered; 1 is late
    but alive.  Exactly the lost host's modules are named, at round_timeout."""
    g, clock = _gathered()
    g.alive_grace = 30.0
    _round_one_without(g, silent={1, 4, 5})
    lost = [3, 4, 5]
    assert g.close_round(lambda: True, lambda: lost) is None and g.ending is None   # not yet due
    clock.now += 1.1
    assert g.close_round(lambda: True, lambda: lost) is None
    assert not g.ending.success and g.ending.unresponsive == lost
    assert 'stopped answering' in g.ending.message and str(lost) in g.ending.message


def test_a_late_module_whose_process_lives_is_waited_for_during_the_grace():
    g, clock = _gathered()
    g.alive_grace = 30.0
    _round_one_without(g, silent={2})
    clock.now += 20.0                         # far past round_timeout, within the grace
    assert g.close_round(lambda: True, lambda: []) is None and g.ending is None
    g.round.add(2, None)                      # it answers after all: the round goes on
    kind, gathered = g.close_round(lambda: True, lambda: [])
    assert kind == ROUND_GATHERED and gathered.round == 1 and g.ending is None


def test_a_late_live_module_is_declared_unresponsive_after_the_grace():
    g, clock = _gathered()
    g.alive_grace = 30.0
    _round_one_without(g, silent={2})
    clock.now += 30.5
    assert g.close_round(lambda: True, lambda: [4]) is None and g.ending is None
    clock.now += 0.6                          # round_timeout 1 s + alive_grace 30 s are over
    g.close_round(lambda: True, lambda: [4])  # a lost module that did answer is not blamed
    assert not g.ending.success and g.ending.unresponsive == [2]
    assert 'alive_grace' in g.ending.message
