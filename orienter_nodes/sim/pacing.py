"""Pacing a simulation run to the wall clock.

A run yields one state per physics step of ``time_step`` simulated seconds, as fast as the CPU
allows.  In real time the ``RealTimePacer`` holds each event back until the wall clock has
caught up with its simulated time (one simulated second per second), so a subscriber sees the
jaws close at their physical speed; as fast as possible it passes the events straight through.
Either way the physics is the same: pacing only decides when an event is handed on.
"""

from __future__ import annotations

import time
from typing import Callable, Iterable, Iterator, Protocol, TypeVar

MIN_SLEEP = 0.002
"""s: the pacer sleeps once the simulation is this far ahead of the wall clock."""


class Timed(Protocol):
    """Anything with a simulated time (s): ``SimState``, ``RestEvent``."""

    time: float


E = TypeVar('E', bound=Timed)


class RealTimePacer:
    """Hands on simulation events no earlier than their simulated time on the wall clock.

    ``clock`` (s, monotonic) and ``sleep(seconds)`` are injectable for tests; a ``sleep`` may
    raise to abort the run (a node shutting down).  The first event of a run is taken to be
    one ``time_step`` after the run's start, which is the moment ``pace`` sees it.
    """

    def __init__(self, time_step: float, real_time: bool = True,
                 clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], object] = time.sleep,
                 min_sleep: float = MIN_SLEEP) -> None:
        self.time_step = float(time_step)
        self.real_time = bool(real_time)
        self.clock = clock
        self.sleep = sleep
        self.min_sleep = float(min_sleep)

    def pace(self, events: Iterable[E]) -> Iterator[E]:
        """Yield ``events`` in order, each once the wall clock has reached its simulated time."""
        if not self.real_time:
            yield from events
            return
        wall0 = self.clock()
        sim0 = None
        for event in events:
            if sim0 is None:
                sim0 = event.time - self.time_step
            ahead = (event.time - sim0) - (self.clock() - wall0)
            if ahead > self.min_sleep:
                self.sleep(ahead)
            yield event
