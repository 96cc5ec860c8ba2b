"""The orientations of the chain I about the cell where it touches the goal, and Condition 1 along
the three lattice axes (Walter-Welch-Amato Sec. V-A, V-B).

Condition 1 of Sec. V-B scans the goal G in columns along the three lattice axes (N-S, NW-SE,
NE-SW) for an orientation that makes every column contiguous; the admissibility check itself
(``admissibility``, Direct Edges, IsAdmissible, Find Path) works in the frame of Sec. V-A,
where I runs north-south and its columns are G's columns along I's own axis.  Sec. V-A makes
that frame a without-loss-of-generality assumption: a straight chain oriented otherwise is first
reoriented relative to G by the authors' earlier straight-chain-to-intersecting-straight-chain
reconfiguration.  So a goal that is admissible only for another orientation of I is
reconfigured from I in that orientation.

**Design choice:** the run starts from the chain already in that orientation (the earlier
paper's chain-to-chain reconfiguration is not part of this project, like the placement of
``placement``); the chain keeps its module in the touching cell T, the end of the chain that
lies in G, and runs from T in one of the six lattice directions.  ``chain_orientations`` lists
the candidates, the given chain first, so a goal admissible for the given chain keeps it.
"""

from __future__ import annotations

from typing import Iterable, Sequence

from orienter_nodes.swarm.lattice import (DIRECTION_COUNT, N, NE, NW, OFFSETS, Cell, neighbour,
                                          neighbours)

DIRECTION_NAMES = ('NE', 'N', 'NW', 'SW', 'S', 'SE')
#: The three lattice axes, each by one of its two directions.
AXES = {'N-S': N, 'NE-SW': NE, 'NW-SE': NW}


def straight_chain(end: Cell, direction: int, n: int) -> tuple[Cell, ...]:
    """The straight chain of n cells from ``end`` in ``direction``."""
    dx, dy = OFFSETS[direction]
    return tuple((end[0] + j * dx, end[1] + j * dy) for j in range(n))


def chain_direction(chain: Sequence[Cell], end: Cell) -> int | None:
    """The direction in which the straight ``chain`` runs from its end ``end``, else None."""
    cells = set(chain)
    for k in range(DIRECTION_COUNT):
        if neighbour(end, k) in cells or len(cells) == 1:
            return k if set(straight_chain(end, k, len(chain))) == cells else None
    return None


def touching_end(chain: Sequence[Cell], goal: Iterable[Cell]) -> Cell | None:
    """The end of the straight ``chain`` that is a goal cell (the first listed when both are)."""
    goal, cells = set(goal), set(chain)
    ends = [c for c in chain if c in goal and sum(nb in cells for nb in neighbours(c)) <= 1]
    return next((c for c in ends if chain_direction(chain, c) is not None), None)


def chain_orientations(chain: Sequence[Cell], goal: Iterable[Cell]) -> list[tuple[Cell, ...]]:
    """The chains to try: ``chain`` itself, then the same chain turned about its touching end.

    A chain that is not straight or touches no goal cell at an end has no other orientation
    (the placement refuses it with the reason).
    """
    chain = tuple(chain)
    end = touching_end(chain, goal)
    if end is None:
        return [chain]
    given = chain_direction(chain, end)
    return [chain] + [straight_chain(end, k, len(chain)) for k in range(DIRECTION_COUNT)
                      if k != given]


def orientation_name(chain: Sequence[Cell], goal: Iterable[Cell]) -> str:
    """E.g. 'NE from (0, 0)': the direction the chain runs in from its touching end."""
    end = touching_end(chain, goal)
    direction = None if end is None else chain_direction(chain, end)
    return '?' if direction is None else f'{DIRECTION_NAMES[direction]} from {end}'


def _along(cell: Cell, axis: int) -> tuple[int, int]:
    """(line, position): which line along ``axis`` holds the cell, and where on it."""
    x, y = cell
    if axis == N:
        return x, y
    if axis == NE:
        return y, x
    return x + y, y                                         # NW: x + y is constant


def noncontiguous_line(goal: Iterable[Cell], axis: int) -> Cell | None:
    """A cell missing inside some line of ``goal`` along ``axis`` (a gap), or None."""
    lines: dict[int, set[int]] = {}
    for cell in goal:
        line, at = _along(cell, axis)
        lines.setdefault(line, set()).add(at)
    dx, dy = OFFSETS[axis]
    for line in sorted(lines):
        positions = lines[line]
        if max(positions) - min(positions) + 1 != len(positions):
            gap = next(p for p in range(min(positions), max(positions)) if p not in positions)
            some = next(c for c in goal if _along(c, axis) == (line, min(positions)))
            steps = gap - min(positions)
            return (some[0] + steps * dx, some[1] + steps * dy)
    return None


def condition1_gaps(goal: Iterable[Cell]) -> dict[str, Cell | None]:
    """Condition 1 (Sec. V-B) along each lattice axis: axis name -> a gap cell, or None."""
    goal = tuple(goal)
    return {name: noncontiguous_line(goal, axis) for name, axis in AXES.items()}
