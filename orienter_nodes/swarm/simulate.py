"""Driver: run n controllers in process through a ``run.ReconfigurationRun``.

The goal is checked (validation + admissibility, Walter-Welch-Amato Sec. V) before the run is
built, so an inadmissible goal is refused before any module moves (``InadmissibleGoal``, an
InputError).  Module ids are chain indices: module i starts in (0, i) of the canonical chain.
The run decides when to stop (complete, stalled, round limit); this driver only asks the
controllers for their intents.

By default only modules whose answer can change are asked each round (``polls_every_round`` or a
contact change reported by the world); ``poll_all=True`` asks every module every round, which is
what the ROS layer does and gives the same run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from orienter_nodes.swarm.canonical import validate_goal
from orienter_nodes.swarm.controller import goal_ordering, ModuleController, Move
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.lattice import Cell
from orienter_nodes.swarm.run import ReconfigurationRun
from orienter_nodes.swarm.world import STALL_ROUNDS, RoundReport, World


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
    #: The run's outcome: 'complete', 'stalled' or 'round limit' (``run.ReconfigurationRun``).
    outcome: str
    violation_reasons: list[str] = field(default_factory=list)
    frames: list[tuple[Cell, ...]] = field(default_factory=list)
    accepted_moves: list[tuple[int, Move]] = field(default_factory=list)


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

    ``record`` keeps every round's cells (index = module id) in ``frames``, the start included,
    and every accepted move with its round in ``accepted_moves``.
    """
    cells = prepare(goal, heuristic)
    run = ReconfigurationRun(cells, max_rounds, stall_rounds, log_moves=record)
    n, world = run.n, run.world
    controllers = [ModuleController(i, c, cells, n, heuristic) for i, c in enumerate(run.start)]
    frames = [run.start] if record else []
    active = set(range(n))
    busy: set[int] = set()
    max_movers = 0
    while run.outcome is None:
        r = run.round + 1
        intents = {}
        for i in (range(n) if poll_all else active):
            ctrl = controllers[i]
            intents[i] = ctrl.decide(r, *world.sensing(i))
            if ctrl.polls_every_round:
                busy.add(i)
            else:
                busy.discard(i)
        report = run.step(intents)
        max_movers = max(max_movers, len(report.accepted))
        active = busy | report.touched
        if record:
            frames.append(run.cells())
        if progress is not None:
            progress(report, world)
    return SimulationResult(
        n=n, heuristic=heuristic, rounds=world.round, moves=world.moves,
        violations=world.violations, complete=world.complete, stalled=world.stalled,
        max_idle_streak=world.max_idle_streak, max_movers=max_movers, outcome=run.outcome,
        violation_reasons=[v.reason for v in world.violation_log], frames=frames,
        accepted_moves=run.move_log() if record else [])
