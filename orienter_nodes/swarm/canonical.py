"""The canonical frame of Walter-Welch-Amato Sec. V-A (WLOG assumptions) and goal validation in it.

The chain I is (0,0)..(0,n-1), module i in (0, i); c11 = (0,0) is its southernmost cell and the
only cell it shares with the goal G, and c10 = (0,1) is the extra node of the graph H
(Sec. V-B).  ``validate_goal`` refuses (InputError, with every reason found) duplicate cells, a
wrong size, a disconnected goal, a goal missing c11, a goal overlapping the chain anywhere but c11
and a goal west of / north of the chain (a placement problem: see ``placement.normalise``).

Both the admissibility check and the goal generators build on this module.
"""

from __future__ import annotations

import operator
from collections import Counter, deque
from typing import Iterable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import Cell, neighbours

MIN_MODULES = 2
MAX_MODULES = 100_000
C11: Cell = (0, 0)
C10: Cell = (0, 1)
#: Reasons list at most this many cells.
MAX_LISTED = 5


def chain_cells(n: int) -> tuple[Cell, ...]:
    """The straight north-south chain I, from c11 = (0,0) northwards (module id = index)."""
    check_size(n)
    return tuple((0, y) for y in range(n))


def check_size(n: int) -> int:
    """Validate the module count against [MIN_MODULES, MAX_MODULES]."""
    if isinstance(n, bool) or not isinstance(n, int):
        raise InputError(f'the module count must be an integer, got {n!r}')
    if not MIN_MODULES <= n <= MAX_MODULES:
        raise InputError(f'the module count is {n}; allowed are {MIN_MODULES}..{MAX_MODULES}')
    return n


def _listed(cells: Iterable[Cell]) -> str:
    cells = sorted(cells)
    text = ', '.join(str(c) for c in cells[:MAX_LISTED])
    return text + (f' and {len(cells) - MAX_LISTED} more' if len(cells) > MAX_LISTED else '')


def _as_cell(item) -> Cell:
    try:
        x, y = item
        return (operator.index(x), operator.index(y))
    except (TypeError, ValueError):
        raise InputError(f'a goal cell must be a pair of integers (x, y), got {item!r}') from None


def validate_goal(goal: Iterable, n: int | None = None) -> frozenset[Cell]:
    """Return the goal as a frozenset of cells, or raise InputError with every reason found."""
    cells = [_as_cell(item) for item in goal]
    if n is None:
        n = len(cells)
    check_size(n)
    reasons = []
    duplicates = [c for c, k in Counter(cells).items() if k > 1]
    if duplicates:
        reasons.append(f'duplicate goal cells {_listed(duplicates)}')
    unique = frozenset(cells)
    if len(unique) != n:
        reasons.append(f'the goal has {len(unique)} distinct cells but there are {n} modules')
    if C11 not in unique:
        reasons.append('the goal does not contain the touching cell c11 = (0, 0)')
    overlap = [c for c in unique if c[0] == 0 and 0 < c[1] < n]
    if overlap:
        reasons.append(f'goal cells {_listed(overlap)} overlap the chain (0,0)..(0,{n - 1}) '
                       'away from the touching cell')
    misplaced = [c for c in unique if c[0] < 0 or (c[0] == 0 and c[1] >= n)]
    if misplaced:
        reasons.append(f'goal cells {_listed(misplaced)} lie west of or north of the chain; '
                       'the goal must lie east of it (normalise it with placement.normalise)')
    if unique and C11 in unique:
        unreachable = unique - _component(unique, C11)
        if unreachable:
            reasons.append(f'the goal is disconnected: {_listed(unreachable)} cannot be '
                           'reached from (0, 0) through goal cells')
    if reasons:
        raise InputError('invalid goal: ' + '; '.join(reasons))
    return unique


def _component(cells: frozenset[Cell], start: Cell) -> set[Cell]:
    seen = {start}
    queue = deque([start])
    while queue:
        for nb in neighbours(queue.popleft()):
            if nb in cells and nb not in seen:
                seen.add(nb)
                queue.append(nb)
    return seen
