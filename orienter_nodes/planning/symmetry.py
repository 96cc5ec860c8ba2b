"""Exact rotational symmetry of a polygon and the period of its squeeze function.

The period of an r-fold symmetric part is T_r = 2 pi / (r (1 + r mod 2)) (Rao 1993, Ch. 3
intro, 'Orienting up to symmetry in transfer function').

Symmetry is read from cyclic sequences, never by sampling: a convex polygon is r-fold
rotationally symmetric iff its cyclic sequence of (edge length, turning angle) is invariant under
a cyclic shift by n / r.  The smallest such shift is found by testing the divisors of n
(each test is one vectorised comparison with explicit tolerances).
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL

_QUICK_REJECT_ROWS = 4
"""Rows compared in plain Python before the full vectorised test of a candidate shift."""

_LISTED_ROWS = 256
"""Sequences of at most this many rows are converted to a list once for those comparisons."""


def smallest_cyclic_shift(features: np.ndarray, tolerances) -> int:
    """Smallest s > 0 with features[i] == features[(i + s) % n] for all i, within tolerances.

    ``features`` is (n,) or (n, k); ``tolerances`` is a scalar or one absolute tolerance per
    column.  The result divides n (n itself when the sequence has no shorter period).

    Every divisor s of n is tested on all n rows (exact, no sampling); the first
    ``_QUICK_REJECT_ROWS`` rows are compared first in plain Python, which rejects most shifts of
    an asymmetric sequence without a numpy call and never changes the verdict.
    """
    f = np.asarray(features, dtype=np.float64)
    f = f.reshape(len(f), -1)
    tol = np.asarray(tolerances, dtype=np.float64)
    if tol.ndim:
        tol = np.broadcast_to(tol, f.shape[1:])
        tol_list = tol.tolist()
    else:
        tol_list = [float(tol)] * f.shape[1]
    n = len(f)
    if n < 2:
        return n
    doubled = np.concatenate((f, f))                # doubled[i + s] = f[(i + s) % n]
    rows = f.tolist() if n <= _LISTED_ROWS else None
    head = f[:_QUICK_REJECT_ROWS].tolist()
    for shift in range(1, n):
        if n % shift:
            continue
        if not all(abs(a - b) <= t
                   for row, shifted in zip(head, rows[shift:shift + len(head)] if rows else
                                           doubled[shift:shift + len(head)].tolist())
                   for a, b, t in zip(row, shifted, tol_list)):
            continue
        if np.all(np.abs(f - doubled[shift:shift + n]) <= tol):
            return shift
    return n


def rotational_symmetry_order(hull: np.ndarray, *, length_rtol: float = LENGTH_RTOL,
                              angle_tol: float = ANGLE_TOL) -> int:
    """The order r >= 1 of the rotation group of a convex polygon given counter-clockwise.

    Edge lengths are compared relative to the perimeter (``length_rtol``), turning angles
    absolutely (``angle_tol``, rad).
    """
    v = np.asarray(hull, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise InputError(f'symmetry needs a polygon of at least 3 vertices; got shape {v.shape}')
    edges = np.concatenate((v[1:], v[:1])) - v
    length = np.hypot(edges[:, 0], edges[:, 1])
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    turn = wrap(np.concatenate((gamma[1:], gamma[:1])) - gamma)
    features = np.stack([length / length.sum(), turn], axis=1)
    return len(v) // smallest_cyclic_shift(features, [length_rtol, angle_tol])


def squeeze_period(r: int) -> float:
    """Period of the squeeze function of an r-fold symmetric part: 2 pi / (r (1 + r mod 2)).

    d always has period pi, so an odd r gives pi / r and an even r gives 2 pi / r.
    """
    if int(r) != r or r < 1:
        raise InputError(f'a symmetry order must be an integer >= 1, got {r!r}')
    r = int(r)
    return 2.0 * math.pi / (r * (1 + r % 2))
