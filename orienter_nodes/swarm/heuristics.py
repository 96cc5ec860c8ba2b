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
* ``prefer_se``: always SE (the default: among the best in the heuristic study).
* ``balance``: keep the north and south goal lists balanced, which lengthens the parallel
  (1,0)-bidirectional phase (Sec. VI-B).  It picks the option minimising
  |B + north(h) - south(h)|, where B is (north - south) goal cells of the columns the path has
  already left and north(h)/south(h) count the goal cells above/below the option h in its column.
  Ties go to SE.
* ``straight``: repeat the previous easterly step (fewer turns, so fewer corners to climb); SE
  when the path has not yet made an easterly step.

Theorem 1 (Sec. V-C) says Find Path never gets stuck whatever the choice, which the tests check
for every heuristic here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import NE, SE, Cell, direction_between


@dataclass(frozen=True)
class ChoiceContext:
    """What a heuristic may look at: the goal's columns and the path so far."""

    columns: Mapping[int, tuple[int, int]]
    path: Sequence[Cell]
    balance: int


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


HEURISTICS: dict[str, Heuristic] = {
    'prefer_ne': prefer_ne,
    'prefer_se': prefer_se,
    'balance': balance,
    'straight': straight,
}
DEFAULT_HEURISTIC = 'prefer_se'


def get_heuristic(name: str) -> Heuristic:
    """Return the heuristic called ``name`` or raise InputError listing the known names."""
    try:
        return HEURISTICS[name]
    except KeyError:
        raise InputError(f'unknown substrate-path heuristic {name!r}; '
                         f'known heuristics: {", ".join(sorted(HEURISTICS))}') from None
