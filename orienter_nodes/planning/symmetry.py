"""Exact rotational symmetry of a polygon and the period of its squeeze function.

The period of an r-fold symmetric part is T_r = 2 pi / (r (1 + r mod 2)) (Rao 1993, Ch. 3
intro, 'Orienting up to symmetry in transfer function').

Symmetry is read from cyclic sequences, never by sampling: a convex polygon is r-fold
rotationally symmetric iff its cyclic sequence of (edge length, turning angle) is invariant under
a cyclic shift by n / r.  The smallest such shift is found by testing the divisors of n
(each test is one vectorised comparison with explicit tolerances).

For an outline known to a length tolerance (m; docs/conventions.md, 'Tolerances') two edge
lengths are equal within it, and the turning angle between edges i and i + 1 is known to
nu_i + nu_{i+1}, nu = length_tol / L the edges' direction tolerances.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.tolerances import ANGLE_TOL, direction_tolerances, LENGTH_RTOL

_QUICK_REJECT_ROWS = 4
"""Rows compared in plain Python before the full vectorised test of a candidate shift."""

_LISTED_ROWS = 256
"""Sequences of at most this many rows are converted to a list once for those comparisons."""


def smallest_cyclic_shift(features: np.ndarray, tolerances, row_tolerances=None) -> int:
    """Smallest s > 0 with features[i] == features[(i + s) % n] for all i, within tolerances.

    ``features`` is (n,) or (n, k); ``tolerances`` is a scalar or one absolute tolerance per
    column.  ``row_tolerances`` (optional, shaped like ``features``) says how far each entry may
    be off: rows i and j then match when |f_i - f_j| <= tolerances + r_i + r_j.  The result
    divides n (n itself when the sequence has no shorter period).

    Every divisor s of n is tested on all n rows (exact, no sampling); the first
    ``_QUICK_REJECT_ROWS`` rows are compared first in plain Python, which rejects most shifts of
    an asymmetric sequence without a numpy call and never changes the verdict.
    """
    f = np.asarray(features, dtype=np.float64)
    f = f.reshape(len(f), -1)
    n, width = f.shape
    if n < 2:
        return n
    tol = np.asarray(tolerances, dtype=np.float64)
    tol_list = tol.tolist() if tol.ndim else [float(tol)] * width
    if row_tolerances is None:
        rows = None
        table = f
    else:
        rows = np.asarray(row_tolerances, dtype=np.float64).reshape(f.shape)
        table = np.concatenate((f, rows), axis=1)    # each row: features, then tolerances
    doubled = np.concatenate((table, table))        # doubled[i + s] = table[(i + s) % n]
    listed = doubled.tolist() if n <= _LISTED_ROWS else None
    head = doubled[:_QUICK_REJECT_ROWS].tolist()
    for shift in range(1, n):
        if n % shift:
            continue
        shifted = (listed[shift:shift + len(head)] if listed else
                   doubled[shift:shift + len(head)].tolist())
        if rows is None:
            similar = all(abs(a[c] - b[c]) <= t for a, b in zip(head, shifted)
                          for c, t in enumerate(tol_list))
        else:
            similar = all(abs(a[c] - b[c]) <= t + a[width + c] + b[width + c]
                          for a, b in zip(head, shifted) for c, t in enumerate(tol_list))
        if not similar:
            continue
        other = doubled[shift:shift + n]
        if rows is None:
            if np.all(np.abs(f - other) <= tol):
                return shift
        elif np.all(np.abs(f - other[:, :width]) <= tol + rows + other[:, width:]):
            return shift
    return n


def rotational_symmetry_order(hull: np.ndarray, *, length_rtol: float = LENGTH_RTOL,
                              angle_tol: float = ANGLE_TOL, length_tol: float = 0.0) -> int:
    """The order r >= 1 of the rotation group of a convex polygon given counter-clockwise.

    Edge lengths are compared relative to the perimeter (``length_rtol``) and within
    ``length_tol`` (m), turning angles absolutely (``angle_tol``, rad) and within what
    ``length_tol`` implies for the two edges at each vertex.
    """
    v = np.asarray(hull, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise InputError(f'symmetry needs a polygon of at least 3 vertices; got shape {v.shape}')
    edges = np.concatenate((v[1:], v[:1])) - v
    length = np.hypot(edges[:, 0], edges[:, 1])
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    turn = wrap(np.concatenate((gamma[1:], gamma[:1])) - gamma)
    perimeter = length.sum()
    features = np.stack([length / perimeter, turn], axis=1)
    rows = None
    if length_tol > 0.0:                    # each row: half of what two rows may differ by
        nu = direction_tolerances(length_tol, length)
        rows = np.stack([np.full(len(v), 0.5 * length_tol / perimeter),
                         nu + np.concatenate((nu[1:], nu[:1]))], axis=1)
    return len(v) // smallest_cyclic_shift(features, [length_rtol, angle_tol], rows)


def squeeze_period(r: int) -> float:
    """Period of the squeeze function of an r-fold symmetric part: 2 pi / (r (1 + r mod 2)).

    d always has period pi, so an odd r gives pi / r and an even r gives 2 pi / r.
    """
    if int(r) != r or r < 1:
        raise InputError(f'a symmetry order must be an integer >= 1, got {r!r}')
    r = int(r)
    return 2.0 * math.pi / (r * (1 + r % 2))
