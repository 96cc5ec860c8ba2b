"""Lattice distance, neighbours and the movement rules (Walter-Welch-Amato Sec. IV)."""

from collections import deque

import pytest
from hypothesis import given, strategies as st

from orienter_nodes.swarm.lattice import (N, NE, NW, OFFSETS, S, SE, SW, cartesian,
                                          direction_between, lattice_distance, neighbour,
                                          neighbours)
from orienter_nodes.swarm.rules import (CCW, CW, arc_count, arc_end, contact_mask, is_trapped,
                                        rotation_of, static_violation, swept_directions)

coord = st.integers(-20, 20)
cells = st.tuples(coord, coord)


@pytest.mark.parametrize('c2, expected', [((1, 1), 2), ((1, -1), 1), ((3, 0), 3),
                                          ((-1, 2), 2), ((0, 0), 0)])
def test_lattice_distance_oracles(c2, expected):
    assert lattice_distance((0, 0), c2) == expected


def test_distance_one_exactly_for_the_six_neighbours():
    ring = {(dx, dy) for dx in range(-3, 4) for dy in range(-3, 4)
            if lattice_distance((0, 0), (dx, dy)) == 1}
    assert ring == {(1, 0), (-1, 0), (0, 1), (0, -1), (1, -1), (-1, 1)}
    assert set(neighbours((0, 0))) == ring


def test_distance_equals_breadth_first_hops_within_radius_5():
    dist = {(0, 0): 0}
    queue = deque([(0, 0)])
    while queue:
        c = queue.popleft()
        for nb in neighbours(c):
            if nb not in dist and max(abs(nb[0]), abs(nb[1])) <= 8:
                dist[nb] = dist[c] + 1
                queue.append(nb)
    checked = 0
    for c, d in dist.items():
        if d <= 5:
            assert lattice_distance((0, 0), c) == d
            checked += 1
    assert checked == 1 + 3 * 5 * 6


@given(cells, cells, cells)
def test_lattice_distance_is_a_metric(a, b, c):
    assert lattice_distance(a, b) == lattice_distance(b, a)
    assert lattice_distance(a, c) <= lattice_distance(a, b) + lattice_distance(b, c)
    assert (lattice_distance(a, b) == 0) == (a == b)


def test_compass_directions_and_cartesian_embedding():
    assert [OFFSETS[k] for k in (NE, N, NW, SW, S, SE)] == [
        (1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)]
    for k in range(6):
        x, y = cartesian(neighbour((0, 0), k))
        assert abs((x * x + y * y) ** 0.5 - 3 ** 0.5) < 1e-12    # centre spacing sqrt(3)
        assert direction_between((0, 0), neighbour((0, 0), k)) == k
    assert cartesian(neighbour((0, 0), N))[0] == 0.0                # N is straight up
    assert cartesian(neighbour((0, 0), NE))[0] > 0                  # NE is east
    assert direction_between((0, 0), (2, 0)) is None


@pytest.mark.parametrize('k', range(6))
def test_cw_and_ccw_swept_cells(k):
    assert swept_directions(k, CW) == ((k + 1) % 6, (k + 2) % 6)
    assert swept_directions(k, CCW) == ((k - 1) % 6, (k - 2) % 6)
    m = (5, 5)
    sense, c1, c2 = rotation_of(m, (k + 1) % 6, neighbour(m, k))
    # C1 and C2 are the two common neighbours of M and C1 other than S
    assert sense == CW and lattice_distance(c1, neighbour(m, k)) == 1
    assert lattice_distance(c1, c2) == 1 and lattice_distance(m, c2) == 1


def test_top_of_chain_moves_cw_to_se_needing_ne_empty():
    chain = {(0, y) for y in range(5)}
    top = (0, 4)
    assert rotation_of(top, SE, (0, 3))[0] == CW
    assert static_violation(chain, top, SE, (0, 3)) is None
    assert static_violation(chain | {(1, 4)}, top, SE, (0, 3)) == 'swept cell C2 is occupied'
    assert static_violation(chain | {(1, 3)}, top, SE, (0, 3)) == 'target cell C1 is occupied'
    assert static_violation(chain, top, SW, (0, 3)) is None          # CCW needs NW empty
    assert static_violation(chain, top, S, (0, 3)) is not None       # pivot not beside C1
    assert static_violation(chain - {(0, 3)}, top, SE, (0, 3)) is not None


def test_contacts_arcs_and_trapped_examples():
    def mask(ks):
        return sum(1 << k for k in ks)
    occupied = {neighbour((0, 0), k) for k in (0, 1, 4)}
    assert contact_mask(occupied, (0, 0)) == mask((0, 1, 4))
    assert arc_count(mask((4,))) == 1 and arc_count(mask((0, 4))) == 2
    assert arc_count(mask((4, 5, 0))) == 1 and arc_count(mask(range(6))) == 1
    assert arc_end(mask((4, 5, 0)), 4, CW) == 0 and arc_end(mask((4, 5, 0)), 0, CCW) == 4
    for trapped in ((0, 2, 4), (0, 1, 3, 4), (0, 1, 2, 3, 4)):
        assert is_trapped(mask(trapped))
    assert not is_trapped(mask((0, 1, 2, 3)))
