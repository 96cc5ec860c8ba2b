"""Admissibility (Walter-Welch-Amato Sec. V): worked examples, Theorems 1-2 against brute force,
refusals."""

import random

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import (C10, C11, check_admissible,
                                                definition3_violation)
from orienter_nodes.swarm.controller import goal_ordering
from orienter_nodes.swarm.canonical import validate_goal
from orienter_nodes.swarm.goals import band_goal, default_goal, random_admissible_goal, random_goal
from orienter_nodes.swarm.heuristics import HEURISTICS
from support import brute_force_admissible

EX6 = [(0, 0), (1, -1), (2, -1), (2, -2), (3, -1), (3, -2), (4, -1)]
EX7 = sorted(set(EX6) - {(2, -1)} | {(1, -2)})


@pytest.mark.parametrize('goal, path', [
    ([(k, -k) for k in range(6)], [(1, -1), (2, -2), (3, -3), (4, -4), (5, -5)]),
    ([(0, 0), (0, -1), (0, -2), (1, -3), (2, -4), (3, -5)],
     [(0, -1), (0, -2), (1, -3), (2, -4), (3, -5)]),
    ([(0, 0), (1, -1), (2, -1), (3, -2), (4, -2), (5, -3)],
     [(1, -1), (2, -1), (3, -2), (4, -2), (5, -3)]),
    ([(0, 0), (0, -1), (1, -1), (1, -2), (2, -2), (2, -3)], [(1, -1), (2, -2)]),
])
def test_worked_example_paths(goal, path):
    result = check_admissible(goal)
    assert result.admissible and list(result.substrate) == path
    assert result.path[:2] == (C10, C11)


def test_example_4_south_list_and_example_9_lists():
    assert goal_ordering(frozenset([(0, 0), (0, -1), (1, -1), (1, -2), (2, -2), (2, -3)])).south \
        == ((2, -3), (1, -2), (0, -1))
    ordering = goal_ordering(frozenset(default_goal()))
    assert ordering.path == ((1, -1), (2, -2), (3, -2), (4, -3), (5, -4), (6, -4))
    assert ordering.north == ((4, -2), (3, -1))
    assert ordering.south == ((4, -4), (2, -3), (0, -1))


def test_example_6_case_3_removes_p_even_with_se_first():
    result = check_admissible(EX6, heuristic='prefer_se')
    assert result.substrate == ((1, -1), (2, -1), (3, -1), (4, -1))
    assert goal_ordering(frozenset(EX6)).south == ((3, -2), (2, -2))


@pytest.mark.parametrize('goal, case, offending', [
    ([(k, 0) for k in range(6)], 'case1', '(1, 0)'),
    (EX7, 'case2', 'B=(2, -1)'),
    ([(0, 0), (1, -1), (2, -1), (2, 0), (3, -1)], 'case1', '(2, 0)'),
])
def test_inadmissible_examples_say_which_case_and_where(goal, case, offending):
    result = check_admissible(goal)
    assert not result.admissible and not result.path
    assert result.refusal.case == case and result.refusal.cell == C10
    assert offending in result.refusal.message()


def test_noncontiguous_column_is_condition_1():
    goal = [(0, 0), (1, -1), (2, -2), (2, -3), (2, -4), (3, -4), (3, -2), (4, -5)]
    result = check_admissible(goal)
    assert not result.admissible and result.refusal.case == 'condition1'
    assert result.refusal.cell == (3, -3)


def test_find_path_succeeds_exactly_when_brute_force_finds_an_admissible_path():
    """Theorems 1 and 2 on 4000 random small goals, for every heuristic."""
    rng = random.Random(2024)
    counts = {True: 0, False: 0}
    for _ in range(4000):
        n = rng.randint(3, 16)
        goal = random_goal(n, rng)
        expected = brute_force_admissible(goal, n)
        counts[expected] += 1
        for name in HEURISTICS:
            result = check_admissible(goal, n, name)
            assert result.admissible == expected, (sorted(goal), name)
            if expected:
                assert definition3_violation(result.path, goal, n) is None
    assert counts[True] > 400 and counts[False] > 400


def test_every_goal_cell_is_on_exactly_one_list():
    rng = random.Random(3)
    for _ in range(200):
        goal = random_admissible_goal(rng.randint(2, 40), rng)
        ordering = goal_ordering(goal)
        listed = ordering.path + ordering.north + ordering.south + (C11,)
        assert sorted(listed) == sorted(goal)


def test_band_goals_are_admissible_for_every_heuristic():
    rng = random.Random(8)
    for n in (2, 3, 7, 25, 120, 600):
        goal = band_goal(n, rng)
        assert len(goal) == n
        for name in HEURISTICS:
            assert check_admissible(goal, n, name).admissible


def test_default_goal_is_admissible_and_12_to_20_modules():
    goal = default_goal()
    assert 12 <= len(goal) <= 20 and check_admissible(goal).admissible


@pytest.mark.parametrize('goal, n, fragment', [
    ([(0, 0), (1, -1), (1, -1)], 3, 'duplicate goal cells (1, -1)'),
    ([(0, 0), (1, -1), (3, -3)], 3, 'disconnected: (3, -3)'),
    ([(0, 0), (1, -1)], 3, 'has 2 distinct cells but there are 3 modules'),
    ([(0, 0), (0, 1), (1, -1)], 3, '(0, 1) overlap the chain'),
    ([(0, 0), (0, 2), (1, -1), (1, 0)], 4, '(0, 2) overlap the chain'),
    ([(0, 0), (-1, 0), (1, -1)], 3, 'west of or north of the chain'),
    ([(1, -1), (2, -2), (3, -3)], 3, 'does not contain the touching cell'),
    ([(0, 0), 'ab'], 2, 'pair of integers'),
])
def test_malformed_goals_are_refused_with_reasons(goal, n, fragment):
    with pytest.raises(InputError) as info:
        validate_goal(goal, n)
    assert fragment in str(info.value)
    with pytest.raises(InputError):
        check_admissible(goal, n)


def test_unknown_heuristic_and_bad_sizes_are_refused():
    with pytest.raises(InputError, match='known heuristics'):
        check_admissible(default_goal(), heuristic='nope')
    with pytest.raises(InputError, match='allowed are 2'):
        validate_goal([(0, 0)])
