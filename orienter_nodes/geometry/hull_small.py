"""Plain-Python convex hull for small outlines, operation for operation the vectorised one.

For a few dozen points numpy's per-call overhead (about a microsecond) dominates the hull
(``geometry.hull``), so ``convex_hull`` hands small inputs to ``small_hull``.  It is the *same*
algorithm, not merely an equivalent one: the sort by (x, y) keeping the first of each run of equal
points, the split by the line from the first to the last point, the monotone chain done in
passes that each drop, at once, every vertex that does not turn left by more than ``area_tol``
(``_MAX_VECTOR_PASSES`` of them, then the sequential loop), and the simplification passes that
drop repeats (length at most ``length_tol``) and then collinear vertices.  Every cross product is
formed with the same float64 operations in the same order (Python floats are IEEE doubles, as
numpy's), so the hull is identical, bit for bit.  The one transcendental function, the length
``hypot``, is numpy's: it is evaluated only for an edge whose both components are within
``length_tol`` (otherwise hypot >= max(|dx|, |dy|) > length_tol decides without it).
"""

import numpy as np

Point = list[float]


def small_hull(points: list[Point], area_tol: float, length_tol: float,
               max_passes: int) -> tuple[list[Point], int]:
    """(hull vertices CCW from the lexicographically smallest, number of distinct points)."""
    pts = _sorted_distinct(points)
    if len(pts) < 3:
        return [], len(pts)
    return _simplified(_monotone_chain(pts, area_tol, max_passes), area_tol, length_tol), len(pts)


def _cross(o: Point, a: Point, b: Point) -> float:
    """z-component of (a - o) x (b - o); positive for a left (CCW) turn."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _sorted_distinct(points: list[Point]) -> list[Point]:
    """Points sorted by (x, y) (stable) with exact repeats removed (the first of a run kept)."""
    pts = sorted(points)
    distinct = pts[:1]
    for p in pts[1:]:
        if p != distinct[-1]:
            distinct.append(p)
    return distinct


def _monotone_chain(pts: list[Point], area_tol: float, max_passes: int) -> list[Point]:
    """Counter-clockwise hull of sorted distinct points: lower chain, then upper chain."""
    (ox, oy), (lx, ly) = pts[0], pts[-1]
    ux, uy = lx - ox, ly - oy                       # _cross(first, last, p), inlined
    side = [ux * (p[1] - oy) - uy * (p[0] - ox) for p in pts]
    lower = _convex_chain([p for p, s in zip(pts, side) if s <= 0.0], area_tol, max_passes)
    upper = _convex_chain([p for p, s in zip(pts, side) if s >= 0.0][::-1], area_tol,
                          max_passes)
    return lower[:-1] + upper[:-1]


def _convex_chain(chain: list[Point], area_tol: float, max_passes: int) -> list[Point]:
    """Keep the vertices of an x-monotone chain that turn strictly left (one half-hull)."""
    for _ in range(max_passes):
        if len(chain) < 3:
            return chain
        kept = [chain[0]]
        kept += [b for (ax, ay), b, (cx, cy) in zip(chain, chain[1:], chain[2:])
                 if (b[0] - ax) * (cy - ay) - (b[1] - ay) * (cx - ax) > area_tol]
        if len(kept) == len(chain) - 1:
            return chain
        kept.append(chain[-1])
        chain = kept
    kept = []
    for p in chain:
        while len(kept) >= 2 and _cross(kept[-2], kept[-1], p) <= area_tol:
            kept.pop()
        kept.append(p)
    return kept


def _simplified(hull: list[Point], area_tol: float, length_tol: float) -> list[Point]:
    """Drop vertices that repeat their predecessor, else those collinear with their neighbours."""
    while len(hull) >= 3:
        before = hull[-1:] + hull[:-1]
        drop = [abs(px - qx) <= length_tol and abs(py - qy) <= length_tol
                and _is_repeat(px - qx, py - qy, length_tol)
                for (px, py), (qx, qy) in zip(hull, before)]
        if not any(drop):
            after = hull[1:] + hull[:1]
            drop = [(px - qx) * (ry - qy) - (py - qy) * (rx - qx) <= area_tol
                    for (px, py), (qx, qy), (rx, ry) in zip(hull, before, after)]
            if not any(drop):
                break
        if all(drop):
            return []
        hull = [p for p, d in zip(hull, drop) if not d]
    return hull


def _is_repeat(dx: float, dy: float, length_tol: float) -> bool:
    """hypot(dx, dy) <= length_tol with numpy's hypot (the vectorised hull's); called only when
    |dx| and |dy| are both within length_tol (otherwise hypot >= max(|dx|, |dy|) decides)."""
    return bool(np.hypot(dx, dy) <= length_tol)
