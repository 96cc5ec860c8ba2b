"""The movement rules of Walter-Welch-Amato Sec. IV-B (Fig. 2).

A module M moves to an adjacent cell C1 in a round iff

1. C1 is empty (at the start of the round: a cell vacated in the same round cannot be entered);
2. M has a substrate neighbour S that does not move in the round and is adjacent to C1;
3. the cell C2 adjacent to M on the other side of C1 from S is empty;

and at most one module tries to enter a cell per round.  M and C1 share exactly two common
neighbours, S and C2.  With S = M + d_k (our operational form of the rules):

* clockwise about S:          C1 = M + d_(k+1), C2 = M + d_(k+2);
* counter-clockwise about S:  C1 = M + d_(k-1), C2 = M + d_(k-2).

Contacts are a 6-bit mask (bit k set = the neighbour in direction k is occupied), i.e. the
module's six contact sensors, serialisable as one uint8.
"""

from __future__ import annotations

from typing import Collection

from orienter_nodes.swarm.lattice import DIRECTION_COUNT, Cell, direction_between, neighbour

CW = 0
CCW = 1
FULL_MASK = (1 << DIRECTION_COUNT) - 1
_STEP = {CW: 1, CCW: -1}


def swept_directions(pivot_direction: int, sense: int) -> tuple[int, int]:
    """Return the directions (C1, C2) of a rotation about the pivot in ``pivot_direction``."""
    step = _STEP[sense]
    return ((pivot_direction + step) % DIRECTION_COUNT,
            (pivot_direction + 2 * step) % DIRECTION_COUNT)


def rotation_of(cell: Cell, direction: int, pivot: Cell) -> tuple[int, Cell, Cell] | None:
    """Classify a move of ``cell`` into ``direction`` about ``pivot``.

    Returns (sense, C1, C2), or None when ``pivot`` is not a common neighbour of the module and
    of C1 (then the move is not a rotation of Sec. IV-B).
    """
    k = direction_between(cell, pivot)
    if k is None:
        return None
    for sense in (CW, CCW):
        c1_dir, c2_dir = swept_directions(k, sense)
        if c1_dir == direction % DIRECTION_COUNT:
            return sense, neighbour(cell, c1_dir), neighbour(cell, c2_dir)
    return None


def contact_mask(occupied: Collection[Cell], cell: Cell) -> int:
    """Return the six contact sensors of a module at ``cell`` as a bit mask."""
    x, y = cell
    mask = 0
    if (x + 1, y) in occupied:
        mask |= 1
    if (x, y + 1) in occupied:
        mask |= 2
    if (x - 1, y + 1) in occupied:
        mask |= 4
    if (x - 1, y) in occupied:
        mask |= 8
    if (x, y - 1) in occupied:
        mask |= 16
    if (x + 1, y - 1) in occupied:
        mask |= 32
    return mask


def has_contact(mask: int, direction: int) -> bool:
    """Return True when the contact sensor in ``direction`` reports a neighbour."""
    return bool(mask >> (direction % DIRECTION_COUNT) & 1)


def arc_count(mask: int) -> int:
    """Return the number of maximal runs of contacts (0 if none, 1 if all six)."""
    if mask == FULL_MASK:
        return 1
    return sum(1 for k in range(DIRECTION_COUNT)
               if has_contact(mask, k) and not has_contact(mask, k - 1))


def arc_end(mask: int, start: int, sense: int) -> int:
    """From the contact in ``start``, walk along its arc and return the far end for ``sense``.

    For CW rotation the end is the counter-clockwise-most contact of the arc (its CCW neighbour is
    empty, so that is the cell a CW rotation about it enters); CCW uses the mirror end.
    """
    step = _STEP[sense]
    k = start % DIRECTION_COUNT
    for _ in range(DIRECTION_COUNT - 1):
        if not has_contact(mask, k + step):
            break
        k = (k + step) % DIRECTION_COUNT
    return k


def can_rotate(mask: int, pivot_direction: int, sense: int) -> bool:
    """Hardware test of Sec. IV-B from the sensors alone: the pivot present, C1 and C2 empty."""
    c1_dir, c2_dir = swept_directions(pivot_direction, sense)
    return (has_contact(mask, pivot_direction) and not has_contact(mask, c1_dir)
            and not has_contact(mask, c2_dir))


def is_trapped(mask: int) -> bool:
    """Return True when no rotation is possible (Fig. 18 TRAPPED: by hardware constraints)."""
    return not any(can_rotate(mask, k, sense)
                   for k in range(DIRECTION_COUNT) for sense in (CW, CCW))


def static_violation(occupied: Collection[Cell], cell: Cell, direction: int,
                     pivot: Cell) -> str | None:
    """Check the parts of the movement rules that depend only on the start-of-round occupancy.

    Returns None for a legal single move, or a short reason.  Concurrency (a moving pivot, two
    modules entering one cell) is checked by the world, which sees every intent of the round.
    """
    if not 0 <= direction < DIRECTION_COUNT:
        return 'direction out of range'
    geometry = rotation_of(cell, direction, pivot)
    if geometry is None:
        return 'pivot is not a common neighbour of the module and the target cell'
    _, c1, c2 = geometry
    if pivot not in occupied:
        return 'no substrate module in the pivot cell'
    if c1 in occupied:
        return 'target cell C1 is occupied'
    if c2 in occupied:
        return 'swept cell C2 is occupied'
    return None
