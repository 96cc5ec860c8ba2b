"""Bounded planning: a deadline and a cancel hook that the recognition planner checks as it works.

A recognition plan's cost grows quickly with the part set (``bench/results/recognition.md``): a
set whose stable widths all lie within the sensor tolerance of one another makes one large set of
candidates that every split scans.  A caller that must answer in time (a service) or stop when
asked (an action) passes a ``PlanningBudget``; the planner calls ``check()`` at every unit of its
work (a scan of elementary intervals, a width clustering, a part, a pair of parts, a block of
vertex pairs), each a few milliseconds at most, so it stops that soon after the deadline or the
cancel request, with an ``InputError`` that says why.
"""

from __future__ import annotations

import math
import time
from typing import Callable

from orienter_nodes.errors import InputError


class BudgetExceeded(InputError):
    """The plan was not finished within its time budget."""


class PlanningCancelled(InputError):
    """The caller asked the planner to stop."""


class PlanningBudget:
    """How long a plan may take (``seconds``, wall clock from construction) and whether the
    caller has asked it to stop (``cancelled()``, polled at every check).

    ``parameter`` names the setting the budget comes from, for the refusal's reason.
    """

    def __init__(self, seconds: float = math.inf,
                 cancelled: Callable[[], bool] | None = None, parameter: str = '') -> None:
        if not (isinstance(seconds, (int, float)) and seconds > 0):
            raise InputError(f'a planning budget must be a positive number of seconds, got '
                             f'{seconds!r}')
        self.seconds = float(seconds)
        self.cancelled = cancelled
        self.parameter = parameter
        self.started = time.monotonic()
        self.deadline = self.started + self.seconds

    def check(self) -> None:
        """Raise ``PlanningCancelled`` or ``BudgetExceeded`` when planning must stop."""
        if self.cancelled is not None and self.cancelled():
            raise PlanningCancelled(
                f'planning cancelled after {time.monotonic() - self.started:.2f} s')
        if self.deadline < math.inf and time.monotonic() > self.deadline:
            where = f' (parameter {self.parameter})' if self.parameter else ''
            raise BudgetExceeded(f'the plan was not finished within its budget of '
                                 f'{self.seconds:g} s{where}')


UNLIMITED = PlanningBudget()
"""No deadline and no cancel: what a plan runs with when the caller gives no budget."""
