"""A goal as a caller gives it, in any placement, made ready for a run or refused.

``prepare_goal`` maps the goal and the chain onto the canonical frame (``canonical``;
Walter-Welch-Amato Sec. V-A, WLOG assumptions) through ``placement.normalise``, validates it
(``canonical.validate_goal``) and checks it (``admissibility.check_admissible``, Sec. V-B), or
raises ``GoalRefused`` naming the case: one of the admissibility cases, or INVALID_REQUEST,
INVALID_GOAL, PLACEMENT.  A ``PreparedGoal`` keeps the placement that maps the run back to the
caller's frame.

Every orientation of the chain about its touching end is tried, the given one first
(``orientation.chain_orientations``; Condition 1 along the three lattice axes, Sec. V-B): the
first that admits the goal is used, and ``PreparedGoal`` says which (``orientation``,
``reoriented``, ``chain``).  When none does, the refusal is that of the first orientation whose
columns are contiguous (the deepest case reached; Condition 1 only when no orientation's are),
and its message lists the case of every orientation tried.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import Admissibility, check_admissible
from orienter_nodes.swarm.canonical import MAX_LISTED, chain_cells, check_size, validate_goal
from orienter_nodes.swarm.heuristics import get_heuristic
from orienter_nodes.swarm.lattice import Cell
from orienter_nodes.swarm.orientation import chain_orientations, condition1_gaps, \
    orientation_name
from orienter_nodes.swarm.placement import Placement, normalise

#: Refusal cases that are not admissibility cases (CheckAdmissible.srv ``refusal_case``).
INVALID_REQUEST = 'invalid_request'
INVALID_GOAL = 'invalid_goal'
PLACEMENT = 'placement'
#: The placement of a goal given in the canonical frame itself.
IDENTITY = Placement((0, 0), 0, False)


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
    #: The chain the run starts from (user frame), its orientation ('N from (0, 0)') and
    #: whether that is another orientation than the caller's chain.
    chain: tuple[Cell, ...] = ()
    orientation: str = ''
    reoriented: bool = False
    #: Every orientation tried and its case ('' = admissible), when the goal is refused.
    tried: tuple[tuple[str, str], ...] = ()

    def orientation_message(self) -> str:
        """Which orientation of the chain the check used, in a sentence."""
        if self.reoriented:
            return (f'chain reoriented about its touching end: it runs {self.orientation} '
                    '(the goal is not admissible for the chain as given)')
        return f'chain as given: it runs {self.orientation}'

    def refusal_message(self) -> str:
        """The refusal ('' if admissible) with the case of every orientation tried."""
        refusal = self.admissibility.refusal
        if refusal is None:
            return ''
        frame = ''
        if self.placement != IDENTITY:
            frame = (f' (cells in the frame of Sec. V-A for chain {self.orientation}; in the '
                     f"caller's frame the cell is {self.refusal_cell_user()})")
        return refusal.message() + frame + _tried_text(self.tried)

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


def _tried_text(tried) -> str:
    if len(tried) < 2:
        return ''
    return '; chain orientations tried: ' + ', '.join(
        f'{name}: {case or "admissible"}' for name, case in tried)


def prepare_goal(goal: Iterable, chain: Iterable = (), n: int = 0, heuristic: str = 'prefer_se',
                 max_modules: int = 1000, admissible_only: bool = True) -> PreparedGoal:
    """Normalise, validate and check a goal for every orientation of the chain (module docstring).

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
    chain_list = tuple(chain_given or chain_cells(n))
    if len(chain_list) != n:
        raise GoalRefused(INVALID_GOAL, f'the chain has {len(chain_list)} cells but n is {n}')
    attempts: list[PreparedGoal | GoalRefused] = []
    for candidate in chain_orientations(chain_list, goal_cells):
        try:
            prepared = _prepare_oriented(goal_cells, candidate, n, heuristic)
        except GoalRefused as exc:
            attempts.append(exc)
            continue
        prepared = replace(prepared, reoriented=candidate != chain_list)
        if prepared.admissibility.admissible:
            return prepared
        attempts.append(prepared)
    tried = tuple((orientation_name(c, goal_cells) + (' (given)' if c == chain_list else ''),
                   a.case if isinstance(a, GoalRefused) else a.admissibility.refusal.case)
                  for c, a in zip(chain_orientations(chain_list, goal_cells), attempts))
    refused = _reported(attempts, goal_cells)
    if isinstance(refused, GoalRefused):
        raise GoalRefused(refused.case, str(refused) + _tried_text(tried), refused.cell)
    refused = replace(refused, tried=tried)
    if admissible_only:
        raise GoalRefused(refused.admissibility.refusal.case, refused.refusal_message(),
                          refused.refusal_cell_user())
    return refused


def _reported(attempts, goal_cells) -> PreparedGoal | GoalRefused:
    """The refusal to report: the first orientation past Condition 1, else the first checked
    one (Condition 1, with the scan of all three axes), else the given chain's."""
    checked = [a for a in attempts if isinstance(a, PreparedGoal)]
    for prepared in checked:
        if prepared.admissibility.refusal.case != 'condition1':
            return prepared
    if not checked:
        return attempts[0]
    first = checked[0]
    gaps = '; '.join(f'{axis}: {"contiguous" if gap is None else f"gap at {gap}"}'
                     for axis, gap in condition1_gaps(goal_cells).items())
    refusal = first.admissibility.refusal
    detail = f'{refusal.detail} (columns along the three lattice axes, caller\'s frame: {gaps})'
    return replace(first, admissibility=replace(first.admissibility,
                                                refusal=replace(refusal, detail=detail)))


def _prepare_oriented(goal_cells: list[Cell], chain_list: tuple[Cell, ...], n: int,
                      heuristic: str) -> PreparedGoal:
    """Place, validate and check the goal for one chain (raises GoalRefused before the check)."""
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
    return PreparedGoal(placement, cells, n, check_admissible(cells, n, heuristic), chain_list,
                        orientation_name(chain_list, goal_cells))
