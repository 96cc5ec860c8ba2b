"""Per-module controller: a pure state machine (our reading of Walter-Welch-Amato Sec. VI).

Inputs, and the only ones, every round: the round number r (1, 2, ...), the module's own cell
and its six contact sensors (a 6-bit mask, bit k = neighbour in direction k occupied, see
``rules``); at construction: the module id (only used to label its moves), its initial cell,
the goal G, n and the substrate-path heuristic name (every module must use the same one).
Output: ``Move(module_id, direction, pivot)`` or None (stay).  All cells are in the canonical
frame of Sec. V-A (``canonical``; ``placement`` maps a user placement onto it).

Initial computation (Sec. VI-A, VI-B): the goal ordering (substrate list p, north list, south
list) from Direct Edges + Find Path; position = n - LD(cell, c11), so the northernmost module is
position 1 and the module in c11 (position n) never moves.  Goal, rotation sense and delay
(Sec. VI-B, the reconfiguration procedure and the lost Fig. 19):

* positions 1..|p|: p[position], CW, 2-unidirectional (delay 2; position 1 delay 0);
* then q = position - |p| with k = min(|N|, |S|): for q <= 2k the (1,0)-bidirectional pattern
  alternates, odd q -> next south cell CCW with delay 0, even q -> next north cell CW with
  delay 1.  Which side goes first is lost with Fig. 19 in the copy this project works from; we
  start CCW (south) because the previous mover was CW;
* the remaining modules go to the longer list, 2-unidirectional (delay 2), CW for north, CCW
  for south.

Each round (Sec. VI-B).  **Design choices filling the lost Fig. 18 (contact patterns):**

* *free* = the contacts form exactly one contiguous arc, tested at the start of a round; a module
  free in round r with delay d first tries to move in round r + d (so k-unidirectional leaves k
  empty cells between movers: the paper's two empty cells, Sec. V-A).  A mid-chain module (N and
  S contacts) and the module just below a departing one (S plus NE/NW) are therefore "other",
  not free;
* a moving module wall-follows: CW pivots on the counter-clockwise-most end of the contact arc
  that holds its previous pivot, CCW on the clockwise-most end (its first move uses its single
  arc); it rotates when the sensors show C1 and C2 empty, otherwise it stays that round;
* stopping rule (end of Sec. VI-B): in its goal cell a module stops and never moves again.

``polls_every_round`` tells a driver whether the controller's answer can change while its
inputs other than the round number stay the same (a waiting or finished module only reacts to a
change of its contacts), so the simulation need not call idle modules.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.admissibility import check_admissible, goal_columns
from orienter_nodes.swarm.canonical import C11
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.lattice import Cell, direction_between, lattice_distance, neighbour
from orienter_nodes.swarm.rules import (CCW, CW, arc_count, arc_end, has_contact,
                                        swept_directions)

#: Delays of the rotation/delay patterns of Sec. VI-B: 2-unidirectional, (1,0)-bidirectional.
UNIDIRECTIONAL_DELAY = 2
BIDIRECTIONAL_CW_DELAY = 1
BIDIRECTIONAL_CCW_DELAY = 0
FIRST_MOVER_DELAY = 0

WAITING, DELAYED, MOVING, DONE = range(4)


class Move(NamedTuple):
    """One module's intent for a round: enter the neighbour in ``direction`` about ``pivot``."""

    module_id: int
    direction: int
    pivot: Cell


class InadmissibleGoal(InputError):
    """The goal fails the admissibility check; ``refusal`` says which case and where."""

    def __init__(self, refusal):
        super().__init__(refusal.message())
        self.refusal = refusal


@dataclass(frozen=True)
class GoalOrdering:
    """The three goal lists of Sec. VI-A; |path| + |north| + |south| + 1 = n."""

    path: tuple[Cell, ...]
    north: tuple[Cell, ...]
    south: tuple[Cell, ...]


@dataclass(frozen=True)
class ModulePlan:
    """What a module computes initially (Sec. VI-B): its target, sense and delay."""

    position: int
    target: Cell
    sense: int
    delay: int


@lru_cache(maxsize=16)
def goal_ordering(goal: frozenset[Cell], heuristic: str = DEFAULT_HEURISTIC) -> GoalOrdering:
    """Compute p, the north list and the south list (Sec. VI-A) or raise InadmissibleGoal.

    Deterministic and pure, so it is cached: modules sharing a process share the computation.
    """
    result = check_admissible(goal, len(goal), heuristic)
    if not result.admissible:
        raise InadmissibleGoal(result.refusal)
    runs: dict[int, list[int]] = {}
    for x, y in result.path[1:]:
        runs.setdefault(x, []).append(y)
    columns = goal_columns(goal)           # {x: (top, bottom)}; admissible goals are contiguous
    north: list[Cell] = []
    south: list[Cell] = []
    for x in sorted(columns, reverse=True):
        top, bottom = columns[x]
        north.extend((x, y) for y in range(max(runs[x]) + 1, top + 1))
        south.extend((x, y) for y in range(min(runs[x]) - 1, bottom - 1, -1))
    return GoalOrdering(result.substrate, tuple(north), tuple(south))


def module_plan(position: int, ordering: GoalOrdering, n: int) -> ModulePlan:
    """Target, rotation sense and delay of the module in ``position`` (Sec. VI-B)."""
    if not 1 <= position <= n:
        raise InputError(f'position {position} is outside 1..{n}')
    if position == n:
        return ModulePlan(position, C11, CW, 0)
    path, north, south = ordering.path, ordering.north, ordering.south
    q = position - len(path)
    k = min(len(north), len(south))
    if q <= 0:
        target, sense, delay = path[position - 1], CW, UNIDIRECTIONAL_DELAY
    elif q <= 2 * k:
        if q % 2:
            target, sense, delay = south[q // 2], CCW, BIDIRECTIONAL_CCW_DELAY
        else:
            target, sense, delay = north[q // 2 - 1], CW, BIDIRECTIONAL_CW_DELAY
    else:
        longer, sense = (north, CW) if len(north) > len(south) else (south, CCW)
        target = longer[q - k - 1]
        delay = UNIDIRECTIONAL_DELAY
    if position == 1:
        delay = FIRST_MOVER_DELAY
    return ModulePlan(position, target, sense, delay)


class ModuleController:
    """The state machine one module runs; see the module docstring for its exact inputs."""

    __slots__ = ('module_id', 'plan', 'phase', 'start_round', 'last_pivot')

    def __init__(self, module_id: int, cell: Cell, goal, n: int,
                 heuristic: str = DEFAULT_HEURISTIC):
        goal = goal if isinstance(goal, frozenset) else frozenset(map(tuple, goal))
        if len(goal) != n:
            raise InputError(f'the goal has {len(goal)} cells but n is {n}')
        if cell[0] != 0 or not 0 <= cell[1] < n:
            raise InputError(f'module {module_id} starts in {cell}, which is not a cell of '
                             f'the chain (0,0)..(0,{n - 1})')
        position = n - lattice_distance(cell, C11)
        self.module_id = module_id
        self.plan = module_plan(position, goal_ordering(goal, heuristic), n)
        self.phase = DONE if cell == self.plan.target else WAITING
        self.start_round = 0
        self.last_pivot: Cell | None = None

    @property
    def polls_every_round(self) -> bool:
        """True while the answer may change with the round number alone (delayed or moving)."""
        return self.phase in (DELAYED, MOVING)

    def decide(self, round_number: int, cell: Cell, contacts: int) -> Move | None:
        """One round: return the move to make, or None to stay."""
        if self.phase == DONE:
            return None
        plan = self.plan
        if cell == plan.target:
            self.phase = DONE
            return None
        if self.phase == WAITING:
            if not is_free(contacts):
                return None
            self.phase = DELAYED
            self.start_round = round_number + plan.delay
        if self.phase == DELAYED:
            if round_number < self.start_round:
                return None
            self.phase = MOVING
        previous = None if self.last_pivot is None else direction_between(cell, self.last_pivot)
        pivot_direction = rotation_choice(contacts, previous, plan.sense)
        if pivot_direction is None:
            return None
        self.last_pivot = neighbour(cell, pivot_direction)
        return Move(self.module_id, swept_directions(pivot_direction, plan.sense)[0],
                    self.last_pivot)


def is_free(contacts: int) -> bool:
    """FREE of Fig. 18 as this project reads it: the contacts form exactly one contiguous arc."""
    return arc_count(contacts) == 1


def rotation_choice(contacts: int, previous: int | None, sense: int) -> int | None:
    """The direction of the pivot a moving module rotates about this round, or None to stay.

    Wall following (module docstring): ``previous`` is the direction of the module's previous
    pivot (None before its first move); while that is still a contact, the pivot is the far end,
    for ``sense``, of the arc holding it; otherwise the contacts must form a single arc, walked
    from its first contact.  The module stays when C1 or C2 of that rotation is occupied.
    A pure function of three small integers, so ``fast_engine`` evaluates it as a table.
    """
    if previous is None or not has_contact(contacts, previous):
        if not is_free(contacts):                          # arc_count(0) == 0
            return None
        previous = next(k for k in range(6) if has_contact(contacts, k))
    pivot_direction = arc_end(contacts, previous, sense)
    c1, c2 = swept_directions(pivot_direction, sense)
    if has_contact(contacts, c1) or has_contact(contacts, c2):
        return None
    return pivot_direction


__all__ = ['CCW', 'CW', 'GoalOrdering', 'InadmissibleGoal', 'ModuleController', 'ModulePlan',
           'Move', 'goal_ordering', 'is_free', 'module_plan', 'rotation_choice']
