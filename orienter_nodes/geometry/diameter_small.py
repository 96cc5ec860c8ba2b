"""Plain-Python pieces of the diameter function for small hulls, operation for operation.

``DiameterFunction`` (``geometry.diameter``) is vectorised with numpy; for a hull of a few dozen
vertices numpy's per-call overhead dominates, so it computes the same quantities here with Python
floats: the same IEEE double operations in the same order, ``%`` for ``np.mod`` (both are fmod
adjusted to the divisor's sign), ``bisect_right`` for ``searchsorted(side='right')`` on the
non-decreasing normal angles and sequential sums for ``cumsum``.  The transcendental functions
(arctan2, hypot, sin, cos) are still numpy's, each one vectorised call, because ``math``'s
versions can differ from numpy's in the last bit.  The results are identical, bit for bit
(checked against the vectorised code in test/test_geometry_small_paths.py).
"""

import math
from bisect import bisect_right

import numpy as np

from orienter_nodes.geometry.angles import TWO_PI, wrap_float
from orienter_nodes.geometry.tolerances import ANGLE_TOL

HALF_TURN = math.pi


def transition_orientations(gamma: list[float]) -> list[float]:
    """``diameter._transition_orientations`` on a list of edge directions."""
    top = HALF_TURN - ANGLE_TOL
    phi = sorted(0.0 if p > top else p for p in (-g % HALF_TURN for g in gamma))
    return phi[:1] + [q for p, q in zip(phi, phi[1:]) if q - p > ANGLE_TOL]


def antipodal_pairs(gamma: list[float], breakpoints: list[float],
                    ends: list[float]) -> list[tuple[int, int]]:
    """``diameter._antipodal_pairs`` on lists: (top, bottom) vertex indices per piece."""
    n = len(gamma)
    turn = [wrap_float(b - a, TWO_PI) for a, b in zip(gamma, gamma[1:] + gamma[:1])]
    offset = gamma[0] - 0.5 * math.pi
    normal = [offset + 0.0]
    total = None
    for t in turn[:-1]:
        total = t if total is None else total + t
        normal.append(offset + total)
    base = normal[0]

    def support(direction: float) -> int:
        return bisect_right(normal, base + wrap_float(direction - base, TWO_PI)) % n

    pairs = []
    for b, c in zip(breakpoints, ends):
        alpha = 0.5 * math.pi - 0.5 * (b + c)
        pairs.append((support(alpha), support(alpha + math.pi)))
    return pairs


def classify_extrema(breakpoints: list[float], ends: list[float], chords: np.ndarray):
    """(indices of the minimum pieces, maxima sorted) as ``DiameterFunction._classify_extrema``.

    Returns None when a chord has zero length (the vectorised code then decides) and raises
    ``ValueError`` (the caller words the error) when every slope is zero.
    """
    z = len(breakpoints)
    wx, wy = chords[:, 0], chords[:, 1]
    amplitude = np.hypot(wx, wy).tolist()
    if min(amplitude) == 0.0:
        return None
    angles = np.array(breakpoints + ends[-1:])
    cos_e, sin_e = np.cos(angles).tolist(), np.sin(angles).tolist()
    wxl, wyl = wx.tolist(), wy.tolist()
    where, positive = [], []
    for k in range(z):
        x, y, a = wxl[k], wyl[k], amplitude[k]
        for i, s in ((2 * k, (x * cos_e[k] - y * sin_e[k]) / a),
                     (2 * k + 1, (x * cos_e[k + 1] - y * sin_e[k + 1]) / a)):
            if s > ANGLE_TOL or s < -ANGLE_TOL:
                where.append(i)
                positive.append(s > 0.0)
    if not where:
        raise ValueError('constant diameter function')
    min_pieces, max_pieces = [], []
    for i, p, q in zip(where, positive, positive[1:] + positive[:1]):
        if p != q:
            (max_pieces if p else min_pieces).append(i // 2)
    min_pieces = [(k + 1) % z for k in min_pieces]
    if not max_pieces:
        return min_pieces, []
    tops = np.arctan2(wx[max_pieces], wy[max_pieces]).tolist()
    maxima = []
    for k, t in zip(max_pieces, tops):
        lo, hi = breakpoints[k], ends[k]
        mid = 0.5 * (lo + hi)
        top = mid + (wrap_float(t - mid + math.pi, TWO_PI) - math.pi)
        top = min(max(top, lo), hi)
        maxima.append(wrap_float(top, HALF_TURN))
    maxima.sort()
    return min_pieces, maxima
