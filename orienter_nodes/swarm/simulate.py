"""Driver: run n controllers and the world until completion, stall or a round limit.

The goal is checked (validation + admissibility, hex.md 2) before the world is built, so an
inadmissible goal is refused before any module moves (``InadmissibleGoal``, an InputError).
Module ids are chain indices: module i starts in (0, i) of the canonical chain (hex.md 2.1).

By default only modules whose answer can change are asked each round (``polls_every_round`` or a
contact change reported by the world); ``poll_all=True`` asks every module every round, which is
what the ROS layer does and gives the same run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.canonical import chain_cells, validate_goal
from orienter_nodes.swarm.controller import goal_ordering, ModuleController
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.lattice import Cell
from orienter_nodes.swarm.world import STALL_ROUNDS, RoundReport, World

#: Round limit = ROUND_LIMIT_PER_MODULE * n + ROUND_LIMIT_BASE unless given
#: (hex.md 3.7 [S]: about 5n rounds are needed).
ROUND_LIMIT_PER_MODULE = 20
ROUND_LIMIT_BASE = 100


@dataclass
class SimulationResult:
    """Totals of one reconfiguration."""

    n: int
    heuristic: str
    rounds: int
    moves: int
    violations: int
    complete: bool
    stalled: bool
    max_idle_streak: int
    max_movers: int
    violation_reasons: list[str] = field(default_factory=list)
    frames: list[tuple[Cell, ...]] = field(default_factory=list)

    @property
    def outcome(self) -> str:
        """'complete', 'stalled' or 'round limit'."""
        return 'complete' if self.complete else 'stalled' if self.stalled else 'round limit'


def default_round_limit(n: int) -> int:
    """The round limit of a run of n modules when the caller gives none."""
    return ROUND_LIMIT_PER_MODULE * n + ROUND_LIMIT_BASE


def prepare(goal, heuristic: str = DEFAULT_HEURISTIC) -> frozenset[Cell]:
    """Validate the goal and refuse it (InadmissibleGoal) unless it is admissible.

    ``goal_ordering`` does the check and caches its result for the module controllers.
    """
    cells = validate_goal(goal)
    goal_ordering(cells, heuristic)
    return cells


def simulate(goal, heuristic: str = DEFAULT_HEURISTIC, max_rounds: int | None = None,
             progress: Callable[[RoundReport, World], None] | None = None,
             record: bool = False, poll_all: bool = False,
             stall_rounds: int = STALL_ROUNDS) -> SimulationResult:
    """Reconfigure the canonical chain into ``goal``; ``progress`` is called after every round.

    ``record`` keeps every round's cells (index = module id) in ``frames``, the start included.
    """
    cells = prepare(goal, heuristic)
    n = len(cells)
    if max_rounds is None:
        max_rounds = default_round_limit(n)
    if max_rounds < 1:
        raise InputError(f'max_rounds is {max_rounds}; it must be at least 1')
    start = chain_cells(n)
    world = World(dict(enumerate(start)), cells, stall_rounds)
    controllers = [ModuleController(i, c, cells, n, heuristic) for i, c in enumerate(start)]
    frames = [start] if record else []
    active = set(range(n))
    busy: set[int] = set()
    max_movers = 0
    while not world.complete and not world.stalled and world.round < max_rounds:
        r = world.round + 1
        intents = []
        for i in (range(n) if poll_all else active):
            ctrl = controllers[i]
            move = ctrl.decide(r, *world.sensing(i))
            if move is not None:
                intents.append(move)
            if ctrl.polls_every_round:
                busy.add(i)
            else:
                busy.discard(i)
        report = world.step(intents)
        max_movers = max(max_movers, len(report.accepted))
        active = busy | report.touched
        if record:
            frames.append(tuple(world.position[i] for i in range(n)))
        if progress is not None:
            progress(report, world)
    return SimulationResult(
        n=n, heuristic=heuristic, rounds=world.round, moves=world.moves,
        violations=world.violations, complete=world.complete, stalled=world.stalled,
        max_idle_streak=world.max_idle_streak, max_movers=max_movers,
        violation_reasons=[v.reason for v in world.violation_log], frames=frames)
