"""Fast core engine: the reference run (``simulate``) on arrays, for 10^4 modules and more.

Same semantics as ``simulate.simulate``, which stays the reference: n ``ModuleController``s
(Walter-Welch-Amato Sec. VI-B, as this project reads it) and one ``World`` applying the movement
rules of Sec. IV-B in synchronous rounds.  The engine produces the same accepted moves, round by
round and module by module (``test_swarm_fast_engine.py`` compares the two on random admissible
goals), the same violations and the same outcome.

Where the speed comes from, keeping the module's decision rule in one place:

* **The rule is evaluated, not rewritten.**  What a module decides from its sensors is the pure
  function ``controller.rotation_choice`` (which pivot to rotate about, or stay) and
  ``controller.is_free``; their inputs are small integers (6 contact bits, the previous pivot's
  direction, the sense), so ``rule_tables`` tabulates them once by calling them, and a round
  looks the answers up for all modules at once.  Targets, senses and delays are
  ``controller.module_plan``'s.  What remains here is the controller's phase bookkeeping
  (waiting -> delayed -> moving -> done, ``controller.ModuleController.decide``) over arrays.
* **Only modules whose answer can change are evaluated**: the delayed and moving ones, and the
  waiting ones whose contacts changed in the previous round (a waiting module reacts only to
  its contacts, a finished one never again), as ``simulate`` does without ``poll_all``.
* **Occupancy is an array over a compact numbering of cells** (``cell_index.CellIndex``:
  the chain, the goal and a margin around them, grown on demand), so memory stays linear in n.
* The world's concurrency rules (a moving pivot, two modules entering one cell, a swept cell
  entered) are counted per cell on the round's candidate moves; the static rules hold by
  construction (the rule only proposes rotations whose pivot is a contact and whose C1 and C2
  are not), which ``test_swarm_fast_engine.py`` checks on the tables.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from orienter_nodes.swarm.canonical import C11, chain_cells
from orienter_nodes.swarm.cell_index import DEFAULT_MARGIN, CellIndex
from orienter_nodes.swarm.controller import (CCW, CW, DELAYED, DONE, MOVING, WAITING, Move,
                                             goal_ordering, is_free, module_plan,
                                             rotation_choice)
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.lattice import (DIRECTION_COUNT, direction_between, lattice_distance,
                                          neighbour)
from orienter_nodes.swarm.rules import swept_directions
from orienter_nodes.swarm.run import default_round_limit, replay_frames, run_outcome
from orienter_nodes.swarm.simulate import SimulationResult, prepare
from orienter_nodes.swarm.world import (CELL_CONTESTED, PIVOT_MOVES, STALL_ROUNDS,
                                        SWEPT_CELL_ENTERED, VIOLATION_LOG_LIMIT, Violation)

_MASKS = 1 << DIRECTION_COUNT
_BIT_WEIGHTS = 1 << np.arange(DIRECTION_COUNT)


def rule_tables() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The decision rule as tables, built by calling it on every input.

    * ``free[contacts]``: ``is_free``;
    * ``pivot[sense, previous + 1, contacts]``: ``rotation_choice`` (-1 = stay; ``previous`` -1
      = no previous pivot);
    * ``swept[sense, pivot_direction]``: the directions (C1, C2) of that rotation;
    * ``after[sense, pivot_direction]``: where the pivot lies seen from C1 after the rotation.
    """
    free = np.array([is_free(mask) for mask in range(_MASKS)])
    pivot = np.full((2, DIRECTION_COUNT + 1, _MASKS), -1, dtype=np.int64)
    for sense in (CW, CCW):
        for previous in range(-1, DIRECTION_COUNT):
            for mask in range(_MASKS):
                choice = rotation_choice(mask, None if previous < 0 else previous, sense)
                pivot[sense, previous + 1, mask] = -1 if choice is None else choice
    swept = np.array([[swept_directions(k, sense) for k in range(DIRECTION_COUNT)]
                      for sense in (CW, CCW)], dtype=np.int64)
    after = np.array([[direction_between(neighbour(C11, c1), neighbour(C11, k))
                       for k, (c1, _) in enumerate(row)] for row in swept], dtype=np.int64)
    return free, pivot, swept, after


FREE, PIVOT, SWEPT, AFTER = rule_tables()
#: OPPOSITE[k]: the direction back from the neighbour in direction k.
OPPOSITE = [direction_between(neighbour(C11, k), C11) for k in range(DIRECTION_COUNT)]


class FastSwarm:
    """One run from the canonical chain (module i in (0, i)) to an admissible canonical goal.

    ``margin``: rings of cells numbered around the chain and the goal at the start (more are
    numbered when a module needs them).
    """

    def __init__(self, goal, heuristic: str = DEFAULT_HEURISTIC, max_rounds: int | None = None,
                 stall_rounds: int = STALL_ROUNDS, log_moves: bool = False,
                 margin: int = DEFAULT_MARGIN) -> None:
        cells = prepare(goal, heuristic)
        ordering = goal_ordering(cells, heuristic)
        self.goal = cells
        self.n = n = len(cells)
        self.max_rounds = default_round_limit(n) if max_rounds is None else max_rounds
        self.stall_rounds = stall_rounds
        self.start = chain_cells(n)
        plans = [module_plan(n - lattice_distance(cell, C11), ordering, n) for cell in self.start]
        self.sense = np.array([p.sense for p in plans], dtype=np.int64)
        self.delay = np.array([p.delay for p in plans], dtype=np.int64)
        self.index = CellIndex(np.array(list(self.start) + sorted(cells)), margin)
        self.pos = self.index.lookup(self.start)
        self.target = self.index.lookup([p.target for p in plans])
        # Direction of the module's previous pivot from its cell, -1 before its first rotation:
        # the controller's ``direction_between(cell, last_pivot)``.
        self.previous = np.full(n, -1, dtype=np.int64)
        self.phase = np.where(self.pos == self.target, DONE, WAITING).astype(np.int8)
        self.start_round = np.zeros(n, dtype=np.int64)
        self._allocate_cells(self.index.lookup(sorted(cells)))
        self.round = self.moves = self.violations = 0
        self.violation_log: list[Violation] = []
        self.idle_streak = self.max_idle_streak = self.max_movers = 0
        self.stalled = False
        self.on_goal = int(self.is_goal[self.pos].sum())
        self._busy = np.empty(0, dtype=np.int64)                 # delayed or moving modules
        self._pending = np.flatnonzero(self.phase == WAITING)    # waiting, to be evaluated
        self._mover = np.zeros(n, dtype=bool)
        self._stamp = np.zeros(n, dtype=np.int64)
        self._log: list[tuple[int, Move]] | None = [] if log_moves else None

    def _allocate_cells(self, goal_numbers: np.ndarray) -> None:
        size = self.index.size + 1                               # + the sentinel
        self.occupant = np.full(size, -1, dtype=np.int64)
        self.occupant[self.pos] = np.arange(self.n)
        self.is_goal = np.zeros(size, dtype=bool)
        self.is_goal[goal_numbers] = True
        self._entering = np.zeros(size, dtype=np.int64)
        self._neighbours = self.index.neighbours.ravel()            # cell * 6 + direction
        self.contacts = (self.occupant[self.index.neighbours] >= 0) @ _BIT_WEIGHTS
        self.contacts[-1] = 0

    def _grow(self, cells: np.ndarray) -> None:
        """Number the cells around ``cells`` too, and renumber every cell reference."""
        old = self.index
        self.index = old.grown(old.xy[cells])
        renumber = np.append(self.index.lookup(old.xy), self.index.size)
        goal_numbers = renumber[np.flatnonzero(self.is_goal)]
        self.pos, self.target = renumber[self.pos], renumber[self.target]
        self._allocate_cells(goal_numbers)

    @property
    def complete(self) -> bool:
        """True when every goal cell is occupied."""
        return self.on_goal == self.n

    @property
    def outcome(self) -> str | None:
        """COMPLETE, STALLED or ROUND_LIMIT once the run is over, else None (``run``'s rules)."""
        return run_outcome(self, self.max_rounds)

    def _evaluate(self, r: int) -> tuple[np.ndarray, np.ndarray]:
        """The phase bookkeeping of ``ModuleController.decide``: the moving modules, contacts."""
        active = np.concatenate([self._busy, self._pending])
        arrived = self.pos[active] == self.target[active]
        self.phase[active[arrived]] = DONE
        active = active[~arrived]
        phase = self.phase[active]
        contacts = self.contacts[self.pos[active]]
        freed = (phase == WAITING) & FREE[contacts]
        self.start_round[active[freed]] = r + self.delay[active[freed]]
        phase[freed] = DELAYED
        phase[(phase == DELAYED) & (self.start_round[active] <= r)] = MOVING
        self.phase[active] = phase
        self._busy = active[phase != WAITING]
        moving = phase == MOVING
        return active[moving], contacts[moving]

    def _intents(self, movers: np.ndarray, contacts: np.ndarray):
        """Each mover's rotation (``rotation_choice`` by table): who moves, pivot, C1, C2."""
        sense = self.sense[movers]
        pivot_direction = PIVOT[sense, self.previous[movers] + 1, contacts]
        rotates = pivot_direction >= 0
        movers, sense, pivot_direction = movers[rotates], sense[rotates], pivot_direction[rotates]
        self.previous[movers] = pivot_direction
        if not self.index.interior[self.pos[movers]].all():
            self._grow(self.pos[movers])
        base = self.pos[movers] * DIRECTION_COUNT
        c1_direction = SWEPT[sense, pivot_direction, 0]
        return (movers, pivot_direction, c1_direction, self._neighbours[base + pivot_direction],
                self._neighbours[base + c1_direction],
                self._neighbours[base + SWEPT[sense, pivot_direction, 1]])

    def step(self) -> np.ndarray:
        """Apply the next round; returns the ids of the modules that moved."""
        if self.outcome is not None:
            raise RuntimeError(f'the run is over ({self.outcome}); it takes no more rounds')
        r = self.round + 1
        movers, pivot_direction, c1_direction, pivot, c1, c2 = self._intents(*self._evaluate(r))
        self._mover[movers] = True
        pivot_moves = self._mover[self.occupant[pivot]]
        self._mover[movers] = False
        np.add.at(self._entering, c1, 1)
        contested = self._entering[c1] > 1
        swept_entered = self._entering[c2] > 0
        self._entering[c1] = 0
        rejected = pivot_moves | contested | swept_entered
        if rejected.any():
            self._reject(r, movers, c1_direction, pivot, pivot_moves, contested, rejected)
        accepted = ~rejected
        moved, old, new = movers[accepted], self.pos[movers[accepted]], c1[accepted]
        self.occupant[old] = -1
        self.occupant[new] = moved
        self.pos[moved] = new
        self.previous[moved] = AFTER[self.sense[moved], pivot_direction[accepted]]
        self._update_contacts(old, new)
        self.on_goal += int(self.is_goal[new].sum()) - int(self.is_goal[old].sum())
        nearby = self.occupant[self.index.neighbours[np.concatenate([new, old])]].ravel()
        nearby = nearby[nearby >= 0]
        self._pending = self._once(nearby[self.phase[nearby] == WAITING])
        self.round = r
        self.moves += len(moved)
        self.max_movers = max(self.max_movers, len(moved))
        if len(moved):
            self.idle_streak = 0
        else:
            self.idle_streak += 1
            self.max_idle_streak = max(self.max_idle_streak, self.idle_streak)
        if not self.complete and self.idle_streak >= self.stall_rounds:
            self.stalled = True
        if self._log is not None:
            order = np.argsort(moved)
            self._log.extend((r, self._move(m, d, p)) for m, d, p in zip(
                moved[order], c1_direction[accepted][order], pivot[accepted][order]))
        return moved

    def _update_contacts(self, left: np.ndarray, entered: np.ndarray) -> None:
        """Clear the contact bit of each vacated cell in its neighbours, then set the entered ones.

        For one direction the neighbours of distinct cells are distinct cells, so each update
        touches every cell once; a vacated and an entered cell are never the same neighbour.
        """
        for cells, set_bit in ((left, False), (entered, True)):
            base = cells * DIRECTION_COUNT
            for k in range(DIRECTION_COUNT):
                around = self._neighbours[base + k]
                bit = 1 << OPPOSITE[k]
                if set_bit:
                    self.contacts[around] |= bit
                else:
                    self.contacts[around] &= ~bit
        self.contacts[-1] = 0

    def _once(self, ids: np.ndarray) -> np.ndarray:
        """``ids`` without repeats, in no particular order (cheaper than sorting them)."""
        self._stamp[ids] = np.arange(len(ids))
        return ids[self._stamp[ids] == np.arange(len(ids))]

    def _move(self, module_id, direction, pivot) -> Move:
        x, y = self.index.xy[pivot]
        return Move(int(module_id), int(direction), (int(x), int(y)))

    def _reject(self, r, movers, c1_direction, pivot, pivot_moves, contested, rejected) -> None:
        """Count the rejected intents; log their reasons (the world's order of checks)."""
        self.violations += int(rejected.sum())
        for k in np.flatnonzero(rejected):
            if len(self.violation_log) >= VIOLATION_LOG_LIMIT:
                break
            reason = PIVOT_MOVES if pivot_moves[k] else \
                CELL_CONTESTED if contested[k] else SWEPT_CELL_ENTERED
            self.violation_log.append(Violation(
                r, self._move(movers[k], c1_direction[k], pivot[k]), reason))

    def move_log(self) -> list[tuple[int, Move]]:
        """Every accepted move as (round, move), rounds in order, modules in id order."""
        if self._log is None:
            raise RuntimeError('this run does not log its moves (log_moves=False)')
        return list(self._log)

    def cells(self) -> tuple:
        """Every module's cell, index = module id."""
        return tuple((int(x), int(y)) for x, y in self.index.xy[self.pos])


def simulate_fast(goal, heuristic: str = DEFAULT_HEURISTIC, max_rounds: int | None = None,
                  progress: Callable[[FastSwarm], None] | None = None, record: bool = False,
                  stall_rounds: int = STALL_ROUNDS) -> SimulationResult:
    """``simulate.simulate`` on the fast engine; ``progress(swarm)`` is called after every round.

    ``record`` logs every accepted move (``accepted_moves``) and rebuilds every round's cells
    from them (``frames``); both grow as moves x n, so leave it off for large runs.
    """
    swarm = FastSwarm(goal, heuristic, max_rounds, stall_rounds, log_moves=record)
    while swarm.outcome is None:
        swarm.step()
        if progress is not None:
            progress(swarm)
    moves = swarm.move_log() if record else []
    frames = replay_frames(swarm.start, [(r, m.module_id, m.direction) for r, m in moves],
                           swarm.round) if record else []
    return SimulationResult(
        n=swarm.n, heuristic=heuristic, rounds=swarm.round, moves=swarm.moves,
        violations=swarm.violations, complete=swarm.complete, stalled=swarm.stalled,
        max_idle_streak=swarm.max_idle_streak, max_movers=swarm.max_movers,
        outcome=swarm.outcome, violation_reasons=[v.reason for v in swarm.violation_log],
        frames=frames, accepted_moves=moves)
