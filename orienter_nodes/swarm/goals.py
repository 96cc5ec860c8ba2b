"""Goal generators in the canonical frame (``canonical``; Walter-Welch-Amato Sec. V-A).

* ``random_goal``: random goals with contiguous columns of 1..``max_run`` cells, each overlapping
  the previous column's neighbourhood (the goals of this project's heuristic study); often
  inadmissible.
* ``band_goal``: a constructive admissible goal of any size: an easterly NE/SE substrate path
  starting SE from c11 with random runs above and below each path cell.  It is admissible by
  Definition 3 (Sec. V-A) because the path has no vertical segment and (1,0), (2,0), (3,0), the
  x, y, z cells of the chain's last south segment c10 -> c11, stay empty.
* ``random_admissible_goal``: rejection sampling of ``random_goal`` (which reaches every kind of
  admissible goal, including vertical path segments and Case 3), falling back to ``band_goal``.
* ``default_goal``: a 12-module goal with non-empty north and south lists.
"""

from __future__ import annotations

import random

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import check_admissible
from orienter_nodes.swarm.canonical import C11, check_size
from orienter_nodes.swarm.lattice import Cell

#: Default tries of rejection sampling before ``random_admissible_goal`` falls back.
ADMISSIBLE_TRIES = 200


def random_goal(n: int, rng: random.Random, max_run: int = 4) -> frozenset[Cell]:
    """A random connected goal with contiguous columns east of the chain."""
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
    for _ in range(tries):
        goal = random_goal(n, rng)
        if check_admissible(goal, n, heuristic).admissible:
            return goal
    return band_goal(n, rng)


def default_goal() -> tuple[Cell, ...]:
    """The default admissible 12-module goal: substrate path, north and south lists."""
    return ((0, 0), (0, -1), (1, -1), (2, -2), (2, -3), (3, -2), (3, -1), (4, -4), (4, -3),
            (4, -2), (5, -4), (6, -4))
