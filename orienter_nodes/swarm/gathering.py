"""A reconfiguration run whose modules decide elsewhere: handshake, gathered rounds, the end.

A driver that hears its modules over a network (the ROS ``hex_world`` node) cannot call them as
``simulate`` calls its controllers; it files what arrives and, when a round is due, asks this
protocol what happens next.  ``GatheredRun`` wraps one ``run.ReconfigurationRun``:

* Round 0 is the handshake: every module 0..n-1 acknowledges the assignment (an intent for round
  0) within ``assignment_timeout`` seconds, and the driver confirms that every module's sensing
  channel is connected.  No module moves before it is complete.
* Every round r >= 1 gathers one intent per module within ``round_timeout`` seconds
  (``run.RoundIntents``).  When some are missing by then, the driver is asked which modules are
  known to be lost (``lost``: their process has exited or left the network); if a missing module
  is among them, the run is aborted at once and the lost modules are named.  A missing module not
  known to be lost is only late (a loaded machine delays live processes too): it is waited for
  ``alive_grace`` seconds more before it is declared unresponsive and the run aborted.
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
    moves ``step`` hands back to be logged over the whole run; ``alive_grace`` is the extra wait
    for a late module not known to be lost.  ``clock`` is injectable for tests.
    """

    def __init__(self, run_id: int, run: ReconfigurationRun, assignment_timeout: float,
                 round_timeout: float, max_logged_violations: int = 0,
                 clock: Callable[[], float] = time.monotonic, alive_grace: float = 0.0) -> None:
        self.id, self.run = run_id, run
        self.assignment_timeout, self.round_timeout = assignment_timeout, round_timeout
        self.alive_grace = alive_grace
        self._log_budget = max_logged_violations
        self._clock = clock
        self.started = clock()
        self.ending: RunEnding | None = None
        self.round: RoundIntents | None = RoundIntents(0, run.n, assignment_timeout, clock)

    def accepts(self, run_id: int, round_number: int) -> bool:
        """True for an intent of this run's round being gathered (else stale, early, foreign)."""
        return (self.round is not None and self.ending is None
                and (run_id, round_number) == (self.id, self.round.round))

    def close_round(self, connected: Callable[[], bool],
                    lost: Callable[[], Iterable[int]] = tuple) -> tuple[str, RoundIntents] | None:
        """End the round being gathered once it is complete (round 0: and ``connected()``, every
        sensing channel has its module) or overdue: (HANDSHAKE_DONE or ROUND_GATHERED, the
        round's intents), or None when the run failed (``ending`` says why) or the round goes
        on.  ``lost()`` gives the modules known to be lost (module docstring)."""
        gathered = self.round
        if gathered is None:
            return None
        if gathered.complete and (gathered.round > 0 or connected()):
            self.round = None
            return (HANDSHAKE_DONE if gathered.round == 0 else ROUND_GATHERED), gathered
        if not gathered.overdue():
            return None
        number, missing = gathered.round, gathered.missing()
        if number == 0 and missing:
            self.finish(False, f'modules {missing} did not acknowledge the assignment within '
                        f'{self.assignment_timeout:g} s (parameter assignment_timeout; are their '
                        'processes running?); no module moved', missing)
        elif number == 0:
            self.finish(False, 'not every module subscribed to its sensing topic within '
                        f'{self.assignment_timeout:g} s; no module moved')
        else:
            self._blame(gathered, missing, sorted(set(lost())))
        return None

    def _blame(self, gathered: RoundIntents, missing: list[int], dead: list[int]) -> None:
        """Abort an overdue round if a missing module is lost, or once the grace is over."""
        if set(dead).intersection(missing):
            self.finish(False, f'module(s) {dead} stopped answering: their process has exited '
                        f'or left the network (no intent for round {gathered.round} within '
                        f'{self.round_timeout:g} s, parameter round_timeout); run aborted', dead)
        elif self._clock() > gathered.deadline + self.alive_grace:
            self.finish(False, f'module(s) {missing} stopped answering: no intent for round '
                        f'{gathered.round} within {self.round_timeout + self.alive_grace:g} s '
                        '(parameters round_timeout + alive_grace), although their process was '
                        'not seen to exit; run aborted', missing)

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
