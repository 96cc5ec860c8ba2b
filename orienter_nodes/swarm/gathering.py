"""A reconfiguration run whose modules decide elsewhere: handshake, gathered rounds, the end.

A driver that hears its modules over a network (the ROS ``hex_world`` node) cannot call them as
``simulate`` calls its controllers; it files what arrives and, when a round is due, asks this
protocol what happens next.  ``GatheredRun`` wraps one ``run.ReconfigurationRun``:

* Round 0 is the handshake: every module 0..n-1 acknowledges the assignment (an intent for round
  0) within ``assignment_timeout`` seconds, and the driver confirms that every module's sensing
  channel is connected.  No module moves before it is complete.
* Every round r >= 1 gathers one intent per module within ``round_timeout`` seconds
  (``run.RoundIntents``); a module without one by then is unresponsive and the run is aborted.
* ``close_round`` ends the round being gathered once it is complete or overdue and says what
  follows: the handshake is done, a round is ready to step, or the run failed (why, and which
  modules).  ``step`` applies a gathered round; after it the run ends when its stopping rules say
  so (``ReconfigurationRun.outcome``) or when the caller canceled.
* ``ending`` is None while the run goes on, then (success, message, unresponsive module ids).

The protocol is a design choice: Walter-Welch-Amato (Sec. VI-A) assume synchronous rounds and
leave open how a round's end is detected; a lost module is reported rather than waited for.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import time
from typing import Any, Callable, Iterable

from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.run import COMPLETE, ReconfigurationRun, RoundIntents
from orienter_nodes.swarm.world import RoundReport, Violation

#: What ``close_round`` reports: the handshake is complete, or a round is gathered for ``step``.
HANDSHAKE_DONE, ROUND_GATHERED = 'handshake done', 'round gathered'


@dataclass(frozen=True)
class RunEnding:
    """How a gathered run ended: success, one sentence, the unresponsive modules (id order)."""

    success: bool
    message: str
    unresponsive: list[int] = field(default_factory=list)


class GatheredRun:
    """The round protocol of one run whose intents are gathered (see the module docstring).

    ``run_id`` tags every message of the run; ``max_logged_violations`` bounds how many rejected
    moves ``step`` hands back to be logged over the whole run.  ``clock`` is injectable for tests.
    """

    def __init__(self, run_id: int, run: ReconfigurationRun, assignment_timeout: float,
                 round_timeout: float, max_logged_violations: int = 0,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.id, self.run = run_id, run
        self.assignment_timeout, self.round_timeout = assignment_timeout, round_timeout
        self._log_budget = max_logged_violations
        self._clock = clock
        self.started = clock()
        self.ending: RunEnding | None = None
        self.round: RoundIntents | None = RoundIntents(0, run.n, assignment_timeout, clock)

    def accepts(self, run_id: int, round_number: int) -> bool:
        """True for an intent of this run's round being gathered (else stale, early, foreign)."""
        return (self.round is not None and self.ending is None
                and (run_id, round_number) == (self.id, self.round.round))

    def due(self, connected: Callable[[], bool]) -> bool:
        """True when the round being gathered should be closed: complete (round 0: and
        ``connected()``, every sensing channel has its module) or overdue."""
        gathered = self.round
        if gathered is None:
            return False
        return gathered.overdue() or (gathered.complete and (gathered.round > 0 or connected()))

    def close_round(self, connected: Callable[[], bool]) -> tuple[str, RoundIntents] | None:
        """End the round being gathered if it is ``due``: (HANDSHAKE_DONE or ROUND_GATHERED,
        the round's intents), or None when the run failed (``ending`` says why) or the round is
        not due yet."""
        if not self.due(connected):
            return None
        gathered, self.round = self.round, None
        number, missing = gathered.round, gathered.missing()
        if number == 0 and missing:
            self.finish(False, f'modules {missing} did not acknowledge the assignment within '
                        f'{self.assignment_timeout:g} s (parameter assignment_timeout; are their '
                        'processes running?); no module moved', missing)
        elif number == 0 and not connected():
            self.finish(False, 'not every module subscribed to its sensing topic within '
                        f'{self.assignment_timeout:g} s; no module moved')
        elif missing:
            self.finish(False, f'module(s) {missing} stopped answering: no intent for round '
                        f'{number} within {self.round_timeout:g} s (parameter round_timeout); '
                        'run aborted', missing)
        else:
            return (HANDSHAKE_DONE if number == 0 else ROUND_GATHERED), gathered
        return None

    def next_round(self) -> int:
        """Start gathering the next round; its number."""
        number = self.run.round + 1
        self.round = RoundIntents(number, self.run.n, self.round_timeout, self._clock)
        return number

    def step(self, gathered: RoundIntents, to_move: Callable[[Any], Move | None],
             canceled: bool = False) -> tuple[RoundReport, list[Violation]]:
        """Apply a gathered round (``ReconfigurationRun.step``), each intent read by
        ``to_move`` (None = stay); (its report, the rejected moves still to log).  The run then
        ends when its stopping rules say so or, else, when ``canceled``."""
        extra = [move for move in map(to_move, gathered.extra) if move is not None]
        report = self.run.step({i: to_move(m) for i, m in gathered.intents.items()}, extra)
        to_log = report.rejected[:max(self._log_budget, 0)]
        self._log_budget -= len(to_log)
        if self.run.outcome is not None:
            self.finish(self.run.outcome == COMPLETE, self.run.message(self.elapsed()))
        elif canceled:
            self.finish(False, f'canceled at round {report.round}')
        return report, to_log

    def elapsed(self) -> float:
        """Seconds since the run was created."""
        return self._clock() - self.started

    def finish(self, success: bool, message: str, unresponsive: Iterable[int] = ()) -> None:
        """End the run (the first ending counts); nothing more is gathered."""
        self.round = None
        if self.ending is None:
            self.ending = RunEnding(success, message, sorted(unresponsive))
