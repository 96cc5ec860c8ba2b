"""A goal as a caller gives it, in any placement, made ready for a run or refused.

``prepare_goal`` maps the goal and the chain onto the canonical frame (``canonical``;
Walter-Welch-Amato Sec. V-A, WLOG assumptions) through ``placement.normalise``, validates it
(``canonical.validate_goal``) and checks it (``admissibility.check_admissible``, Sec. V-B), or
raises ``GoalRefused`` naming the case: one of the admissibility cases, or INVALID_REQUEST,
INVALID_GOAL, PLACEMENT.  A ``PreparedGoal`` keeps the placement that maps the run back to the
caller's frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import Admissibility, check_admissible
from orienter_nodes.swarm.canonical import MAX_LISTED, chain_cells, check_size, validate_goal
from orienter_nodes.swarm.heuristics import get_heuristic
from orienter_nodes.swarm.lattice import Cell
from orienter_nodes.swarm.placement import Placement, normalise

#: Refusal cases that are not admissibility cases (CheckAdmissible.srv ``refusal_case``).
INVALID_REQUEST = 'invalid_request'
INVALID_GOAL = 'invalid_goal'
PLACEMENT = 'placement'


class GoalRefused(InputError):
    """A goal the swarm cannot be given: ``case`` says why, ``cell`` where (user frame)."""

    def __init__(self, case: str, message: str, cell: Cell | None = None):
        super().__init__(message)
        self.case = case
        self.cell = cell


@dataclass(frozen=True)
class PreparedGoal:
    """A checked goal in the canonical frame and the placement that maps it back."""

    placement: Placement
    goal: frozenset[Cell]
    n: int
    admissibility: Admissibility

    def substrate_path_user(self) -> tuple[Cell, ...]:
        """The H path c10, c11, p... in the user frame."""
        return tuple(self.placement.to_user(c) for c in self.admissibility.path)

    def refusal_cell_user(self) -> Cell | None:
        """Where the check refused the goal, in the user frame; None for an admissible goal."""
        refusal = self.admissibility.refusal
        return None if refusal is None else self.placement.to_user(refusal.cell)


def _cells(items: Iterable, what: str) -> list[Cell]:
    cells = []
    for item in items:
        try:
            x, y = item
            cells.append((int(x), int(y)))
        except (TypeError, ValueError):
            raise GoalRefused(INVALID_REQUEST, f'a {what} cell must be a pair of integers, '
                              f'got {item!r}') from None
    return cells


def prepare_goal(goal: Iterable, chain: Iterable = (), n: int = 0, heuristic: str = 'prefer_se',
                 max_modules: int = 1000, admissible_only: bool = True) -> PreparedGoal:
    """Normalise, validate and check a goal (see the module docstring).

    ``chain`` empty means the canonical chain (0,0)..(0,n-1); ``n`` 0 means the size of the
    chain if given, else the number of goal cells.  With ``admissible_only`` an inadmissible goal
    raises GoalRefused with the admissibility case and cell; otherwise it is returned with its
    refusal in ``admissibility``.
    """
    goal_cells, chain_given = _cells(goal, 'goal'), _cells(chain, 'chain')
    for what, cells in (('goal', goal_cells), ('chain', chain_given)):
        if len(cells) > max_modules:
            raise GoalRefused(INVALID_REQUEST, f'the {what} has {len(cells)} cells; at most '
                              f'{max_modules} modules are allowed (parameter max_modules)')
    n = int(n) or len(chain_given) or len(goal_cells)
    try:
        check_size(n)
        get_heuristic(heuristic)
    except InputError as exc:
        raise GoalRefused(INVALID_REQUEST, str(exc)) from None
    if n > max_modules:
        raise GoalRefused(INVALID_REQUEST, f'n is {n}; at most {max_modules} modules are allowed '
                          '(parameter max_modules)')
    chain_list = chain_given or list(chain_cells(n))
    if len(chain_list) != n:
        raise GoalRefused(INVALID_GOAL, f'the chain has {len(chain_list)} cells but n is {n}')
    overlap = sorted(set(chain_list).intersection(goal_cells))
    if len(overlap) > 1:
        listed = ', '.join(str(c) for c in overlap[:MAX_LISTED])
        raise GoalRefused(INVALID_GOAL, f'invalid goal: goal cells {listed} overlap the chain; '
                          'the goal may share only one cell with the chain, the end where they '
                          'touch')
    try:
        placement, canonical = normalise(chain_list, goal_cells)
    except InputError as exc:
        raise GoalRefused(PLACEMENT, f'cannot place the goal: {exc}') from None
    try:
        cells = validate_goal(canonical, n)
    except InputError as exc:
        raise GoalRefused(INVALID_GOAL, str(exc)) from None
    result = check_admissible(cells, n, heuristic)
    if admissible_only and not result.admissible:
        refusal = result.refusal
        raise GoalRefused(refusal.case, refusal.message(), placement.to_user(refusal.cell))
    return PreparedGoal(placement, cells, n, result)
