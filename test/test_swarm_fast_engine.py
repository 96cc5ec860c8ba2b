"""The fast core engine against the reference simulation (Walter-Welch-Amato Secs. IV-B, VI-B):
the same accepted moves round by round and module by module, the same violations and outcome."""

import random

import numpy as np
import pytest

from orienter_nodes.swarm.controller import InadmissibleGoal, rotation_choice
from orienter_nodes.swarm.fast_engine import FREE, PIVOT, SWEPT, FastSwarm, simulate_fast
from orienter_nodes.swarm.goals import band_goal, random_admissible_goal
from orienter_nodes.swarm.heuristics import HEURISTICS
from orienter_nodes.swarm.lattice import DIRECTION_COUNT
from orienter_nodes.swarm.rules import FULL_MASK, has_contact
from orienter_nodes.swarm.simulate import simulate

from support import admissible_random_goals

DIFFERENTIAL_GOALS = 500
MAX_N = 200
GOAL_TRIES = 30


def _by_round_and_module(moves):
    return sorted(moves, key=lambda item: (item[0], item[1].module_id))


def _assert_same_run(goal, heuristic, **kwargs):
    reference = simulate(goal, heuristic, record=True, **kwargs)
    fast = simulate_fast(goal, heuristic, record=True, **kwargs)
    assert fast.accepted_moves == _by_round_and_module(reference.accepted_moves)
    assert (fast.rounds, fast.moves, fast.violations, fast.outcome, fast.max_idle_streak,
            fast.max_movers) == (reference.rounds, reference.moves, reference.violations,
                                 reference.outcome, reference.max_idle_streak,
                                 reference.max_movers)
    assert sorted(fast.violation_reasons) == sorted(reference.violation_reasons)
    assert fast.frames[-1] == reference.frames[-1]
    return reference


@pytest.mark.slow
def test_fast_engine_moves_equal_the_reference_on_random_admissible_goals():
    """500 goals of 2..200 modules, every heuristic; n = 2 + 198 u^4 (u uniform) keeps the
    reference's cost (about n^2.3) to about a minute while one run in 20 has n > 100.  Large
    random goals are rarely admissible, so after a few tries the generator gives a band goal."""
    rng = random.Random(2024)
    sizes = []
    for k in range(DIFFERENTIAL_GOALS):
        n = 2 + round((MAX_N - 2) * rng.random() ** 4)
        heuristic = sorted(HEURISTICS)[k % len(HEURISTICS)]
        goal = random_admissible_goal(n, rng, heuristic, tries=GOAL_TRIES)
        reference = _assert_same_run(goal, heuristic)
        assert reference.complete and reference.violations == 0
        sizes.append(n)
    assert sum(n > 100 for n in sizes) > DIFFERENTIAL_GOALS // 25 and len(set(sizes)) > 50


def test_fast_engine_follows_a_changed_rule_violations_and_stalls_included(monkeypatch):
    """With delay 1 instead of 2 (1-unidirectional) runs see violations or stalls; the fast
    engine takes the delays from ``module_plan`` and makes the very same mistakes."""
    import orienter_nodes.swarm.controller as controller
    monkeypatch.setattr(controller, 'UNIDIRECTIONAL_DELAY', 1)
    failures = 0
    for goal in admissible_random_goals(random.Random(7), 60):
        reference = _assert_same_run(goal, 'prefer_se', max_rounds=40 * len(goal))
        failures += reference.violations > 0 or not reference.complete
    assert failures > 0


def test_fast_engine_renumbers_cells_when_a_module_leaves_the_numbered_margin():
    goal = band_goal(40, random.Random(3))
    reference = simulate(goal, record=True)
    swarm = FastSwarm(goal, margin=0, log_moves=True)
    sizes = {swarm.index.size}
    while swarm.outcome is None:
        swarm.step()
        sizes.add(swarm.index.size)
    assert len(sizes) > 1                                  # it grew at least once
    assert swarm.move_log() == _by_round_and_module(reference.accepted_moves)
    assert swarm.outcome == reference.outcome


def test_rule_tables_are_the_rule_and_propose_only_statically_legal_rotations():
    for sense in range(2):
        for previous in range(-1, DIRECTION_COUNT):
            for mask in range(FULL_MASK + 1):
                choice = rotation_choice(mask, None if previous < 0 else previous, sense)
                pivot = PIVOT[sense, previous + 1, mask]
                assert pivot == (-1 if choice is None else choice)
                if pivot >= 0:
                    c1, c2 = SWEPT[sense, pivot]
                    assert has_contact(mask, pivot)
                    assert not has_contact(mask, c1) and not has_contact(mask, c2)
    assert FREE.sum() == 6 * 5 + 1                       # one arc: 6 starts x 5 lengths + all six


def test_fast_engine_memory_is_linear_in_n():
    """Numbered cells (the occupancy arrays' length) per module stay bounded as n grows."""
    ratios = []
    for n in (100, 1000, 4000):
        swarm = FastSwarm(band_goal(n, random.Random(n)))
        ratios.append(swarm.index.size / n)
        assert all(array.nbytes <= 64 * swarm.index.size for array in
                   (swarm.occupant, swarm.contacts, swarm.is_goal, swarm.pos, swarm.phase))
    assert max(ratios) < 20 and ratios[-1] <= ratios[0] * 1.5


def test_fast_engine_refuses_what_the_reference_refuses():
    with pytest.raises(InadmissibleGoal) as info:
        FastSwarm([(k, 0) for k in range(6)])
    assert info.value.refusal.case == 'case1'
    swarm = FastSwarm(band_goal(30, random.Random(1)), max_rounds=5)
    while swarm.outcome is None:
        swarm.step()
    assert swarm.outcome == 'round limit' and swarm.round == 5
    with pytest.raises(RuntimeError, match='over'):
        swarm.step()
    assert np.array_equal(np.sort(swarm.pos), np.unique(swarm.pos))     # one module per cell
