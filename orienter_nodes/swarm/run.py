"""One reconfiguration run from the straight chain: rounds, stopping rules and the move log.

``ReconfigurationRun`` owns the round logic of a run, whoever drives it: the in-process
simulation (``simulate``) asks module controllers for their intents, the ROS ``hex_world`` node
gathers them from the module nodes; both hand them to the run one round at a time.

* The run starts from the canonical chain I, module i in (0, i) (Walter-Welch-Amato Sec. V-A).
* ``step(intents, extra)`` applies one synchronous round (``world.World.step``) of the gathered
  intents, module id -> ``Move`` or None (stay); ``extra`` are intents the gatherer could not
  file under a module (a second intent of one module, an unknown module id), which the world
  rejects and counts as violations.
* ``outcome``: the run is over when the goal is complete, when it stalled (``stall_rounds``
  rounds without an accepted move while incomplete) or at the round limit, checked in this order;
  ``message`` says it in a sentence.
* With ``log_moves`` every accepted move is kept with its round; ``move_log`` and
  ``final_cells`` map the run back to the caller's placement.

``RoundIntents`` holds what a driver that collects intents from elsewhere (the ROS node) has
gathered for a round (``gathering.GatheredRun`` runs the protocol around it);
``replay_frames`` rebuilds every round's cells from the start cells and a move log.
"""

from __future__ import annotations

import time
from typing import Any, Callable, Iterable, Mapping, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.lattice import Cell, neighbour
from orienter_nodes.swarm.placement import Placement
from orienter_nodes.swarm.world import STALL_ROUNDS, RoundReport, World

#: Round limit = ROUND_LIMIT_PER_MODULE * n + ROUND_LIMIT_BASE unless given.  Runs of this
#: project need about 5n rounds (a straight SE-chain goal of n modules takes 5n - 8).
ROUND_LIMIT_PER_MODULE = 20
ROUND_LIMIT_BASE = 100

COMPLETE, STALLED, ROUND_LIMIT = 'complete', 'stalled', 'round limit'


def run_outcome(world, max_rounds: int) -> str | None:
    """The stopping rules, in this order: complete, stalled, round limit; None while running.

    ``world`` has ``complete``, ``stalled`` and ``round`` (a ``World`` or ``FastSwarm``).
    """
    if world.complete:
        return COMPLETE
    if world.stalled:
        return STALLED
    if world.round >= max_rounds:
        return ROUND_LIMIT
    return None


def default_round_limit(n: int) -> int:
    """The round limit of a run of n modules when the caller gives none."""
    return ROUND_LIMIT_PER_MODULE * n + ROUND_LIMIT_BASE


class ReconfigurationRun:
    """The world of one run, its stopping rules and its move log (see the module docstring).

    ``goal`` is an admissible goal in the canonical frame; ``placement`` (None = the canonical
    frame itself) maps the run back to the caller's frame.
    """

    def __init__(self, goal: Iterable[Cell], max_rounds: int | None = None,
                 stall_rounds: int = STALL_ROUNDS, placement: Placement | None = None,
                 log_moves: bool = False) -> None:
        self.goal = frozenset(goal)
        self.n = len(self.goal)
        self.max_rounds = default_round_limit(self.n) if max_rounds is None else max_rounds
        if self.max_rounds < 1:
            raise InputError(f'max_rounds is {self.max_rounds}; it must be at least 1')
        self.start = chain_cells(self.n)
        self.world = World(dict(enumerate(self.start)), self.goal, stall_rounds)
        self.placement = placement
        self._log: list[tuple[int, Move]] | None = [] if log_moves else None

    @property
    def round(self) -> int:
        """The last round applied (0 before the first)."""
        return self.world.round

    @property
    def outcome(self) -> str | None:
        """COMPLETE, STALLED or ROUND_LIMIT once the run is over, else None."""
        return run_outcome(self.world, self.max_rounds)

    def sensing(self, module_id: int) -> tuple[Cell, int]:
        """The module's cell and six contact sensors for the next round."""
        return self.world.sensing(module_id)

    def cells(self) -> tuple[Cell, ...]:
        """Every module's cell, canonical frame, index = module id."""
        position = self.world.position
        return tuple(position[i] for i in range(self.n))

    def step(self, intents: Mapping[int, Move | None], extra: Iterable[Move] = ()) -> RoundReport:
        """Apply the next round from the gathered intents (see the module docstring)."""
        if self.outcome is not None:
            raise RuntimeError(f'the run is over ({self.outcome}); it takes no more rounds')
        moves = [move for move in intents.values() if move is not None]
        moves.extend(extra)
        report = self.world.step(moves)
        if self._log is not None:
            self._log.extend((report.round, move) for move in report.accepted)
        return report

    def message(self, wall_time: float | None = None) -> str:
        """The outcome in one sentence (while running: the totals so far); ``wall_time`` (s) is
        added to a completion."""
        world, outcome = self.world, self.outcome
        if outcome == COMPLETE:
            took = '' if wall_time is None else f' ({wall_time:.2f} s)'
            return (f'goal reached in {world.round} rounds, {world.moves} moves, '
                    f'{world.violations} violations{took}')
        if outcome == STALLED:
            return (f'stalled: no move for {world.idle_streak} rounds at round {world.round} '
                    f'({world.on_goal}/{self.n} goal cells filled)')
        if outcome == ROUND_LIMIT:
            return f'round limit {self.max_rounds} reached before the goal'
        return (f'{world.moves} moves, {world.violations} violations, '
                f'{world.on_goal}/{self.n} goal cells filled')

    def move_log(self) -> list[tuple[int, Move]]:
        """Every accepted move as (round, move), in order, in the caller's frame."""
        if self._log is None:
            raise RuntimeError('this run does not log its moves (log_moves=False)')
        if self.placement is None:
            return list(self._log)
        return [(r, self.placement.move_to_user(move)) for r, move in self._log]

    def final_cells(self) -> list[Cell]:
        """Every module's cell in the caller's frame, index = module id."""
        cells = self.cells()
        if self.placement is None:
            return list(cells)
        return [self.placement.to_user(c) for c in cells]


class RoundIntents:
    """The intents of one round as a driver gathers them from the modules, for ``step``.

    One intent per module 0..n-1 goes to ``intents``; one of an unknown module or a second one
    of a module goes to ``extra`` (the world rejects those and counts them as violations).
    ``deadline`` is a ``clock()`` time (default ``time.monotonic``) after which the missing
    modules are overdue.
    """

    def __init__(self, round_number: int, n: int, timeout: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.round = round_number
        self.n = n
        self._clock = clock
        self.deadline = clock() + timeout
        self.intents: dict[int, Any] = {}
        self.extra: list[Any] = []

    @property
    def complete(self) -> bool:
        """True when every module's intent is in."""
        return len(self.intents) == self.n

    def add(self, module_id: int, intent: Any) -> bool:
        """File one intent; returns ``complete``."""
        if not 0 <= module_id < self.n or module_id in self.intents:
            self.extra.append(intent)
        else:
            self.intents[module_id] = intent
        return self.complete

    def missing(self) -> list[int]:
        """The modules whose intent is not in, in id order."""
        return sorted(set(range(self.n)) - set(self.intents))

    def overdue(self) -> bool:
        """True once the deadline has passed."""
        return self._clock() > self.deadline


def replay_frames(start: Sequence[Cell], moves: Iterable[tuple[int, int, int]],
                  rounds: int) -> list[tuple[Cell, ...]]:
    """Cells after every round 0..rounds from the start cells and (round, module_id, direction).

    ``moves`` must be in round order (as ``move_log`` and ``Reconfigure`` give them).
    """
    cells = list(start)
    frames = [tuple(cells)]
    pending = iter(sorted(moves, key=lambda m: m[0]))
    move = next(pending, None)
    for r in range(1, rounds + 1):
        while move is not None and move[0] == r:
            _, module_id, direction = move
            if not 0 <= module_id < len(cells):
                raise InputError(f'move of unknown module {module_id} in round {r}')
            cells[module_id] = neighbour(cells[module_id], direction)
            move = next(pending, None)
        frames.append(tuple(cells))
    if move is not None:
        raise InputError(f'a move is logged for round {move[0]}, after the last round {rounds}')
    return frames
