"""The world: true occupancy and one synchronous round at a time (Walter-Welch-Amato Sec. IV-B).

Round protocol (the ROS ``hex_world`` node mirrors it):

1. Round r starts (r = 1, 2, ...).  Every module senses ``sensing(id) = (cell, contacts)``
   from the occupancy at the start of the round.
2. Every module submits at most one intent ``Move(module_id, direction, pivot)``; no intent means
   stay.
3. ``step(intents)`` checks every intent against the start-of-round occupancy and all intents of
   the round, rejects the illegal ones (the module stays), applies the legal ones at once.
   Illegal (each counted as a violation, with a reason):
   * unknown module, or a second intent of one module;
   * the static rule (``rules.static_violation``): the pivot is not a common neighbour of the
     module and C1, the pivot cell is empty, C1 or C2 is occupied at the start of the round;
   * rule 2: the pivot module itself submitted a move this round (it is not immobile);
   * rule 3: two or more modules try to enter the same cell (all are rejected);
   * another module enters this move's swept cell C2 in the same round (C2 must stay empty
     throughout the rotation; a conservative reading of movement rule 2(3)).
4. Completion: the occupied cells equal the goal.  Stall: ``stall_rounds`` consecutive rounds
   without an accepted move while incomplete (no correct run idles that long: the longest delay
   is 2 rounds).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable, Mapping

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.lattice import Cell, neighbours
from orienter_nodes.swarm.rules import contact_mask, rotation_of, static_violation

#: Consecutive idle rounds that count as a stall (design choice: the paper's termination
#: analysis is not in the copy this project works from).
STALL_ROUNDS = 8
#: Violations kept with their reasons (the count is always exact).
VIOLATION_LOG_LIMIT = 1000
#: Reasons of the rejections that need every intent of the round (the concurrency rules).
PIVOT_MOVES = 'the pivot module moves in the same round'
CELL_CONTESTED = 'another module enters the same cell'
SWEPT_CELL_ENTERED = 'another module enters the swept cell C2'


@dataclass(frozen=True)
class Violation:
    """A rejected intent and why."""

    round: int
    move: Move
    reason: str


@dataclass
class RoundReport:
    """What one round did."""

    round: int
    accepted: list[Move] = field(default_factory=list)
    rejected: list[Violation] = field(default_factory=list)
    touched: set[int] = field(default_factory=set)
    complete: bool = False
    stalled: bool = False


class World:
    """Occupancy of the lattice; applies rounds and counts violations."""

    def __init__(self, cells: Mapping[int, Cell], goal: Iterable[Cell] | None = None,
                 stall_rounds: int = STALL_ROUNDS):
        self.position: dict[int, Cell] = {int(i): tuple(c) for i, c in cells.items()}
        self.occupant: dict[Cell, int] = {c: i for i, c in self.position.items()}
        if len(self.occupant) != len(self.position):
            raise InputError('two modules start in the same cell')
        if stall_rounds < 1:
            raise InputError(f'stall_rounds is {stall_rounds}; it must be at least 1')
        self.goal = frozenset(goal) if goal is not None else None
        self.stall_rounds = stall_rounds
        self.round = 0
        self.moves = 0
        self.violations = 0
        self.violation_log: list[Violation] = []
        self.idle_streak = 0
        self.max_idle_streak = 0
        self.stalled = False
        self.on_goal = sum(1 for c in self.occupant if self.goal is not None and c in self.goal)

    @property
    def complete(self) -> bool:
        """True when every goal cell is occupied."""
        return self.goal is not None and self.on_goal == len(self.goal) == len(self.position)

    def sensing(self, module_id: int) -> tuple[Cell, int]:
        """The module's cell and six contact sensors at the start of the current round."""
        cell = self.position[module_id]
        return cell, contact_mask(self.occupant, cell)

    def _reject(self, report: RoundReport, move: Move, reason: str) -> None:
        violation = Violation(report.round, move, reason)
        report.rejected.append(violation)
        self.violations += 1
        if len(self.violation_log) < VIOLATION_LOG_LIMIT:
            self.violation_log.append(violation)

    def step(self, intents: Iterable[Move]) -> RoundReport:
        """Apply one synchronous round of intents (see the module docstring)."""
        self.round += 1
        report = RoundReport(self.round)
        occupant, position = self.occupant, self.position
        candidates: dict[int, tuple[Move, Cell, Cell, Cell]] = {}   # move, old cell, C1, C2
        for move in intents:
            move = Move(*move)
            move = move._replace(pivot=tuple(move.pivot))
            if move.module_id not in position:
                self._reject(report, move, 'unknown module')
                continue
            if move.module_id in candidates:
                self._reject(report, move, 'second intent of one module in a round')
                continue
            cell = position[move.module_id]
            reason = static_violation(occupant, cell, move.direction, move.pivot)
            if reason:
                self._reject(report, move, reason)
                continue
            _, c1, c2 = rotation_of(cell, move.direction, move.pivot)
            candidates[move.module_id] = (move, cell, c1, c2)
        entering = Counter(c1 for _, _, c1, _ in candidates.values())
        accepted = []
        for move, old, c1, c2 in candidates.values():
            if occupant[move.pivot] in candidates:
                self._reject(report, move, PIVOT_MOVES)
            elif entering[c1] > 1:
                self._reject(report, move, CELL_CONTESTED)
            elif c2 in entering:
                self._reject(report, move, SWEPT_CELL_ENTERED)
            else:
                accepted.append((move, old, c1))
        goal = self.goal
        for move, old, _ in accepted:
            del occupant[old]
            if goal is not None and old in goal:
                self.on_goal -= 1
        for move, _, c1 in accepted:
            occupant[c1] = move.module_id
            position[move.module_id] = c1
            if goal is not None and c1 in goal:
                self.on_goal += 1
        touched = report.touched
        for move, old, c1 in accepted:
            touched.add(move.module_id)
            for cell in neighbours(c1) + neighbours(old):
                other = occupant.get(cell)
                if other is not None:
                    touched.add(other)
        report.accepted = [m for m, _, _ in accepted]
        self.moves += len(accepted)
        if accepted:
            self.idle_streak = 0
        else:
            self.idle_streak += 1
            self.max_idle_streak = max(self.max_idle_streak, self.idle_streak)
        report.complete = self.complete
        if not report.complete and self.idle_streak >= self.stall_rounds:
            self.stalled = True
        report.stalled = self.stalled
        return report
