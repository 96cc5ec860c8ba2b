"""Registration mark on a rod by the lower envelope of parabolas (Rao 1993, Sec. 3.6.1).

A rod of length l has end A at the origin of its frame and lies along the frame's x-axis.  Pose
T_i puts A at (a_i, b_i) with angle t_i, so the point at distance x goes to
(a_i + x cos t_i, b_i + x sin t_i) and, expanding the square,

    d_ij^2(x) = C0 x^2 + C1 x + C2,   C0 = 2 (1 - cos(t_i - t_j)),
    C1 = 2 [(a_i - a_j)(cos t_i - cos t_j) + (b_i - b_j)(sin t_i - sin t_j)],
    C2 = (a_i - a_j)^2 + (b_i - b_j)^2.

The lower envelope of the N upward parabolas on [0, l] has at most 2N - 1 pieces (Lemma 24,
lambda_2(N) = 2N - 1, App. C).  It is built by divide and conquer: sort by vertex abscissa,
recurse on halves, and merge the two sub-envelopes in linear time (Lemma 25).  The dissertation's
merge assumes a single crossing; two parabolas can cross twice, so the merge here is a sweep over
the union of breakpoints that splits each elementary interval at the (at most two) crossings.
Every piece is convex or constant, so the envelope's maximum lies at a piece endpoint (Thm 21:
O(k^2 log k)).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.transforms import transform_points
from orienter_nodes.planning.mark_placement import (
    MAX_POSES, MarkPlacement, distance_functions, mark_separation, validate_poses,
    validate_sensor_accuracy)

LENGTH_TOL = 1e-12
"""Relative tolerance (fraction of the rod length) below which breakpoints are merged."""


@dataclass(frozen=True)
class Piece:
    """One interval [start, end] of the envelope and the parabola index that attains it there."""

    start: float
    end: float
    index: int


def rod_parabolas(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (N, 3) of C0 x^2 + C1 x + C2 for every pose pair, and the pairs (N, 2).

    These are the distance functions A |p|^2 + D x + E y + F of ``mark_placement`` on the line
    y = 0: (C0, C1, C2) = (A, D, F).
    """
    functions = distance_functions(poses)
    return functions.coefficients[:, [0, 1, 3]], functions.pairs


def _value(coeffs: np.ndarray, index: int, x: float) -> float:
    c0, c1, c2 = coeffs[index]
    return (c0 * x + c1) * x + c2


def _crossings(coeffs: np.ndarray, f: int, g: int, lo: float, hi: float) -> list[float]:
    """Roots of d_f - d_g strictly inside (lo, hi), sorted."""
    a, b, c = coeffs[f] - coeffs[g]
    scale = max(abs(a), abs(b), abs(c))
    if scale == 0.0:
        return []
    a, b, c = a / scale, b / scale, c / scale
    if abs(a) <= 1e-14:
        roots = [-c / b] if abs(b) > 1e-14 else []
    else:
        disc = b * b - 4.0 * a * c
        if disc < 0:
            return []
        q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
        roots = [q / a] + ([c / q] if q != 0 else [])
    return sorted(r for r in roots if lo < r < hi)


def _coalesce(pieces: list[Piece], eps: float) -> list[Piece]:
    out: list[Piece] = []
    for p in pieces:
        if p.end - p.start <= eps and out:
            continue
        if out and out[-1].index == p.index:
            out[-1] = Piece(out[-1].start, p.end, p.index)
        else:
            out.append(p)
    return out


def merge_envelopes(coeffs: np.ndarray, left: list[Piece], right: list[Piece],
                    eps: float) -> list[Piece]:
    """Lower envelope of two envelopes over the same interval in linear time (Lemma 25)."""
    cuts = sorted({p.end for p in left} | {p.end for p in right})
    out: list[Piece] = []
    il = ir = 0
    start = left[0].start
    for end in cuts:
        if end - start <= eps:
            continue
        while left[il].end < end - eps:
            il += 1
        while right[ir].end < end - eps:
            ir += 1
        f, g = left[il].index, right[ir].index
        bounds = [start] + _crossings(coeffs, f, g, start, end) + [end]
        for lo, hi in zip(bounds[:-1], bounds[1:]):
            mid = 0.5 * (lo + hi)
            out.append(Piece(lo, hi, f if _value(coeffs, f, mid) <= _value(coeffs, g, mid)
                             else g))
        start = end
    return _coalesce(out, eps)


def lower_envelope(coeffs: np.ndarray, length: float) -> list[Piece]:
    """Envelope of parabolas on [0, length] by divide and conquer (Lemmas 24-25, Thm 21)."""
    coeffs = np.asarray(coeffs, dtype=float)
    eps = LENGTH_TOL * length
    with np.errstate(divide='ignore', invalid='ignore'):
        vertex = np.where(coeffs[:, 0] > 0, -coeffs[:, 1] / (2.0 * coeffs[:, 0]), 0.0)
    order = list(np.argsort(vertex, kind='stable'))

    def build(idx: list[int]) -> list[Piece]:
        if len(idx) == 1:
            return [Piece(0.0, float(length), int(idx[0]))]
        half = len(idx) // 2
        return merge_envelopes(coeffs, build(idx[:half]), build(idx[half:]), eps)

    return build(order)


def place_rod_mark(length: float, poses, *, sensor_accuracy: float = 0.0,
                   max_poses: int = MAX_POSES) -> MarkPlacement:
    """Exact registration mark on a rod [0, length] along its x-axis (Rao 1993, Thm 21).

    ``poses`` rows (x, y, psi) place the rod's end A at (x, y) with direction psi.  The returned
    point is (x*, 0) in the rod frame.  ``region`` is None: no admissible region is built for
    a rod.
    """
    if not (isinstance(length, (int, float)) and math.isfinite(length) and length > 0):
        raise InputError(f'the rod length must be a positive finite number; got {length!r}')
    return place_rod_mark_between((0.0, 0.0), (float(length), 0.0), poses,
                                  sensor_accuracy=sensor_accuracy, max_poses=max_poses)


def place_rod_mark_between(a: Sequence[float], b: Sequence[float], poses, *,
                           sensor_accuracy: float = 0.0,
                           max_poses: int = MAX_POSES) -> MarkPlacement:
    """`place_rod_mark` for a rod given by its two end points in the part frame."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InputError('the rod end points must be finite')
    length = float(np.hypot(*(b - a)))
    if length <= 0:
        raise InputError('the rod end points coincide; a rod needs a positive length')
    sensor_accuracy = validate_sensor_accuracy(sensor_accuracy)
    poses = validate_poses(poses, max_poses=max_poses, scale=length)
    # Express the poses in the rod's own frame (A at the origin, rod along +x).
    theta = math.atan2(b[1] - a[1], b[0] - a[0])
    rod_poses = np.column_stack([transform_points(poses, a), poses[:, 2] + theta])
    coeffs, pairs = rod_parabolas(rod_poses)
    pieces = lower_envelope(coeffs, length)
    ends = np.array([p.start for p in pieces] + [pieces[-1].end])
    owner = [p.index for p in pieces] + [pieces[-1].index]
    values = np.array([_value(coeffs, k, x) for k, x in zip(owner, ends)])
    best = int(np.argmax(values))
    x = float(ends[best])
    direction = (b - a) / length
    point = a + x * direction
    all_values = (coeffs[:, 0] * x + coeffs[:, 1]) * x + coeffs[:, 2]
    m, separation, closest = mark_separation(all_values, pairs, length)
    return MarkPlacement((float(point[0]), float(point[1])), separation, m, poses, closest,
                         sensor_accuracy, separation > sensor_accuracy, None, len(ends))

