"""Every admissible goal is reconfigured: Condition 1 along the three lattice axes and the chain
turned about its touching end (Walter-Welch-Amato Sec. V-A, V-B), against a brute-force oracle
over every connected goal of up to 7 cells."""

import random

import pytest

from orienter_nodes.swarm.admissibility import CASES, definition3_violation
from orienter_nodes.swarm.goals import random_admissible_goal
from orienter_nodes.swarm.lattice import OFFSETS, neighbours
from orienter_nodes.swarm.orientation import (DIRECTION_NAMES, chain_orientations,
                                              condition1_gaps, orientation_name, straight_chain)
from orienter_nodes.swarm.placed_goal import (INVALID_GOAL, PLACEMENT, GoalRefused,
                                              prepare_goal)
from orienter_nodes.swarm.run import ReconfigurationRun
from orienter_nodes.swarm.simulate import simulate

from support import brute_force_admissible

MAX_ORACLE_N = 7
#: Refusal cases outside the admissibility check, and how their messages begin.
OTHER_CASES = {INVALID_GOAL: 'invalid goal', PLACEMENT: 'cannot place the goal'}


def _connected_goals(max_n):
    """Every connected set of 2..max_n cells containing (0, 0), each once (grown cell by cell)."""
    level = {frozenset([(0, 0)])}
    for _ in range(max_n - 1):
        level = {shape | {c} for shape in level for cell in shape for c in neighbours(cell)
                 if c not in shape}
        yield from level


def _rotate(cell):
    x, y = cell
    return (-y, x + y)


def _symmetries():
    """The 12 point symmetries of the lattice as functions, written independently of
    ``placement``: rotations by 60 degrees, after an optional mirror across the N-S axis."""
    for mirrored in (False, True):
        for turns in range(6):
            def apply(cell, turns=turns, mirrored=mirrored):
                x, y = cell
                cell = (-x, x + y) if mirrored else cell
                for _ in range(turns):
                    cell = _rotate(cell)
                return cell
            yield apply


def _oracle_admits(goal, direction):
    """Does the chain from (0, 0) in ``direction`` admit ``goal``?  Some symmetry turns the
    chain north and puts the goal east of it (Sec. V-A), every column is contiguous and an
    admissible substrate path exists (Def. 4, by search)."""
    n = len(goal)
    chain = straight_chain((0, 0), direction, n)
    if set(chain) & goal != {(0, 0)}:
        return False
    for apply in _symmetries():
        if apply(OFFSETS[direction]) != (0, 1):
            continue
        placed = frozenset(apply(c) for c in goal)
        if any(x < 0 or (x == 0 and y > 0) for x, y in placed):
            continue
        columns = {}
        for x, y in placed:
            columns.setdefault(x, []).append(y)
        if all(max(ys) - min(ys) + 1 == len(ys) for ys in columns.values()) and \
                brute_force_admissible(placed, n):
            return True
    return False


@pytest.mark.slow
def test_every_goal_some_chain_orientation_admits_is_accepted_and_refusals_name_their_case():
    counts = {'given': 0, 'reoriented': 0, 'refused': 0}
    cases = set()
    for goal in _connected_goals(MAX_ORACLE_N):
        admitting = {d for d in range(6) if _oracle_admits(goal, d)}
        try:
            prepared = prepare_goal(sorted(goal), admissible_only=False)
        except GoalRefused as exc:
            assert not admitting, (sorted(goal), str(exc))
            assert str(exc).startswith(OTHER_CASES[exc.case])
            counts['refused'] += 1
            cases.add(exc.case)
            continue
        result = prepared.admissibility
        if not result.admissible:
            assert not admitting, (sorted(goal), prepared.refusal_message())
            assert CASES[result.refusal.case] in prepared.refusal_message()
            counts['refused'] += 1
            cases.add(result.refusal.case)
            continue
        direction = DIRECTION_NAMES.index(prepared.orientation.split()[0])
        assert direction in admitting, sorted(goal)
        assert prepared.reoriented == (direction != 1)
        assert prepared.reoriented == (1 not in admitting)          # the given chain runs N
        assert definition3_violation(result.path, prepared.goal, len(goal)) is None
        counts['reoriented' if prepared.reoriented else 'given'] += 1
    assert min(counts.values()) > 1000, counts
    assert {'condition1', 'case1', INVALID_GOAL}.issubset(cases), cases


def test_a_goal_admissible_only_for_another_orientation_is_reconfigured_from_it():
    """A straight goal running NE from c11 is refused for the N chain (Case 1: the last south
    segment of I has (1, 0) on its x, y, z diagonal) but admitted for a turned chain."""
    goal = [(k, 0) for k in range(6)]
    prepared = prepare_goal(goal)
    assert prepared.reoriented and prepared.chain[0] == (0, 0)
    assert 'reoriented' in prepared.orientation_message()
    assert set(prepared.chain) & set(goal) == {(0, 0)}
    run = ReconfigurationRun(prepared.goal, placement=prepared.placement, log_moves=True)
    assert [run.placement.to_user(c) for c in run.start] == list(prepared.chain)
    result = simulate(prepared.goal, record=True)
    assert result.complete and result.violations == 0
    assert sorted(prepared.placement.to_user(c) for c in result.frames[-1]) == sorted(goal)
    assert [prepared.placement.to_user(c) for c in result.frames[0]] == list(prepared.chain)


def test_admissible_goals_keep_the_given_chain_in_any_placement():
    rng = random.Random(4)
    for _ in range(30):
        goal = random_admissible_goal(rng.randint(2, 30), rng)
        prepared = prepare_goal(goal)
        assert not prepared.reoriented and prepared.orientation == 'N from (0, 0)'


def test_condition1_is_scanned_along_the_three_axes():
    ring = {(1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)}      # a hexagon around (0, 0)
    gaps = condition1_gaps(ring)
    assert all(gap is not None for gap in gaps.values())
    assert gaps['N-S'] == (0, 0) and gaps['NE-SW'] == (0, 0) and gaps['NW-SE'] == (0, 0)
    line = {(k, 0) for k in range(5)}
    assert condition1_gaps(line) == {'N-S': None, 'NE-SW': None, 'NW-SE': None}
    assert condition1_gaps(line - {(2, 0)})['NE-SW'] == (2, 0)


def test_chain_orientations_turn_about_the_touching_end_given_first():
    chain = [(0, k) for k in range(4)]
    goal = [(0, 0), (1, -1)]
    chains = chain_orientations(chain, goal)
    assert chains[0] == tuple(chain) and len(chains) == 6
    assert {c[0] for c in chains} == {(0, 0)} and len({frozenset(c) for c in chains}) == 6
    assert orientation_name(chains[1], goal) == 'NE from (0, 0)'
    assert chain_orientations([(0, 0), (1, 1), (2, 2)], goal) == [((0, 0), (1, 1), (2, 2))]
