"""Replay timing: each recorded message is published when it is due at the chosen rate.

The message recorded at time t (ns, the bag's receive time) is due ``(t - t0) / rate`` seconds
after replay starts, t0 being the first message's time; ``rate`` 2 plays twice as fast.  The loop
sleeps until each message is due and never runs ahead; if it falls behind (a slow machine) it
publishes at once, so the order is always the recorded one.
"""

from __future__ import annotations

import math
import time
from typing import Callable, Iterable, TypeVar

from orienter_nodes.errors import InputError

T = TypeVar('T')

MIN_RATE = 1e-3
MAX_RATE = 1e3


def check_rate(rate: float) -> float:
    """``rate`` if it is a finite number within [MIN_RATE, MAX_RATE], else InputError."""
    if not (math.isfinite(rate) and MIN_RATE <= rate <= MAX_RATE):
        raise InputError(f'the rate must lie in [{MIN_RATE:g}, {MAX_RATE:g}], got {rate}')
    return rate


def replay(messages: Iterable[tuple[int, T]], publish: Callable[[T], None], rate: float = 1.0,
           clock: Callable[[], float] = time.monotonic,
           sleep: Callable[[float], None] = time.sleep,
           keep_going: Callable[[], bool] = lambda: True) -> int:
    """Publish ``messages`` ((timestamp ns, item) in recorded order) with the recorded timing.

    Returns how many were published; stops early when ``keep_going()`` turns false.
    """
    check_rate(rate)
    count = 0
    start = first = None
    for stamp, item in messages:
        if not keep_going():
            break
        if first is None:
            first, start = stamp, clock()
        due = start + (stamp - first) / 1e9 / rate
        while keep_going() and (wait := due - clock()) > 0:
            sleep(min(wait, 0.1))      # short naps: a stop request is seen within 0.1 s
        if not keep_going():
            break
        publish(item)
        count += 1
    return count
