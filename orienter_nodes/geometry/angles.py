"""Angle wrapping that never returns the range's upper end (np.mod(-1e-17, 2 pi) is 2 pi)."""

import math

import numpy as np

TWO_PI = 2.0 * math.pi


def wrap(angle, period: float = TWO_PI):
    """Reduce ``angle`` (scalar or array) into [0, period), guarding round-off at ``period``."""
    reduced = np.mod(angle, period)
    if isinstance(reduced, np.ndarray):             # a new array: guard it in place
        reduced[reduced >= period] = 0.0
        return reduced
    return reduced.dtype.type(0.0) if reduced >= period else reduced


def wrapped(angle: float, period: float = TWO_PI) -> float:
    """``wrap`` of one Python float (``%`` is numpy's mod for floats: fmod, sign of divisor)."""
    reduced = angle % period
    return 0.0 if reduced >= period else reduced


def wrap_signed(angle, period: float = TWO_PI):
    """Reduce ``angle`` into [-period / 2, period / 2)."""
    return wrap(np.asarray(angle, dtype=np.float64) + 0.5 * period, period) - 0.5 * period
