"""Angle wrapping that never returns the range's upper end (np.mod(-1e-17, 2 pi) is 2 pi).

``wrap`` takes numpy scalars and arrays and returns numpy values; ``wrap_float`` is the same
reduction for one Python float, without numpy's per-call overhead (the small-polygon paths and
plan recovery call it once per vertex or step).
"""

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap(angle, period: float = TWO_PI):
    """Reduce ``angle`` (number or array) into [0, period), guarding round-off at ``period``."""
    reduced = np.mod(angle, period)
    if isinstance(reduced, np.ndarray):             # a new array: guard it in place
        reduced[reduced >= period] = 0.0
        return reduced
    return reduced.dtype.type(0.0) if reduced >= period else reduced


def wrap_float(angle: float, period: float = TWO_PI) -> float:
    """``wrap`` of one Python float (``%`` is numpy's mod for floats: fmod, sign of divisor)."""
    reduced = angle % period
    return 0.0 if reduced >= period else reduced


def wrap_signed(angle, period: float = TWO_PI):
    """Reduce ``angle`` into [-period / 2, period / 2)."""
    return wrap(np.asarray(angle, dtype=np.float64) + 0.5 * period, period) - 0.5 * period
