"""Angle wrapping that never returns the range's upper end (np.mod(-1e-17, 2 pi) is 2 pi).

``wrap`` takes numpy scalars and arrays and returns numpy values; ``wrap_float`` is the same
reduction for one Python float, without numpy's per-call overhead (plan recovery calls it once
per gripper angle and final orientation, request checks once per angle).  ``check_angle`` validates an angle a client
sends and reduces it the same way.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError

TWO_PI = 2.0 * math.pi

MAX_ANGLE = 1e6
"""rad: largest magnitude of an angle accepted as input.  Float64 spaces its values 1.2e-10 rad
apart at 1e6 rad, so the angle mod 2 pi is still exact to far below any tolerance of the cell;
at 1e17 rad they are 16 rad apart and the value mod 2 pi means nothing."""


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


def check_angle(value, what: str) -> float:
    """``value`` reduced into [0, 2 pi) (``wrap_float``) if it is a finite number of at most
    ``MAX_ANGLE`` rad in magnitude, else InputError naming ``what`` and the bound.

    Reduce before adding other angles: 1e17 + pi / 2 is 1e17 in float64.
    """
    try:
        if isinstance(value, (str, bytes)):
            raise TypeError(value)
        angle = float(value)
    except (TypeError, ValueError):
        raise InputError(f'{what} must be a number (radians), got {value!r}') from None
    if not math.isfinite(angle):
        raise InputError(f'{what} must be a finite angle in radians, got {value!r}')
    if abs(angle) > MAX_ANGLE:
        raise InputError(f'{what} is {angle:g} rad; at most {MAX_ANGLE:g} rad in magnitude is '
                         'accepted (beyond it float64 cannot tell the angle mod 2 pi)')
    return wrap_float(angle)
