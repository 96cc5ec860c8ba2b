"""Polygons with a given diameter function (Rao 1993, Sec. 2.1, Theorems 3 and 5).

By Theorem 4 a polygon's d is fixed by its ANGLES (edge orientations mod pi) and PARTIALS
(total edge length at each), so every construction here keeps both:

* ``central_symmetrisation``: Theorem 3's "if" direction (Fig. 2.1): the centrally symmetric
  polygon with edges +-(PARTIALS_j / 2) e(gamma_j), one pair per breakpoint;
* ``triangle_to_hexagon`` and ``quadrilateral_to_octagon``: Theorem 5 (Fig. 2.3), the families
  of other parts with the diameter function of a triangle or a quadrilateral;
* ``reversed_edges``: the principle behind Theorem 6 (Fig. 2.5): reversing edges that sum to
  zero keeps every edge's orientation and length, so a minimal polygon can have a minimal
  twin.
"""

from __future__ import annotations

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.tolerances import AREA_RTOL, LENGTH_RTOL
from orienter_nodes.planning.design.diameter_data import MAX_BREAKPOINTS, slope_jumps, validity


def central_symmetrisation(breakpoints, values) -> np.ndarray:
    """The centrally symmetric polygon (CCW, centred on the origin) whose diameter function
    has the given breakpoints (rad, [0, pi)) and values; ``InputError`` if they are not a valid
    diameter function (Theorem 3).  Its 2 Z edges are +-(PARTIALS_j / 2) e(-phi_j): the edge
    flush at phi_j has direction -phi_j in this project's convention."""
    verdict = validity(breakpoints, values)
    if not verdict.valid:
        raise InputError('not a valid diameter function (Rao 1993, Thm 3): '
                         + '; '.join(verdict.reasons))
    phi = np.asarray(breakpoints, dtype=np.float64)
    half = 0.5 * slope_jumps(phi, values)
    direction = np.concatenate((-phi, np.pi - phi))
    length = np.concatenate((half, half))[:, None]
    return _polygon_from_edges(length * np.stack((np.cos(direction), np.sin(direction)), 1))


def triangle_to_hexagon(triangle, x: float) -> np.ndarray:
    """Hexagon BDECGF with the diameter function of triangle ABC (Rao 1993, Thm 5, Fig. 2.3),
    CCW.  D on AB and E on AC with DE parallel to BC and |DE| = x |BC|; H is A reflected through
    the midpoint of BC; F on BH and G on CH with |FG| = (1 - x) |BC|.  Then |DE| + |FG| = |BC|,
    |BD| + |GC| = |AB| and |EC| + |BF| = |AC|: the same ANGLES and PARTIALS (Theorem 4)."""
    a, b, c = _vertices(triangle, 3, 'triangle')
    x = _fraction(x, 'x')
    h = b + c - a
    d, e = a + x * (b - a), a + x * (c - a)
    f, g = h + (1.0 - x) * (b - h), h + (1.0 - x) * (c - h)
    return _convex_ccw(np.array([b, d, e, c, g, f]), 'hexagon BDECGF')


def quadrilateral_to_octagon(quadrilateral, x: float, y: float) -> np.ndarray:
    """An octagon with the diameter function of quadrilateral ABCD (Rao 1993, Thm 5, Fig. 2.3),
    CCW, centred on the origin.

    Each side of ABCD splits into two opposite parallel edges of the octagon: AB into x AB and
    -(1 - x) AB, BC into y BC and -(1 - y) BC (the text's |AE| + |CG| = |AB| and
    |CF| + |AH| = |CB|), CD and DA into p, 1 - p and q, 1 - q, where p and q close the
    polygon, (2x - 1) AB + (2y - 1) BC + (2p - 1) CD + (2q - 1) DA = 0.  The eight edges,
    sorted by direction as the general construction does (Fig. 2.4), make a convex octagon
    with the same ANGLES and PARTIALS (Theorem 4).  Our reading of Fig. 2.3: the figure's
    points J and I are fixed by these lengths.  ``InputError`` when p or q falls outside
    (0, 1): no octagon of this family for that x, y.
    """
    a, b, c, d = _vertices(quadrilateral, 4, 'quadrilateral')
    x, y = _fraction(x, 'x'), _fraction(y, 'y')
    ab, bc, cd, da = b - a, c - b, d - c, a - d
    rhs = -(2.0 * x - 1.0) * ab - (2.0 * y - 1.0) * bc
    p2, q2 = np.linalg.solve(np.stack((cd, da), axis=1), rhs)
    p, q = 0.5 * (p2 + 1.0), 0.5 * (q2 + 1.0)
    if not (0.0 < p < 1.0 and 0.0 < q < 1.0):
        raise InputError(f'x = {x:g}, y = {y:g} need the splits p = {p:g}, q = {q:g} of CD and '
                         'DA outside (0, 1): no octagon of this family')
    sides = np.stack((ab, bc, cd, da))
    share = np.array([x, y, p, q])[:, None]
    return _polygon_from_edges(np.concatenate((share * sides, (share - 1.0) * sides)))


def reversed_edges(hull, edges) -> np.ndarray:
    """The convex polygon (CCW, centred on the origin) with the edges of ``hull`` (CCW) whose
    indices are in ``edges`` (edge i runs from vertex i to vertex i + 1) reversed: the same
    ANGLES and PARTIALS, so the same d (Theorem 4).  The reversed edges must sum to zero
    (within ``LENGTH_RTOL`` of the perimeter), or the polygon would not close."""
    n = len(np.asarray(hull))
    if n > MAX_BREAKPOINTS:
        raise InputError(f'at most {MAX_BREAKPOINTS} vertices; got {n}')
    v = _vertices(hull, n, 'polygon')
    vectors = np.roll(v, -1, axis=0) - v
    chosen = np.zeros(len(v), dtype=bool)
    try:
        chosen[np.asarray(list(edges), dtype=np.intp)] = True
    except (IndexError, ValueError) as exc:
        raise InputError(f'edge indices must lie in 0..{len(v) - 1}: {exc}') from exc
    perimeter = float(np.hypot(vectors[:, 0], vectors[:, 1]).sum())
    if np.hypot(*vectors[chosen].sum(axis=0)) > LENGTH_RTOL * perimeter:
        raise InputError('the reversed edges must sum to zero, or the polygon does not close')
    return _polygon_from_edges(np.where(chosen[:, None], -vectors, vectors))


def _polygon_from_edges(edges: np.ndarray) -> np.ndarray:
    """The convex polygon (CCW, centred on the origin) whose edges are ``edges`` (closing
    vectors) taken in order of direction."""
    order = np.argsort(np.arctan2(edges[:, 1], edges[:, 0]) % TWO_PI, kind='stable')
    vertices = np.cumsum(edges[order], axis=0)
    return vertices - vertices.mean(axis=0)


def _vertices(points, n: int, what: str) -> np.ndarray:
    v = np.asarray(points, dtype=np.float64)
    if v.shape != (n, 2) or n < 3 or not np.all(np.isfinite(v)):
        raise InputError(f'a {what} needs {n} finite (x, y) vertices; got shape {v.shape}')
    return _convex_ccw(v, what)


def _fraction(value: float, name: str) -> float:
    value = float(value)
    if not 0.0 < value < 1.0:
        raise InputError(f'{name} must lie in (0, 1); got {value!r}')
    return value


def _convex_ccw(v: np.ndarray, what: str) -> np.ndarray:
    """``v`` turned counter-clockwise, or ``InputError`` if it is not strictly convex."""
    edges = np.roll(v, -1, axis=0) - v
    nxt = np.roll(edges, -1, axis=0)
    turns = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    scale = float(np.max(np.hypot(edges[:, 0], edges[:, 1]))) ** 2
    if np.all(turns < -AREA_RTOL * scale):
        return v[::-1].copy()
    if not np.all(turns > AREA_RTOL * scale):
        raise InputError(f'the {what} is not strictly convex')
    return v.copy()
