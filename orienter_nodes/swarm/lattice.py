"""Hex lattice coordinates, directions and lattice distance (Walter-Welch-Amato Sec. IV-A, Fig. 1).

Axial coordinates, our reading of Fig. 1's labels (the only one under which LD = 1 holds for
exactly six neighbours): +x is north-east, +y is north; a column is the set of cells with one x.
Direction indices run counter-clockwise from NE, so they serialise as small ints (uint8):

    0 NE (1, 0)   1 N (0, 1)   2 NW (-1, 1)   3 SW (-1, 0)   4 S (0, -1)   5 SE (1, -1)

Cells are plain integer pairs ``(x, y)`` so that they map one-to-one onto ROS messages.
"""

from __future__ import annotations

import math

Cell = tuple[int, int]

NE, N, NW, SW, S, SE = range(6)
DIRECTION_COUNT = 6
OFFSETS: tuple[Cell, ...] = ((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))
_OFFSET_INDEX = {offset: k for k, offset in enumerate(OFFSETS)}

#: Circumradius of a cell in ``cartesian`` (neighbouring centres are sqrt(3) apart).
HEX_CIRCUMRADIUS = 1.0


def neighbour(cell: Cell, direction: int) -> Cell:
    """Return the neighbour of ``cell`` in ``direction`` (0..5, see the module docstring)."""
    dx, dy = OFFSETS[direction % DIRECTION_COUNT]
    return (cell[0] + dx, cell[1] + dy)


def neighbours(cell: Cell) -> tuple[Cell, ...]:
    """Return the six neighbours of ``cell`` in direction order NE, N, NW, SW, S, SE."""
    x, y = cell
    return tuple((x + dx, y + dy) for dx, dy in OFFSETS)


def direction_between(a: Cell, b: Cell) -> int | None:
    """Return the direction index from ``a`` to its neighbour ``b``; None if not adjacent."""
    return _OFFSET_INDEX.get((b[0] - a[0], b[1] - a[1]))


def lattice_distance(c1: Cell, c2: Cell) -> int:
    """Lattice distance LD(c1, c2) of Walter-Welch-Amato Sec. IV-A.

    LD = max(|dx|, |dy|) if dx*dy < 0, else |dx| + |dy|: the least number of cells a module
    passes through to get from c1 to c2 (equal to the breadth-first hop count on the lattice).
    """
    dx = c2[0] - c1[0]
    dy = c2[1] - c1[1]
    if dx * dy < 0:
        return max(abs(dx), abs(dy))
    return abs(dx) + abs(dy)


def cartesian(cell: Cell, radius: float = HEX_CIRCUMRADIUS) -> tuple[float, float]:
    """Centre of a flat-topped hexagon of circumradius r: X = 1.5rx, Y = sqrt(3)r(y + x/2)."""
    x, y = cell
    return (1.5 * radius * x, math.sqrt(3.0) * radius * (y + 0.5 * x))
