"""Substrate-path heuristics: the NE-versus-SE choice of Find Path line 3 (Walter-Welch-Amato
Sec. V-B, Fig. 11).

The paper's heuristic definitions and simulation results (Sec. VII) are not in the copy this
project works from, so these heuristics are this project's own, compared in this project's
heuristic study (``bench/swarm_heuristics.py``).  Find Path only asks for a heuristic when a
node has directed edges to two marked east neighbours, NE and SE.  Every module must run the
same deterministic heuristic, or the modules would disagree on the substrate path p (Sec. VI-A:
every module stores the same goal ordering), so heuristics are chosen by name (a ROS-friendly
string) and depend only on the goal and the path built so far:

* ``prefer_ne``: always NE.
* ``prefer_se``: always SE (the default: no look-ahead, so Find Path stays O(n); in the
  heuristic study ``lookahead_balance`` needs 0.1 % (n = 10) to 2.3 % (n = 160) fewer rounds).
* ``balance``: keep the north and south goal lists balanced, which lengthens the parallel
  (1,0)-bidirectional phase (Sec. VI-B).  It picks the option minimising
  |B + north(h) - south(h)|, where B is (north - south) goal cells of the columns the path has
  already left and north(h)/south(h) count the goal cells above/below the option h in its column.
  Ties go to SE.
* ``straight``: repeat the previous easterly step (fewer turns, so fewer corners to climb); SE
  when the path has not yet made an easterly step.

The look-ahead heuristics finish the path both ways, each option followed by ``LOOKAHEAD_BASE``
at the later choices, and compare the two finished substrate paths p (``ChoiceContext.complete``;
Find Path is O(n), so a look-ahead check costs O(m n) for m columns):

* ``lookahead_balance``: the smaller |#N - #S| of the north and south goal lists (Sec. VI-A)
  the finished path leaves;
* ``lookahead_shortest``: the shorter |p|, so fewer modules take the slow 2-unidirectional
  walk along p and more the parallel bidirectional phase;
* ``lookahead_longest``: the longer |p|, the opposite bet.

Ties go to SE; an option whose path cannot be finished (only possible for an inadmissible goal,
Theorem 1) loses.

Theorem 1 (Sec. V-C) says Find Path never gets stuck whatever the choice, which the tests check
for every heuristic here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Optional, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import NE, SE, Cell, direction_between


@dataclass(frozen=True)
class ChoiceContext:
    """What a heuristic may look at: the goal's columns, the path so far, the north-minus-south
    balance of the columns it has left and ``complete(option)``: the whole path (c10, c11, ...)
    Find Path returns if it takes ``option`` now and ``LOOKAHEAD_BASE`` at later choices, or
    None if that walk gets stuck."""

    columns: Mapping[int, tuple[int, int]]
    path: Sequence[Cell]
    balance: int
    complete: Callable[[Cell], Optional[Sequence[Cell]]]


Heuristic = Callable[[Cell, Cell, ChoiceContext], Cell]


def prefer_ne(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """Always take the NE edge."""
    return ne


def prefer_se(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """Always take the SE edge."""
    return se


def _imbalance(option: Cell, context: ChoiceContext) -> int:
    top, bottom = context.columns[option[0]]
    return abs(context.balance + (top - option[1]) - (option[1] - bottom))


def balance(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """Take the option that keeps (north list - south list) closest to zero; SE on ties."""
    return ne if _imbalance(ne, context) < _imbalance(se, context) else se


def straight(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """Repeat the last easterly step of the path; SE if there was none."""
    path = context.path
    for a, b in zip(reversed(path[:-1]), reversed(path)):
        step = direction_between(a, b)
        if step in (NE, SE):
            return ne if step == NE else se
    return se


def list_sizes(path: Sequence[Cell], columns: Mapping[int, tuple[int, int]]) -> tuple[int, int]:
    """(#N, #S): the goal cells above and below a finished path's run in every column (the
    north and south lists of Sec. VI-A; c10, the path's first cell, is not a goal cell)."""
    runs: dict[int, tuple[int, int]] = {}
    for x, y in path[1:]:
        top, bottom = runs.get(x, (y, y))
        runs[x] = (max(top, y), min(bottom, y))
    north = sum(top - runs[x][0] for x, (top, _) in columns.items())
    south = sum(runs[x][1] - bottom for x, (_, bottom) in columns.items())
    return north, south


def _finished_better(ne: Cell, se: Cell, context: ChoiceContext,
                     score: Callable[[Sequence[Cell]], int]) -> Cell:
    """The option whose finished path has the lower ``score``; SE on ties."""
    ne_path, se_path = context.complete(ne), context.complete(se)
    if ne_path is None or se_path is None:
        return ne if se_path is None and ne_path is not None else se
    return ne if score(ne_path) < score(se_path) else se


def lookahead_balance(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """The option whose finished path leaves the smaller |#N - #S|; SE on ties."""
    def imbalance(path: Sequence[Cell]) -> int:
        north, south = list_sizes(path, context.columns)
        return abs(north - south)
    return _finished_better(ne, se, context, imbalance)


def lookahead_shortest(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """The option whose finished substrate path is shorter; SE on ties."""
    return _finished_better(ne, se, context, len)


def lookahead_longest(ne: Cell, se: Cell, context: ChoiceContext) -> Cell:
    """The option whose finished substrate path is longer; SE on ties."""
    return _finished_better(ne, se, context, lambda path: -len(path))


HEURISTICS: dict[str, Heuristic] = {
    'prefer_ne': prefer_ne,
    'prefer_se': prefer_se,
    'balance': balance,
    'straight': straight,
    'lookahead_balance': lookahead_balance,
    'lookahead_shortest': lookahead_shortest,
    'lookahead_longest': lookahead_longest,
}
DEFAULT_HEURISTIC = 'prefer_se'
#: What a look-ahead heuristic assumes at the later choices when it finishes a path.
LOOKAHEAD_BASE = 'prefer_se'


def heuristic_names() -> str:
    """The known heuristic names, comma-separated (for help texts and error messages)."""
    return ', '.join(HEURISTICS)


def get_heuristic(name: str) -> Heuristic:
    """Return the heuristic called ``name`` or raise InputError listing the known names."""
    try:
        return HEURISTICS[name]
    except KeyError:
        raise InputError(f'unknown substrate-path heuristic {name!r}; '
                         f'known heuristics: {heuristic_names()}') from None
