"""Core reconfiguration (Walter-Welch-Amato Sec. VI): zero violations, zero stalls, refusals
before moving."""

import random

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import check_admissible
from orienter_nodes.swarm.controller import (CCW, CW, InadmissibleGoal, ModuleController, Move,
                                             goal_ordering, module_plan)
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.goals import band_goal, default_goal, random_goal
from orienter_nodes.swarm.heuristics import HEURISTICS
from orienter_nodes.swarm.lattice import SE, SW
from orienter_nodes.swarm.render import ascii_frame, contact_sheet
from orienter_nodes.swarm.simulate import simulate
from orienter_nodes.swarm.world import World

from support import admissible_random_goals

EX1 = [(k, -k) for k in range(6)]


def _assert_clean(result):
    assert result.complete, result.outcome
    assert result.violations == 0 and not result.stalled
    assert result.max_idle_streak <= 2          # at most the longest delay


@pytest.mark.parametrize('goal, rounds, moves', [
    (EX1, 22, 30),
    ([(0, 0), (0, -1), (0, -2), (1, -3), (2, -4), (3, -5)], 22, 32),
    ([(0, 0), (1, -1), (2, -1), (3, -2), (4, -2), (5, -3)], 22, 28),
    ([(0, 0), (0, -1), (1, -1), (1, -2), (2, -2), (2, -3)], 19, 27),
    ([(0, 0), (1, -1), (2, -1), (2, -2), (3, -1), (3, -2), (4, -1)], 25, 37),
    (list(default_goal()), 37, 102),
])
def test_worked_examples_reach_the_goal_with_the_regression_counts(goal, rounds, moves):
    """Regression values of an independent reconstruction of Sec. VI with the same timing
    conventions (free at the start of a round, first move after the delay), not the paper's."""
    result = simulate(goal, record=True)
    _assert_clean(result)
    assert sorted(result.frames[-1]) == sorted(goal)
    assert (result.rounds, result.moves) == (rounds, moves)


def test_example_1_start_and_arrival_rounds():
    starts, arrivals = {}, {}

    def progress(report, world):
        for move in report.accepted:
            starts.setdefault(move.module_id, report.round)
            if world.position[move.module_id] in EX1:
                arrivals[move.module_id] = report.round
    simulate(EX1, progress=progress)
    assert sorted(starts.values()) == [1, 5, 9, 13, 17]
    assert sorted(arrivals.values()) == [6, 10, 14, 18, 22]


def test_module_plans_of_example_9():
    ordering = goal_ordering(frozenset(default_goal()))
    plans = [module_plan(p, ordering, 12) for p in range(1, 13)]
    assert [p.delay for p in plans[:6]] == [0, 2, 2, 2, 2, 2]
    assert all(p.sense == CW for p in plans[:6])
    assert [(p.target, p.sense, p.delay) for p in plans[6:11]] == [
        ((4, -4), CCW, 0), ((4, -2), CW, 1), ((2, -3), CCW, 0), ((3, -1), CW, 1),
        ((0, -1), CCW, 2)]
    assert plans[11].target == (0, 0)


def test_random_admissible_goals_reconfigure_with_every_heuristic():
    rng = random.Random(77)
    done = 0
    while done < 300:
        n = rng.randint(3, 24)
        goal = random_goal(n, rng)
        if not check_admissible(goal, n).admissible:
            continue
        done += 1
        for name in HEURISTICS:
            result = simulate(goal, name)
            _assert_clean(result)


def test_event_driven_run_equals_polling_every_module():
    rng = random.Random(5)
    checked = 0
    while checked < 15:
        goal = random_goal(rng.randint(5, 20), rng)
        if not check_admissible(goal).admissible:
            continue
        checked += 1
        a = simulate(goal, record=True)
        b = simulate(goal, record=True, poll_all=True)
        assert a.frames == b.frames


def test_inadmissible_goal_is_refused_before_any_module_moves():
    rounds = []
    with pytest.raises(InadmissibleGoal) as info:
        simulate([(k, 0) for k in range(6)], progress=lambda r, w: rounds.append(r))
    assert rounds == [] and info.value.refusal.case == 'case1'
    with pytest.raises(InputError, match='duplicate'):
        simulate([(0, 0), (1, -1), (1, -1)])


def test_world_rejects_and_counts_illegal_moves():
    world = World(dict(enumerate(chain_cells(4))), goal=None)
    top, below = 3, 2
    report = world.step([
        Move(top, SE, (0, 2)),          # legal on its own, but its pivot moves too
        Move(below, SE, (0, 1)),        # legal on its own, but its pivot (module 1) moves
        Move(9, SE, (0, 0)),            # unknown module
        Move(1, SW, (0, 0)),            # C2 (-1, 2) empty, C1 (-1, 1): legal
    ])
    reasons = sorted(v.reason for v in report.rejected)
    assert 'unknown module' in reasons
    assert 'the pivot module moves in the same round' in reasons
    assert world.violations == len(report.rejected) == 3
    assert [m.module_id for m in report.accepted] == [1]
    assert world.position[1] == (-1, 1)


def test_two_modules_entering_one_cell_are_both_rejected():
    world = World({0: (0, 0), 1: (2, -1), 2: (1, -1)}, goal=None)
    report = world.step([Move(0, 0, (1, -1)), Move(1, 2, (1, -1))])   # both into (1, 0)
    assert world.violations == 2 and not report.accepted
    assert {v.reason for v in report.rejected} == {'another module enters the same cell'}


def test_world_detects_a_stall():
    world = World(dict(enumerate(chain_cells(3))), goal=[(0, 0), (1, -1), (2, -2)],
                  stall_rounds=3)
    for _ in range(3):
        report = world.step([])
    assert report.stalled and not report.complete


def test_controller_inputs_are_validated():
    with pytest.raises(InputError, match='not a cell of the chain'):
        ModuleController(0, (1, 1), EX1, 6)
    with pytest.raises(InputError, match='n is 5'):
        ModuleController(0, (0, 1), EX1, 5)


def test_rendering_ascii_and_contact_sheet(tmp_path):
    result = simulate(EX1, record=True)
    text = ascii_frame(result.frames[-1], EX1)
    assert text.count('#') == 6 and 'o' not in text
    start = ascii_frame(result.frames[0], EX1)
    assert start.count('o') == 5 and start.count('.') == 5 and start.count('#') == 1
    path = contact_sheet(result.frames, EX1, tmp_path / 'sheet.png')
    assert path.stat().st_size > 1000


def test_large_band_goal_reconfigures_cleanly():
    goal = band_goal(150, random.Random(4))
    _assert_clean(simulate(goal))


def test_the_checks_can_fail_one_unidirectional_ablation(monkeypatch):
    """With delay 1 instead of 2 (1-unidirectional, Sec. VI-B pattern 3) the world sees
    violations or stalls: the two empty cells between movers are needed."""
    import orienter_nodes.swarm.controller as controller
    monkeypatch.setattr(controller, 'UNIDIRECTIONAL_DELAY', 1)
    failures = 0
    for goal in admissible_random_goals(random.Random(7), 150):
        result = simulate(goal, max_rounds=40 * len(goal))
        failures += result.violations > 0 or not result.complete
    assert failures > 0
