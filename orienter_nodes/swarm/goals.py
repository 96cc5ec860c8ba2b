"""Goal validation and goal generators, canonical frame of hex.md 2.1.

The chain I is (0,0)..(0,n-1) and c11 = (0,0) is the touching cell.  ``validate_goal`` refuses
(InputError, with every reason found) duplicate cells, a wrong size, a disconnected goal, a goal
missing c11, a goal overlapping the chain anywhere but c11 and a goal west of / north of the
chain (a placement problem: see ``placement.normalise``).

Generators:

* ``random_goal``: random goals with contiguous columns of 1..``max_run`` cells, each overlapping
  the previous column's neighbourhood (the protocol of hex.md 4.3); often inadmissible.
* ``band_goal``: a constructive admissible goal of any size: an easterly NE/SE substrate path
  starting SE from c11 with random runs above and below each path cell.  It is admissible by
  Definition 3 because the path has no vertical segment and (1,0), (2,0), (3,0) stay empty
  (hex.md 2.3, 'consequence at the start of the path').
* ``random_admissible_goal``: rejection sampling of ``random_goal`` (which reaches every kind of
  admissible goal, including vertical path segments and Case 3), falling back to ``band_goal``.
* ``default_goal``: the 12-module goal of hex.md 6 #9, with north and south lists.
"""

from __future__ import annotations

import operator
import random
from collections import Counter, deque
from typing import Iterable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import Cell, neighbours

MIN_MODULES = 2
MAX_MODULES = 100_000
C11: Cell = (0, 0)
#: Reasons list at most this many cells.
MAX_LISTED = 5
#: Default tries of rejection sampling before ``random_admissible_goal`` falls back.
ADMISSIBLE_TRIES = 200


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


def random_goal(n: int, rng: random.Random, max_run: int = 4) -> frozenset[Cell]:
    """A random connected goal with contiguous columns east of the chain (hex.md 4.3)."""
    check_size(n)
    if max_run < 1:
        raise InputError(f'max_run is {max_run}; it must be at least 1')
    length = min(n, rng.randint(1, max_run))
    cells = {(0, -k) for k in range(length)}
    top, bottom, x = 0, 1 - length, 0
    while len(cells) < n:
        length = min(n - len(cells), rng.randint(1, max_run))
        # column x+1 touches column x iff its run meets [bottom - 1, top]
        new_top = rng.randint(bottom - 1, top + length - 1)
        x += 1
        top, bottom = new_top, new_top - length + 1
        cells.update((x, y) for y in range(bottom, top + 1))
    return frozenset(cells)


def band_goal(n: int, rng: random.Random, max_height: int = 3) -> frozenset[Cell]:
    """A constructive admissible goal: NE/SE path from c11 plus random runs above and below."""
    check_size(n)
    if max_height < 0:
        raise InputError(f'max_height is {max_height}; it must be at least 0')
    cells = {C11}
    below = min(n - 1, rng.randint(0, max_height))
    cells.update((0, -k) for k in range(1, below + 1))
    x, y = 0, 0
    step_se = True
    while len(cells) < n:
        x, y = (x + 1, y - 1) if step_se else (x + 1, y)
        cells.add((x, y))
        step_se = rng.random() < 0.5
        up, down = rng.randint(0, max_height), rng.randint(0, max_height)
        for k in range(1, up + 1):
            if len(cells) >= n or (x <= 3 and y + k >= 0):
                break
            cells.add((x, y + k))
        for k in range(1, down + 1):
            if len(cells) >= n:
                break
            cells.add((x, y - k))
    return frozenset(cells)


def random_admissible_goal(n: int, rng: random.Random, heuristic: str = 'prefer_se',
                           tries: int = ADMISSIBLE_TRIES) -> frozenset[Cell]:
    """A random admissible goal: rejection-sampled ``random_goal``, else ``band_goal``."""
    from orienter_nodes.swarm.admissibility import check_admissible  # admissibility uses us
    for _ in range(tries):
        goal = random_goal(n, rng)
        if check_admissible(goal, n, heuristic).admissible:
            return goal
    return band_goal(n, rng)


def default_goal() -> tuple[Cell, ...]:
    """The default admissible 12-module goal (hex.md 6 #9): path, north and south lists."""
    return ((0, 0), (0, -1), (1, -1), (2, -2), (2, -3), (3, -2), (3, -1), (4, -4), (4, -3),
            (4, -2), (5, -4), (6, -4))
