"""Placement normalisation by a lattice symmetry (Walter-Welch-Amato Sec. V-A) and mapping back."""

import random

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.goals import default_goal, random_admissible_goal
from orienter_nodes.swarm.lattice import OFFSETS, lattice_distance, neighbour
from orienter_nodes.swarm.placement import Placement, _mirror, _rotate, normalise
from orienter_nodes.swarm.simulate import simulate


def _symmetries():
    for turns in range(6):
        for mirrored in (False, True):
            yield turns, mirrored


def _place(cells, origin, turns, mirrored):
    """An independent forward map: mirror, rotate, translate (user = placed canonical)."""
    out = []
    for c in cells:
        c = _mirror(c) if mirrored else c
        c = _rotate(c, turns)
        out.append((c[0] + origin[0], c[1] + origin[1]))
    return out


def test_the_twelve_symmetries_preserve_lattice_distance():
    a, b = (2, -1), (-3, 4)
    images = set()
    for turns, mirrored in _symmetries():
        pa, pb = _place([a, b], (0, 0), turns, mirrored)
        assert lattice_distance(pa, pb) == lattice_distance(a, b)
        images.add(tuple(_place(OFFSETS, (0, 0), turns, mirrored)))
    assert len(images) == 12


@pytest.mark.parametrize('turns, mirrored', list(_symmetries()))
def test_round_trip_for_every_symmetry(turns, mirrored):
    goal = list(default_goal())
    n = len(goal)
    origin = (7, -3)
    user_chain = _place(chain_cells(n), origin, turns, mirrored)
    user_goal = _place(goal, origin, turns, mirrored)
    placement, canonical = normalise(reversed(user_chain), user_goal)
    assert sorted(canonical) == sorted(goal)
    for c in user_goal + user_chain:
        assert placement.to_user(placement.to_canonical(c)) == c
    for k in range(6):
        # a canonical step in direction k is a user step in direction_to_user(k)
        c = (1, -1)
        assert placement.to_user(neighbour(c, k)) == neighbour(placement.to_user(c),
                                                                placement.direction_to_user(k))


def test_simulated_moves_map_back_to_legal_user_frame_moves():
    rng = random.Random(1)
    goal = sorted(random_admissible_goal(10, rng))
    origin, turns, mirrored = (-4, 9), 4, True
    user_goal = _place(goal, origin, turns, mirrored)
    placement, canonical = normalise(_place(chain_cells(10), origin, turns, mirrored), user_goal)
    user_cells = {i: c for i, c in enumerate(_place(chain_cells(10), origin, turns, mirrored))}

    def progress(report, world):
        for move in report.accepted:
            user = placement.move_to_user(move)
            cell = user_cells[move.module_id]
            assert lattice_distance(cell, user.pivot) == 1
            user_cells[move.module_id] = neighbour(cell, user.direction)
    result = simulate(canonical, progress=progress)
    assert result.complete and sorted(user_cells.values()) == sorted(user_goal)


@pytest.mark.parametrize('chain, goal, fragment', [
    ([(0, 0), (0, 1), (1, 1)], [(0, 0), (1, -1), (2, -2)], 'not straight'),
    ([(0, 0), (0, 1), (0, 2)], [(0, 1), (1, 0), (1, -1)], 'not an end'),
    ([(0, 0), (0, 1), (0, 2)], [(1, -1), (2, -2), (3, -3)], 'does not touch'),
    ([(0, 0), (0, 1), (0, 2)], [(0, 0), (0, 1), (1, -1)], 'overlaps in 2 cells'),
    ([(0, 0), (0, 1), (0, 2)], [(0, 0), (1, -1), (-1, 0)], 'both sides'),
    ([(0, 0), (0, 1)], [(0, 0), (0, 3)], 'beyond'),
])
def test_unplaceable_goals_are_refused_with_a_reason(chain, goal, fragment):
    with pytest.raises(InputError, match=fragment):
        normalise(chain, goal)


def test_goal_touching_the_north_end_is_mapped_by_a_mirror():
    chain = [(0, y) for y in range(4)]
    goal = [(0, 3), (1, 3), (2, 3), (3, 3)]        # an east-pointing chain from the north end
    placement, canonical = normalise(chain, goal)
    # the half turn would put the goal west; the mirror (x, y) -> (x, -x-y) puts it east
    assert placement == Placement((0, 3), 0, True)
    assert placement.to_canonical((0, 2)) == (0, 1)
    assert list(canonical) == [(0, 0), (1, -1), (2, -2), (3, -3)]
