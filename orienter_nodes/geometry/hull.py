"""Validated convex hull of a planar outline.

A rigid part between parallel jaws behaves as its convex hull (Rao 1993, Sec. 1.4, assumption 2),
so every planner starts here.  The hull is Andrew's monotone chain, vectorised with numpy: after an
Akl-Toussaint prefilter (points strictly inside the polygon of 8 extreme points cannot be hull
vertices), each pass removes, all at once, every chain vertex that does not turn strictly left.
Each removed point lies on or above the segment between two other input points, so it is not a
hull vertex; removing several neighbours in one pass is safe for the same reason.  The passes stop
when the chain is convex (a few passes for typical input); a plain monotone-chain loop finishes
the rare input that needs more.

A part must also be thick enough to hold: ``min_width`` refuses a hull whose minimum width (the
minimum of its diameter function, attained with an edge flush: Rao 1993, Sec. 1.4.1) is below
it, so slivers and outlines that rounding makes barely non-collinear never reach a planner.
"""

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import AREA_RTOL, COLLINEAR_RTOL, LENGTH_RTOL

MAX_POINTS = 100_000
"""Default bound on the number of input points."""

MAX_VERTICES = 1024
"""Default bound on the number of hull vertices."""

_PREFILTER_MIN_POINTS = 64
_PREFILTER_DIRECTIONS = 8
_MAX_VECTOR_PASSES = 48


def convex_hull(points, *, max_points: int = MAX_POINTS, max_vertices: int = MAX_VERTICES,
                min_width: float = 0.0) -> np.ndarray:
    """Return the convex hull of ``points`` as an (m, 2) float64 array, counter-clockwise.

    The hull starts at the lexicographically smallest vertex and has no repeated or collinear
    vertices (tolerances ``LENGTH_RTOL`` and ``COLLINEAR_RTOL`` relative to the bounding-box
    diagonal).  Non-convex input gives its hull.

    Raises ``InputError`` for: input that is not an (n, 2) array of numbers, NaN or inf, more
    than ``max_points`` points, fewer than 3 distinct points, all points on one line (hull area at
    most ``AREA_RTOL`` * diagonal**2), a hull with more than ``max_vertices`` vertices, or one
    whose ``minimum_width`` is below ``min_width`` (m, the cell's unit; 0 accepts any width).
    """
    pts = _validated_points(points, max_points, max_vertices)
    if len(pts) < 3:
        raise InputError(f'the outline has only {len(pts)} point(s); a part needs at least 3 '
                         'points that are not all on one line')
    x, y = np.ascontiguousarray(pts[:, 0]), np.ascontiguousarray(pts[:, 1])
    scale = float(np.hypot(x.max() - x.min(), y.max() - y.min()))
    area_tol = COLLINEAR_RTOL * scale * scale
    if len(pts) > _PREFILTER_MIN_POINTS:
        pts = _drop_interior_points(pts, x, y, area_tol)
    pts = _sorted_distinct(pts)
    distinct = len(pts)
    if distinct >= 3:
        hull = _simplified(_monotone_chain(pts, area_tol), area_tol, LENGTH_RTOL * scale)
    if distinct < 3:
        raise InputError(f'the outline has only {distinct} distinct point(s); a part needs at '
                         'least 3 points that do not all lie on one line')
    if len(hull) < 3 or polygon_area(hull) <= AREA_RTOL * scale * scale:
        raise InputError(f'all {distinct} distinct points of the outline lie on one line (its '
                         'convex hull has zero area); a part needs a two-dimensional outline')
    if len(hull) > max_vertices:
        raise InputError(f'the convex hull of the outline has {len(hull)} vertices; at most '
                         f'{max_vertices} are allowed (simplify the outline)')
    if min_width > 0.0:
        width = minimum_width(hull)
        if not width >= min_width:
            raise InputError(f'the part is only {width:.3g} m wide at its narrowest, below the '
                             f'minimum part width {min_width:g} m (parameter min_part_width) '
                             'that parallel jaws can hold')
    return hull


def minimum_width(hull: np.ndarray) -> float:
    """Minimum width of a convex polygon (``convex_hull``'s output): the smallest distance
    between two parallel lines enclosing it, the minimum of its diameter function.

    The minimum is attained with an edge flush against one line (Rao 1993, Sec. 1.4.1, Thm 3:
    the minima of d are breakpoints), so it is the smallest, over the edges, of the distance of
    the farthest vertex from the edge's line.  That vertex is the support point in the edge's
    inward normal direction (rotating calipers), found by a binary search of the sorted
    outward-normal angles; its neighbours are compared too, so a tie (an opposite parallel
    edge) or round-off in the search cannot pick a nearer vertex.
    """
    v = np.asarray(hull, dtype=np.float64)
    edges = _rolled(v) - v
    length = np.hypot(edges[:, 0], edges[:, 1])
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    turn = np.mod(_rolled(gamma) - gamma, 2.0 * np.pi)         # exterior angle at vertex i + 1
    normal = gamma[0] - 0.5 * np.pi + np.concatenate(([0.0], np.cumsum(turn[:-1])))
    inward = normal[0] + np.mod(normal + np.pi - normal[0], 2.0 * np.pi)
    n = len(v)
    support = np.searchsorted(normal, inward, side='right') % n
    candidates = (support[:, None] + np.arange(-1, 2)[None, :]) % n
    rel = v[candidates] - v[:, None, :]
    height = (edges[:, None, 0] * rel[..., 1] - edges[:, None, 1] * rel[..., 0]) / length[:, None]
    return float(height.max(axis=1).min())


def maximum_width(hull: np.ndarray) -> float:
    """Maximum width of a convex polygon (``convex_hull``'s output), the part's size: the
    largest distance between two of its vertices, which is the largest width between parallel
    jaws, the maximum of its diameter function (Rao 1993, Sec. 1.4.1).

    Exact and independent of the pose: the vertex pairs are compared, a block of rows at a time
    so that memory stays linear.
    """
    hull = np.asarray(hull, dtype=np.float64)
    best = 0.0
    for start in range(0, len(hull), 256):
        gap = hull[start:start + 256, None, :] - hull[None, :, :]
        best = max(best, float(np.einsum('ijk,ijk->ij', gap, gap).max()))
    return float(np.sqrt(best))


def exceeds_size(points, size: float) -> float | None:
    """The size (``maximum_width``) of ``points`` when it is above ``size`` (m), else None.

    Cheap for the parts a cell sees: when the bounding box's diagonal is within ``size`` the part
    is, and nothing else is computed.  Otherwise the hull is built (so an outline that is no
    part at all gets ``convex_hull``'s reason) and measured."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        return None                     # no part at all: the planner says why
    extent = pts.max(axis=0) - pts.min(axis=0)
    if float(np.hypot(extent[0], extent[1])) <= size:
        return None
    width = maximum_width(convex_hull(pts, max_points=len(pts), max_vertices=len(pts)))
    return width if width > size else None


def polygon_area(vertices: np.ndarray) -> float:
    """Signed area of a polygon (shoelace formula); positive when counter-clockwise."""
    x, y = vertices[:, 0], vertices[:, 1]
    return 0.5 * float(np.dot(x, _rolled(y)) - np.dot(y, _rolled(x)))


def _rolled(a: np.ndarray, shift: int = 1) -> np.ndarray:
    """``np.roll(a, -shift, axis=0)`` (a[shift:] then a[:shift]) without its overhead."""
    return np.concatenate((a[shift:], a[:shift]))


def _validated_points(points, max_points: int, max_vertices: int) -> np.ndarray:
    for name, bound in (('max_points', max_points), ('max_vertices', max_vertices)):
        if not isinstance(bound, (int, np.integer)) or bound < 3:
            raise InputError(f'{name} must be an integer >= 3, got {bound!r}')
    try:
        pts = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError('the outline must be a sequence of (x, y) number pairs; '
                         f'it could not be read as numbers ({exc})') from None
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise InputError('the outline must be a sequence of (x, y) points, i.e. an array of '
                         f'shape (n, 2); got shape {pts.shape}')
    if len(pts) > max_points:
        raise InputError(f'the outline has {len(pts)} points; at most {max_points} are allowed')
    if not np.isfinite(pts).all():
        finite = np.isfinite(pts).all(axis=1)
        bad = int(np.flatnonzero(~finite)[0])
        raise InputError(f'point {bad} of the outline, {pts[bad].tolist()}, is not finite; '
                         'every coordinate must be a finite number (no NaN or inf)')
    return pts


def _cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-component of (a - o) x (b - o), row-wise; positive for a left (CCW) turn."""
    u, w = a - o, b - o
    return u[..., 0] * w[..., 1] - u[..., 1] * w[..., 0]


def _drop_interior_points(pts: np.ndarray, x: np.ndarray, y: np.ndarray,
                          area_tol: float) -> np.ndarray:
    """Akl-Toussaint prefilter: drop points strictly inside the octagon of extreme points.

    The extremes are those of x, y, x + y and x - y; coordinates are taken as contiguous arrays
    (``x``, ``y``) and each octagon edge is one linear test: a few passes over the input.
    """
    s, t = x + y, x - y
    extreme = np.array([np.argmin(y), np.argmax(t), np.argmax(x), np.argmax(s),
                        np.argmax(y), np.argmin(t), np.argmin(x), np.argmin(s)])
    keep = np.empty(len(extreme), dtype=bool)
    keep[0] = True
    np.not_equal(extreme[1:], extreme[:-1], out=keep[1:])
    extreme = extreme[keep]
    if len(extreme) > 1 and extreme[-1] == extreme[0]:
        extreme = extreme[:-1]
    if len(extreme) < 3:
        return pts
    corners = pts[extreme]
    inside = None
    for (ax, ay), (bx, by) in zip(corners.tolist(), _rolled(corners).tolist()):
        ex, ey = bx - ax, by - ay
        # cross((b - a), (p - a)) > area_tol  <=>  ex * y - ey * x > area_tol + ex * ay - ey * ax
        test = (ex * y - ey * x) > (area_tol + ex * ay - ey * ax)
        inside = test if inside is None else inside & test
    return pts[~inside]


def _sorted_distinct(pts: np.ndarray) -> np.ndarray:
    """Points sorted by (x, y) with exact duplicates removed."""
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]
    differs = pts[1:] != pts[:-1]
    fresh = np.empty(len(pts), dtype=bool)
    fresh[0] = True
    np.logical_or(differs[:, 0], differs[:, 1], out=fresh[1:])
    return pts[fresh]


def _monotone_chain(pts: np.ndarray, area_tol: float) -> np.ndarray:
    """Counter-clockwise hull of sorted distinct points: lower chain, then upper chain."""
    first, last = pts[0], pts[-1]
    side = _cross(first, last, pts)
    lower = _convex_chain(pts[side <= 0.0], area_tol)
    upper = _convex_chain(pts[side >= 0.0][::-1], area_tol)
    return np.concatenate([lower[:-1], upper[:-1]])


def _convex_chain(chain: np.ndarray, area_tol: float) -> np.ndarray:
    """Keep the vertices of an x-monotone chain that turn strictly left (one half-hull)."""
    for _ in range(_MAX_VECTOR_PASSES):
        if len(chain) < 3:
            return chain
        keep = np.ones(len(chain), dtype=bool)
        np.greater(_cross(chain[:-2], chain[1:-1], chain[2:]), area_tol, out=keep[1:-1])
        if keep.all():
            return chain
        chain = chain[keep]
    kept: list[np.ndarray] = []
    for p in chain:
        while len(kept) >= 2 and _cross(kept[-2], kept[-1], p) <= area_tol:
            kept.pop()
        kept.append(p)
    return np.array(kept)


def _simplified(hull: np.ndarray, area_tol: float, length_tol: float) -> np.ndarray:
    """Drop hull vertices that repeat their predecessor or are collinear with their neighbours.

    Dropping any vertices of a convex polygon leaves a convex polygon, so each pass drops all
    flagged vertices at once; repeats go first, so that a doubled corner keeps one copy.
    """
    while len(hull) >= 3:
        before, after = _rolled(hull, -1), _rolled(hull)
        step = hull - before
        drop = np.hypot(step[:, 0], step[:, 1]) <= length_tol
        if not drop.any():
            drop = _cross(before, hull, after) <= area_tol
            if not drop.any():
                break
        if drop.all():
            return hull[:0]
        hull = hull[~drop]
    return hull
