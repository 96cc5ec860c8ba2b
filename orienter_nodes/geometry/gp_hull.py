"""Convex hull of a GP-part as its support function (Rao 1993, Sec. 3.3: the part acts as its
convex hull, which is again bounded by segments and circular arcs).

The hull is stored the way every function of the jaws needs it, by outward normal angle alpha:
the hull's support point in direction e(alpha) = (cos alpha, sin alpha) is, on each *support
piece*, either a fixed hull vertex or the point c + r e(alpha) of a hull arc of centre c and
radius r.  A vertex is a piece of radius 0, so on every piece

    h(alpha) = c . e(alpha) + r,

and a hull segment is where the support point jumps from one piece to the next (its normal
angle is the boundary between them).  Only the vertices and the outward-bowing arcs (positive
bulge on the counter-clockwise outline) can be extreme points, so the hull is the upper envelope
of their support functions: a vertex supports in every direction, an arc only over the normal
angles it spans.  The envelope is built by divide and conquer; two pieces c1, r1 and c2, r2 cross
where (c1 - c2) . e(alpha) = r2 - r1, solved in closed form, so the hull is exact (no sampling).
"""

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL

_TANGENT_RTOL = 1e-12
"""Two support functions whose crossing equation has |cos| within this of 1 touch, not cross."""


@dataclass(frozen=True)
class SupportPieces:
    """The support function of a convex GP-part, piecewise over the normal angle alpha.

    ``starts`` (k,): sorted in [0, 2 pi), piece j covers [starts[j], starts[j + 1]) (the last
    wraps to starts[0] + 2 pi); ``centres`` (k, 2) and ``radii`` (k,): h = c . e(alpha) + r on
    the piece (r = 0: a vertex).  ``scale``: the part's size (bounding-box extent).
    """

    starts: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    scale: float

    def piece_at(self, alpha) -> np.ndarray:
        """Index of the piece supporting in direction alpha (rad; scalar or array)."""
        a = wrap(np.asarray(alpha, dtype=np.float64))
        return np.searchsorted(self.starts, a, side='right') - 1   # -1: the wrapping piece

    def support(self, alpha):
        """h(alpha) = max over the part of x . e(alpha)."""
        k = self.piece_at(alpha)
        a = np.asarray(alpha, dtype=np.float64)
        c = self.centres[k]
        return (c[..., 0] * np.cos(a) + c[..., 1] * np.sin(a) + self.radii[k])[()]

    def outline(self) -> GPPart:
        """The hull as a counter-clockwise GP outline (vertices and bulges)."""
        points, bulges = [], []
        k = len(self.starts)
        ends = np.append(self.starts[1:], self.starts[0] + TWO_PI)
        for j in range(k):
            c, r = self.centres[j], float(self.radii[j])
            a0, a1 = float(self.starts[j]), float(ends[j])
            first = c + r * np.array([math.cos(a0), math.sin(a0)])
            if points and np.hypot(*(first - points[-1])) <= LENGTH_RTOL * self.scale:
                points.pop()
                bulges.pop()
            points.append(first)
            bulges.append(math.tan(0.25 * (a1 - a0)) if r > 0.0 else 0.0)
            if r > 0.0:
                points.append(c + r * np.array([math.cos(a1), math.sin(a1)]))
                bulges.append(0.0)
        if len(points) > 2 and np.hypot(*(points[0] - points[-1])) <= LENGTH_RTOL * self.scale:
            points.pop()
            bulges.pop()
        return GPPart.from_bulges(np.array(points), bulges)


def gp_convex_hull(part: GPPart) -> SupportPieces:
    """The convex hull of ``part`` as ``SupportPieces`` (exact; O(n log n) by divide and
    conquer over the n vertices and arcs)."""
    centres = [tuple(v) for v in part.vertices.tolist()]
    radii = [0.0] * len(centres)
    domains = [None] * len(centres)                 # None: every direction
    for _, arc in part.arcs():
        if arc.sweep > 0.0:                         # bows outwards: may be on the hull
            centres.append(arc.centre)
            radii.append(arc.radius)
            domains.append((arc.start_angle, arc.start_angle + arc.sweep))
    c = np.array(centres, dtype=np.float64)
    r = np.array(radii, dtype=np.float64)
    scale = max(float(np.max(np.ptp(part.vertices, axis=0))), 2.0 * float(np.max(r)))
    envelopes = [_single(j, domains[j]) for j in range(len(c))]
    while len(envelopes) > 1:
        merged = [_merge(envelopes[i], envelopes[i + 1], c, r)
                  for i in range(0, len(envelopes) - 1, 2)]
        if len(envelopes) % 2:
            merged.append(envelopes[-1])
        envelopes = merged
    starts, owner = _compressed(envelopes[0], c, r, scale)
    if any(j < 0 for j in owner):
        raise InputError('the outline has no convex hull in some direction (internal error: '
                         'the vertices support every direction)')
    return SupportPieces(np.array(starts), c[owner], r[owner], scale)


def _single(j: int, domain) -> list[tuple[float, int]]:
    """The envelope of one support function: [(start, owner)], owner -1 where undefined."""
    if domain is None:
        return [(0.0, j)]
    lo, hi = domain
    lo_w = float(wrap(lo))
    hi_w = lo_w + (hi - lo)
    if hi_w <= TWO_PI:
        cells = [(0.0, -1), (lo_w, j)] + ([(hi_w, -1)] if hi_w < TWO_PI else [])
    else:
        cells = [(0.0, j), (hi_w - TWO_PI, -1), (lo_w, j)]
    # Of cells starting at the same angle the last one holds.
    return [cell for k, cell in enumerate(cells)
            if k + 1 == len(cells) or cell[0] < cells[k + 1][0]]


def _merge(e1, e2, c, r) -> list[tuple[float, int]]:
    """Upper envelope of two envelopes over [0, 2 pi)."""
    cuts = sorted({s for s, _ in e1} | {s for s, _ in e2})
    out = []
    i1 = i2 = 0
    for k, lo in enumerate(cuts):
        hi = cuts[k + 1] if k + 1 < len(cuts) else TWO_PI
        while i1 + 1 < len(e1) and e1[i1 + 1][0] <= lo:
            i1 += 1
        while i2 + 1 < len(e2) and e2[i2 + 1][0] <= lo:
            i2 += 1
        f, g = e1[i1][1], e2[i2][1]
        if f < 0 or g < 0:
            out.append((lo, max(f, g)))
            continue
        splits = [lo] + [x for x in _crossings(f, g, c, r) if lo < x < hi] + [hi]
        splits.sort()
        for a, b in zip(splits[:-1], splits[1:]):
            mid = 0.5 * (a + b)
            diff = ((c[f, 0] - c[g, 0]) * math.cos(mid) + (c[f, 1] - c[g, 1]) * math.sin(mid)
                    + r[f] - r[g])
            out.append((a, f if diff >= 0.0 else g))
    return out


def _crossings(f: int, g: int, c, r) -> list[float]:
    """Angles in [0, 2 pi) where support functions f and g are equal and cross."""
    dx, dy = c[f, 0] - c[g, 0], c[f, 1] - c[g, 1]
    dist = math.hypot(dx, dy)
    if dist == 0.0:
        return []
    k = (r[g] - r[f]) / dist
    if abs(k) >= 1.0 - _TANGENT_RTOL:
        return []
    base, spread = math.atan2(dy, dx), math.acos(k)
    return [float(wrap(base + spread)), float(wrap(base - spread))]


def _compressed(envelope, c, r, scale: float) -> tuple[list[float], list[int]]:
    """Merge neighbouring cells of one support function (or of functions equal to round-off)
    and drop cells narrower than ``ANGLE_TOL`` (round-off at tangencies)."""
    cells = [(s, j) for k, (s, j) in enumerate(envelope)
             if (envelope[k + 1][0] if k + 1 < len(envelope) else TWO_PI) - s > ANGLE_TOL]
    tol = LENGTH_RTOL * scale

    def same(a: int, b: int) -> bool:
        return (a == b or (a >= 0 and b >= 0 and abs(r[a] - r[b]) <= tol
                           and math.hypot(c[a, 0] - c[b, 0], c[a, 1] - c[b, 1]) <= tol))

    starts, owner = [], []
    for s, j in cells:
        if owner and same(owner[-1], j):
            continue
        starts.append(s)
        owner.append(j)
    if len(owner) > 1 and same(owner[0], owner[-1]):
        # The first cell continues the last one across alpha = 0: the last piece wraps.
        starts.pop(0)
        owner.pop(0)
    return starts, owner
