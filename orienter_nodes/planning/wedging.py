"""Where a polygon wedges between two jaws with Coulomb friction: the contact-chord condition.

A squeezed part touching the lower jaw at one vertex and the upper jaw at another stays where it
is when the chord between the two contacts lies inside both friction cones, i.e. within the
friction angle alpha = atan mu of the jaws' normal (the condition Rao 1993, Sec. 3.5.2 gives for
wedging, after Brost 1988).  Rao 1993, Sec. 3.5.1 places these *friction orientations* within
alpha of the ends of the steps of Gamma: at an end d has a maximum and the chord is normal to
the jaws.  The chord condition finds those, and also where the text's rule misses them.
Passing an edge that is flush with a jaw but not stable, the contact moves from one end of the
edge to the other.  The new chord can then lie inside the cones at once, although d has no
maximum there.  Near a stable edge whose opposite vertex lies close above one of its ends, the
part wedges before it gets there.  The simulated gripper's Coulomb contacts show both
(bench/results/friction.md).

Within one contact pair the chord turns with the part, so its angle to the jaw normal is
phi - phi* (phi* the orientation at which the pair's chord is normal to the jaws).  The
orientations are therefore exact intervals between the orientations at which an edge lies flush
with a jaw (docs/conventions.md: an edge of direction gamma is flush at phi = -gamma mod pi).
"""

from __future__ import annotations

import math

import numpy as np

from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.tolerances import ANGLE_TOL


def wedging_orientations(hull, alpha: float) -> np.ndarray:
    """Intervals [lo, hi] (rad, shape (k, 2), sorted by lo in [0, 2 pi), hi possibly past
    2 pi, touching ones merged) of relative orientation phi at which the convex polygon
    ``hull`` ((n, 2), counter-clockwise) wedges at friction angle ``alpha`` (rad, >= 0)."""
    hull = np.asarray(hull, dtype=np.float64)
    if alpha <= 0.0:
        return np.zeros((0, 2))
    edges = np.roll(hull, -1, axis=0) - hull
    flush = np.mod(np.concatenate([-np.arctan2(edges[:, 1], edges[:, 0])] * 2)
                   + np.repeat([0.0, math.pi], len(hull)), TWO_PI)
    cuts = np.unique(flush)
    his = np.append(cuts[1:], cuts[0] + TWO_PI)
    keep = his - cuts > ANGLE_TOL
    los, his = cuts[keep], his[keep]
    mid = 0.5 * (los + his)
    heights = (np.sin(mid)[:, None] * hull[None, :, 0]
               + np.cos(mid)[:, None] * hull[None, :, 1])
    chord = hull[np.argmax(heights, axis=1)] - hull[np.argmin(heights, axis=1)]
    normal_at = math.pi / 2 - np.arctan2(chord[:, 1], chord[:, 0])
    normal_at = mid + np.mod(normal_at - mid + math.pi, TWO_PI) - math.pi
    lo = np.maximum(los, normal_at - alpha)
    hi = np.minimum(his, normal_at + alpha)
    inside = lo <= hi
    return merged_intervals(lo[inside], hi[inside])


def periodic_orientations(zones, period: float) -> np.ndarray:
    """``zones`` ((k, 2), as ``wedging_orientations`` gives them) made ``period``-periodic:
    the orientations that every turn of them by a multiple of ``period`` (which divides 2 pi)
    holds.

    A hull that is symmetric only within the planner's tolerances, as a sensed outline is, gets
    the period of its symmetry in its squeeze function: the planner rounds it to the symmetric
    part.  The chord condition, read off the raw vertices, would break that symmetry by a hair,
    leaving Gamma_f with a longer period, and a zone that reaches a fixed point by that hair
    would hold it.  Keeping what all the copies agree on rounds the zones as the squeeze
    function was rounded; they differ from the raw ones only within the tolerance that found
    the symmetry.  Exactly symmetric zones come back unchanged.
    """
    zones = np.asarray(zones, dtype=np.float64).reshape(-1, 2)
    turns = int(round(TWO_PI / period))
    kept = zones
    for turn in range(1, turns):
        if len(kept) == 0:
            break
        kept = _intersection(kept, zones + turn * period)
    return kept


def _intersection(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The orientations both interval sets ((k, 2), on the circle) hold, merged."""
    lifted = np.concatenate([b + TWO_PI * t for t in (-2, -1, 0, 1, 2)])
    lo = np.maximum(a[:, None, 0], lifted[None, :, 0])
    hi = np.minimum(a[:, None, 1], lifted[None, :, 1])
    both = lo < hi
    return merged_intervals(lo[both], hi[both])


def merged_intervals(lo, hi) -> np.ndarray:
    """Intervals [lo, hi] on the circle, sorted by lo in [0, 2 pi), overlapping or touching
    ones (within ``ANGLE_TOL``) merged, across 2 pi too; the whole circle is [[0, 2 pi]]."""
    lo, hi = np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)
    if len(lo) == 0:
        return np.zeros((0, 2))
    shift = np.floor(lo / TWO_PI) * TWO_PI
    lo, hi = lo - shift, hi - shift
    order = np.argsort(lo)
    lo, hi = lo[order], hi[order]
    out = [[lo[0], hi[0]]]
    for a, b in zip(lo[1:], hi[1:]):
        if a <= out[-1][1] + ANGLE_TOL:
            out[-1][1] = max(out[-1][1], b)
        else:
            out.append([a, b])
    if len(out) > 1 and out[-1][1] >= out[0][0] + TWO_PI - ANGLE_TOL:
        last = out.pop()                            # wraps onto the first
        out[0] = [last[0] - TWO_PI, max(out[0][1], last[1] - TWO_PI)]
        if out[0][0] < 0.0:
            out = out[1:] + [[out[0][0] + TWO_PI, out[0][1] + TWO_PI]]
    if out[-1][1] - out[0][0] >= TWO_PI - ANGLE_TOL and len(out) == 1:
        return np.array([[0.0, TWO_PI]])
    return np.array(out)
