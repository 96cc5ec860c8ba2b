"""The core run object: outcomes, stopping rules, move log in the caller's frame, gathering."""

import random

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.controller import ModuleController, Move
from orienter_nodes.swarm.goals import default_goal, random_admissible_goal
from orienter_nodes.swarm.lattice import SE, SW
from orienter_nodes.swarm.placed_goal import prepare_goal
from orienter_nodes.swarm.placement import _mirror, _rotate
from orienter_nodes.swarm.run import (COMPLETE, ROUND_LIMIT, STALLED, ReconfigurationRun,
                                      RoundIntents, default_round_limit, replay_frames)
from orienter_nodes.swarm.simulate import simulate

EX1 = [(k, -k) for k in range(6)]


def _drive(run, heuristic='prefer_se'):
    """Ask every module's controller every round, as the ROS world does, until the run ends."""
    controllers = [ModuleController(i, c, run.goal, run.n, heuristic)
                   for i, c in enumerate(run.start)]
    while run.outcome is None:
        r = run.round + 1
        run.step({i: ctrl.decide(r, *run.sensing(i)) for i, ctrl in enumerate(controllers)})
    return run


@pytest.mark.parametrize('goal, rounds, moves', [
    (EX1, 22, 30),
    ([(0, 0), (0, -1), (1, -1), (1, -2), (2, -2), (2, -3)], 19, 27),
    ([(0, 0), (1, -1), (2, -1), (2, -2), (3, -1), (3, -2), (4, -1)], 25, 37),
    (list(default_goal()), 37, 102),
])
def test_run_completes_worked_examples_with_the_regression_counts(goal, rounds, moves):
    run = _drive(ReconfigurationRun(goal))
    assert run.outcome == COMPLETE
    assert (run.round, run.world.moves, run.world.violations) == (rounds, moves, 0)
    assert sorted(run.final_cells()) == sorted(goal)
    assert run.message() == f'goal reached in {rounds} rounds, {moves} moves, 0 violations'
    assert run.message(0.5) == f'goal reached in {rounds} rounds, {moves} moves, 0 violations ' \
                               '(0.50 s)'
    core = simulate(goal)
    assert (core.outcome, core.rounds, core.moves) == (COMPLETE, rounds, moves)


def test_completion_wins_over_the_round_limit_in_the_same_round():
    run = _drive(ReconfigurationRun(EX1, max_rounds=22))
    assert run.outcome == COMPLETE and run.round == 22
    assert simulate(EX1, max_rounds=22).outcome == COMPLETE


def test_round_limit_ends_the_run_and_no_round_follows():
    run = _drive(ReconfigurationRun(EX1, max_rounds=5))
    assert run.outcome == ROUND_LIMIT and run.round == 5
    assert run.message() == 'round limit 5 reached before the goal'
    with pytest.raises(RuntimeError, match='round limit'):
        run.step({})
    core = simulate(EX1, max_rounds=5)
    assert (core.outcome, core.rounds, core.complete, core.stalled) == \
        (ROUND_LIMIT, 5, False, False)


def test_rounds_without_a_move_stall_the_run():
    run = ReconfigurationRun(EX1, stall_rounds=3)
    for _ in range(3):
        assert run.outcome is None
        run.step({i: None for i in range(run.n)})
    assert run.outcome == STALLED and run.world.stalled
    assert run.message() == 'stalled: no move for 3 rounds at round 3 (1/6 goal cells filled)'
    with pytest.raises(RuntimeError, match='stalled'):
        run.step({})


def test_default_and_bad_round_limits():
    assert ReconfigurationRun(EX1).max_rounds == default_round_limit(6) == 220
    with pytest.raises(InputError, match='at least 1'):
        ReconfigurationRun(EX1, max_rounds=0)
    with pytest.raises(InputError, match='at least 1'):
        simulate(EX1, max_rounds=0)


def test_extra_intents_are_rejected_and_counted():
    run = ReconfigurationRun(EX1)
    top = run.n - 1
    report = run.step({top: Move(top, SE, (0, top - 1))},
                      [Move(top, SW, (0, top - 1)), Move(99, SE, (0, 0))])
    assert [m.module_id for m in report.accepted] == [top]
    assert sorted(v.reason for v in report.rejected) == [
        'second intent of one module in a round', 'unknown module']
    assert run.world.violations == 2


def _place(cells, origin, turns, mirrored):
    placed = []
    for c in cells:
        c = _rotate(_mirror(c) if mirrored else c, turns)
        placed.append((c[0] + origin[0], c[1] + origin[1]))
    return placed


@pytest.mark.parametrize('seed, turns, mirrored', [(1, 0, False), (2, 4, True), (3, 1, False)])
def test_move_log_in_the_callers_frame_is_what_simulate_reports(seed, turns, mirrored):
    canonical = sorted(random_admissible_goal(12, random.Random(seed)))
    origin = (3, -7)
    user_goal = _place(canonical, origin, turns, mirrored)
    user_chain = _place(chain_cells(12), origin, turns, mirrored)
    prepared = prepare_goal(user_goal, user_chain)
    run = _drive(ReconfigurationRun(prepared.goal, placement=prepared.placement, log_moves=True))
    core = simulate(prepared.goal, record=True, poll_all=True)     # modules in id order too
    log = run.move_log()
    assert log == [(r, prepared.placement.move_to_user(m)) for r, m in core.accepted_moves]
    assert len(log) == core.moves == run.world.moves
    frames = replay_frames(user_chain, [(r, m.module_id, m.direction) for r, m in log], run.round)
    assert list(frames[-1]) == run.final_cells()
    assert sorted(run.final_cells()) == sorted(user_goal)
    # in its own (canonical) frame the run's log and frames are simulate's
    plain = _drive(ReconfigurationRun(prepared.goal, log_moves=True))
    assert plain.move_log() == core.accepted_moves
    assert replay_frames(chain_cells(12), [(r, m.module_id, m.direction)
                                           for r, m in plain.move_log()], plain.round) \
        == core.frames


def test_a_run_without_a_move_log_says_so():
    run = _drive(ReconfigurationRun(EX1))
    with pytest.raises(RuntimeError, match='log_moves'):
        run.move_log()
    assert simulate(EX1).accepted_moves == []


def test_round_intents_file_one_intent_per_module():
    gathered = RoundIntents(3, n=3, timeout=60.0)
    assert not gathered.add(0, 'a') and not gathered.add(0, 'again') and not gathered.add(7, 'x')
    assert gathered.missing() == [1, 2] and gathered.extra == ['again', 'x']
    assert not gathered.add(2, 'c') and gathered.add(1, 'b') and gathered.complete
    assert gathered.intents == {0: 'a', 2: 'c', 1: 'b'} and not gathered.overdue()
    assert RoundIntents(1, n=2, timeout=-1.0).overdue()
