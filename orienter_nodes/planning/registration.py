"""Registration-mark placement: the point of a part whose images under k poses lie farthest apart.

Rao 1993, Sec. 3.6, Eqs. 3.2-3.3: given rigid poses T_1..T_k, find

    p0 = argmax_{p in P} M(p),   M(p) = min_{i<j} d_ij(p),   d_ij(p) = |T_i p - T_j p|^2.

For rigid planar motions every squared distance function is d_ij = A |p|^2 + D x + E y + F with
A = 2 (1 - cos(theta_i - theta_j)) >= 0 (Sec. 3.6.2, "A = B and C = 0"), so each d_ij is either
constant (equal rotations) or strictly convex.  Instead of building the minimization diagram
(Lemmas 26-27, Thm 20) this module uses an equally exact candidate method.  The maximum of M over
the closed polygon is attained at one of

1. a polygon vertex;
2. a point of a polygon edge where two distance functions are equal (a root of a quadratic);
3. a triple point d_a = d_b = d_c inside the polygon (radical line of the two circles
   d_a = d_b and d_a = d_c, intersected with one of them).

Why nothing else: at an interior local maximum p with value v, a neighbourhood of p lies in the
union of the closed discs {d <= v} of the active functions, and p is on the boundary of each.
One or two strictly convex discs cannot cover a neighbourhood of a common boundary point (a
direction leaves both), so at least three functions are active, or an active function is
constant, in which case M <= that constant everywhere and the value is also reached at a vertex,
an edge crossing or a triple point.  On an edge, M is a minimum of convex quadratics in the edge
parameter, so its maxima are crossings or end points.  Consequently the critical points of d_a
along an arc d_a = d_b (the Lagrange quartic of Sec. 3.6.2, Eq. 3.4) are never strict maxima of
M and are not needed.  Every candidate is a closed-form point and M is evaluated exactly there,
so the best candidate is the optimum up to floating-point rounding.

Printed marks (``inset`` r > 0).  A mark is a disc of radius r, so its centre must lie in the
eroded polygon E = {p in P : dist(p, boundary of P) >= r}.  The boundary of E consists of
inward offset segments (edge i moved by r along its inward normal) and arcs of radius r around
reflex vertices (around a convex vertex the nearest boundary point of a point of P is never the
vertex alone, so no arc there); E may be empty or split into several pieces.  The same argument
applies with E for P: interior maxima are triple points inside E (or a constant function is
active, see above).  A local maximum on a boundary piece away from E's vertices where only one
function d is active cannot be on an offset segment (d is a strictly convex quadratic of the
segment parameter) nor on an arc: on the circle |p - c| = r, d = K + r grad d(c).u, and at any
point of the arc grad d(p) = grad d(c) + 2 A r u has a positive component along u, pointing
away from c, i.e. into E, so d increases into E.  The candidates are therefore

1'. the vertices of E: offset segment ends and the intersections of any two pieces (lines and
    circles, generalised circles intersected in closed form by `_triple_candidates`);
2'. points of the offset segments where two distance functions are equal (a quadratic in the
    segment parameter) and of the reflex circles (d_a - d_b on the circle is a sinusoid
    K + r g.u in the angle, zero at atan2(g) +- acos(-K / (r |g|)));
3'. triple points inside E.

Pieces are taken whole (full circles, segments beyond E) and every candidate is kept only if it
lies in E (to INSET_RTOL of the part's size), so the candidates are feasible and include all the
ones above; the best is the exact optimum over E.  No candidate in E means E is empty.

Rods (two-point outlines) are solved by parabola envelopes in `orienter_nodes.planning.rod_mark`.
Both solvers take the distance functions, the pose checks and the result type from
`orienter_nodes.planning.mark_placement`; the admissible region {M > sensor accuracy}
(Sec. 3.6.4) is returned as an exact predicate plus a raster estimate of its area at a stated
resolution (`AdmissibleRegion`).
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull, polygon_area
from orienter_nodes.geometry.tolerances import LENGTH_RTOL
from orienter_nodes.planning.mark_placement import (
    AdmissibleRegion, DEFAULT_REGION_RESOLUTION, distance_functions, evaluate_functions,
    finite_rows, mark_separation, MarkPlacement, MAX_POSES, points_in_polygon, validate_poses,
    validate_sensor_accuracy)
from orienter_nodes.planning.rod_mark import place_rod_mark_between
from orienter_nodes.planning.two_axis import two_axis_poses

MAX_VERTICES = 500
"""Default upper bound on the outline's vertex count (simplicity check is O(n^2))."""
COEFF_TOL = 1e-12
"""Tolerance on normalised (dimensionless) distance-function coefficients."""
CHUNK = 1 << 16
"""Candidates evaluated per block when computing the envelope (bounds memory)."""
INSET_RTOL = 1e-9
"""Relative tolerance (of the part's size) on 'at least inset from the boundary'."""


# --------------------------------------------------------------------------------------------
# Polygon helpers
# --------------------------------------------------------------------------------------------

def _segments_cross(p1, p2, q1, q2) -> np.ndarray:
    def orient(a, b, c):
        return np.sign((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
                       - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))
    return ((orient(p1, p2, q1) * orient(p1, p2, q2) < 0)
            & (orient(q1, q2, p1) * orient(q1, q2, p2) < 0))


def validate_outline(outline, *, max_vertices: int = MAX_VERTICES,
                     min_width: float = 0.0) -> np.ndarray:
    """Check a part outline (simple polygon, any winding) and return it as a CCW (n, 2) array.

    ``min_width`` refuses a part whose convex hull is thinner than it (``convex_hull``): the
    jaws of the grasp that poses the part could not hold it.
    """
    pts = finite_rows(outline, 2, 'the outline must be a list of (x, y) points',
                      'the outline contains a NaN or infinite coordinate')
    if len(pts) > max_vertices:
        raise InputError(f'the outline has {len(pts)} vertices; at most {max_vertices} allowed')
    scale = float(np.ptp(pts, axis=0).max()) if len(pts) else 0.0
    gaps = np.linalg.norm(pts - np.roll(pts, 1, axis=0), axis=1)
    keep = gaps > LENGTH_RTOL * scale
    pts = pts[keep] if len(pts) > 1 else pts
    if len(pts) < 3:
        raise InputError(f'the outline has only {len(pts)} distinct points; a polygonal part '
                         'needs at least 3 (use place_rod_mark for a rod)')
    n = len(pts)
    a, b = pts, np.roll(pts, -1, axis=0)
    ii, jj = np.triu_indices(n, k=2)
    nonadjacent = ~((ii == 0) & (jj == n - 1))
    ii, jj = ii[nonadjacent], jj[nonadjacent]
    if np.any(_segments_cross(a[ii], b[ii], a[jj], b[jj])):
        raise InputError('the outline crosses itself; give a simple polygon in boundary order')
    area = polygon_area(pts)
    if abs(area) <= LENGTH_RTOL * scale * scale:
        raise InputError('the outline encloses no area (its points are collinear)')
    if min_width > 0.0:
        convex_hull(pts, max_points=len(pts), max_vertices=len(pts), min_width=min_width)
    return pts if area > 0 else pts[::-1].copy()


# --------------------------------------------------------------------------------------------
# Exact candidate set (Rao 1993, Sec. 3.6.2)
# --------------------------------------------------------------------------------------------

def _normalise(coeffs: np.ndarray, origin: np.ndarray, scale: float) -> np.ndarray:
    """Rewrite d(p) as d(origin + scale q) / scale^2, a function of the dimensionless q."""
    a, d, e, f = coeffs.T
    ox, oy = origin
    return np.stack([a,
                     (2.0 * a * ox + d) / scale,
                     (2.0 * a * oy + e) / scale,
                     (a * (ox * ox + oy * oy) + d * ox + e * oy + f) / (scale * scale)], axis=1)


def _unique_rows(coeffs: np.ndarray) -> np.ndarray:
    """Indices of the first occurrence of each distinct (within COEFF_TOL) coefficient row."""
    keep: list[int] = []
    for idx, row in enumerate(coeffs):
        tol = COEFF_TOL * max(1.0, float(np.abs(row).max()))
        if all(np.abs(coeffs[k] - row).max() > tol for k in keep):
            keep.append(idx)
    return np.asarray(keep, dtype=int)


def _solve_quadratic(a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """Real roots of a t^2 + b t + c = 0 elementwise (two arrays, NaN where absent)."""
    scale = np.maximum(np.maximum(np.abs(a), np.abs(b)), np.abs(c))
    scale = np.where(scale > 0, scale, 1.0)
    a, b, c = a / scale, b / scale, c / scale
    linear = np.abs(a) <= COEFF_TOL
    disc = b * b - 4.0 * a * c
    with np.errstate(divide='ignore', invalid='ignore'):
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        qq = -0.5 * (b + np.copysign(sq, b))
        r1 = np.where(linear, np.where(np.abs(b) > COEFF_TOL, -c / b, np.nan), qq / a)
        r2 = np.where(linear, np.nan, c / qq)
    return r1, r2


def _pair_differences(coeffs: np.ndarray) -> np.ndarray:
    """d_a - d_b for every pair a < b of the rows of ``coeffs``."""
    ia, ib = np.triu_indices(len(coeffs), k=1)
    return coeffs[ia] - coeffs[ib]


def _edge_candidates(diffs: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Type 2: points of the polygon edges where two distance functions are equal."""
    return _segment_candidates(diffs, vertices, np.roll(vertices, -1, axis=0) - vertices)


def _segment_candidates(diffs: np.ndarray, starts: np.ndarray,
                        directions: np.ndarray) -> np.ndarray:
    """Points p + s w, 0 <= s <= 1, of segments (starts p, directions w) where a difference
    h = d_a - d_b of two distance functions vanishes: h(p + s w) is a quadratic in s."""
    p, w = starts, directions
    al, lx, ly, ph = (diffs[:, k:k + 1] for k in range(4))
    px, py, wx, wy = p[:, 0], p[:, 1], w[:, 0], w[:, 1]
    qa = al * (wx * wx + wy * wy)
    qb = 2.0 * al * (px * wx + py * wy) + lx * wx + ly * wy
    qc = al * (px * px + py * py) + lx * px + ly * py + ph
    out = []
    for s in _solve_quadratic(qa, qb, qc):
        ok = np.isfinite(s) & (s >= 0.0) & (s <= 1.0)
        rows, cols = np.nonzero(ok)
        ss = s[rows, cols]
        out.append(p[cols] + ss[:, None] * w[cols])
    return np.concatenate(out) if out else np.empty((0, 2))


def _circle_candidates(diffs: np.ndarray, centres: np.ndarray, radius: float) -> np.ndarray:
    """Points c + r u(theta) of circles (centres c, radius r) where h = d_a - d_b vanishes.

    On the circle |p|^2 = |c|^2 + 2 r c.u + r^2, so h = alpha |p|^2 + lambda.p + phi becomes
    K + r g.u with g = 2 alpha c + lambda = grad h(c) and K = h(c) + alpha r^2: a sinusoid in
    theta, zero at theta = atan2(g) +- acos(-K / (r |g|)) when |K| <= r |g|.
    """
    if len(centres) == 0 or len(diffs) == 0:
        return np.empty((0, 2))
    al, lx, ly, ph = (diffs[:, k:k + 1] for k in range(4))
    cx, cy = centres[:, 0], centres[:, 1]
    gx, gy = 2.0 * al * cx + lx, 2.0 * al * cy + ly
    k0 = al * (cx * cx + cy * cy + radius * radius) + lx * cx + ly * cy + ph
    g = np.hypot(gx, gy)
    with np.errstate(divide='ignore', invalid='ignore'):
        ratio = -k0 / (radius * g)
    ok = (g > COEFF_TOL) & (np.abs(ratio) <= 1.0)
    rows, cols = np.nonzero(ok)
    base = np.arctan2(gy[rows, cols], gx[rows, cols])
    spread = np.arccos(ratio[rows, cols])
    theta = np.concatenate([base + spread, base - spread])
    c = np.concatenate([centres[cols], centres[cols]])
    return c + radius * np.stack([np.cos(theta), np.sin(theta)], axis=1)


def _triple_candidates(diffs_ab: np.ndarray, diffs_ac: np.ndarray) -> np.ndarray:
    """Type 3: points where d_a = d_b = d_c (two generalised circles h1 = h2 = 0 meet).

    Returns (2 m, 2): the two roots for each of the m triples in turn, NaN where absent.
    """
    a1, a2 = diffs_ab[:, 0], diffs_ac[:, 0]
    both_lines = (np.abs(a1) <= COEFF_TOL) & (np.abs(a2) <= COEFF_TOL)
    # Radical line a2 h1 - a1 h2 = 0 (or h1 itself when both are lines).
    rad = np.where(both_lines[:, None], diffs_ab, a2[:, None] * diffs_ab - a1[:, None] * diffs_ac)
    lx, ly, c0 = rad[:, 1], rad[:, 2], rad[:, 3]
    ln2 = lx * lx + ly * ly
    use_first = np.abs(a1) >= np.abs(a2)
    quad = np.where((use_first & ~both_lines)[:, None], diffs_ab, diffs_ac)
    valid = ln2 > COEFF_TOL ** 2
    ln2 = np.where(valid, ln2, 1.0)
    p0 = -c0[:, None] * np.stack([lx, ly], axis=1) / ln2[:, None]
    w = np.stack([-ly, lx], axis=1) / np.sqrt(ln2)[:, None]
    qa, qlx, qly, qph = quad.T
    ta = qa
    tb = qlx * w[:, 0] + qly * w[:, 1]
    tc = qa * (p0 * p0).sum(axis=1) + qlx * p0[:, 0] + qly * p0[:, 1] + qph
    out = []
    for t in _solve_quadratic(ta, tb, tc):
        ok = valid & np.isfinite(t)
        out.append(np.where(ok[:, None], p0 + t[:, None] * w, np.nan))
    return np.concatenate(out)


def _triples(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices (a, b, c) of every triple a < b < c of n items, in lexicographic order."""
    a, b, c = (idx.ravel() for idx in np.meshgrid(*(np.arange(n),) * 3, indexing='ij'))
    keep = (a < b) & (b < c)
    return a[keep], b[keep], c[keep]


def _triple_points(coeffs: np.ndarray) -> np.ndarray:
    """Type 3 candidates: every finite point where three distance functions are equal."""
    if len(coeffs) < 3:
        return np.empty((0, 2))
    a, b, c = _triples(len(coeffs))
    pts = _triple_candidates(coeffs[a] - coeffs[b], coeffs[a] - coeffs[c])
    return pts[np.all(np.isfinite(pts), axis=1)]


def _all_candidates(coeffs: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Every candidate maximiser of M on the closed polygon (normalised coordinates)."""
    diffs = _pair_differences(coeffs)
    boundary = [vertices, _edge_candidates(diffs, vertices)]
    inner = _triple_points(coeffs)
    inner = inner[points_in_polygon(inner, vertices)] if len(inner) else inner
    return np.concatenate(boundary + [inner])


def boundary_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance from each point (m, 2) to the closed polyline of ``vertices`` (n, 2)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    a = vertices
    w = np.roll(vertices, -1, axis=0) - vertices
    ww = np.maximum((w * w).sum(axis=1), np.finfo(float).tiny)
    out = np.empty(len(points))
    step = max(1, CHUNK // max(1, len(vertices)))
    for start in range(0, len(points), step):
        q = points[start:start + step, None, :] - a[None, :, :]
        s = np.clip((q * w[None]).sum(axis=2) / ww, 0.0, 1.0)
        r = q - s[..., None] * w[None]
        out[start:start + step] = np.sqrt((r * r).sum(axis=2)).min(axis=1)
    return out


def eroded_boundary(vertices: np.ndarray, inset: float):
    """Pieces bounding the eroded polygon {p in P : dist(p, boundary) >= inset} (CCW input).

    Returns (starts, directions, inward unit normals) of the offset segments (edge i moved by
    ``inset`` along its inward normal) and the reflex vertices, centres of the arcs of radius
    ``inset``.
    """
    w = np.roll(vertices, -1, axis=0) - vertices
    normals = np.stack([-w[:, 1], w[:, 0]], axis=1) / np.hypot(w[:, 0], w[:, 1])[:, None]
    w_prev = np.roll(w, 1, axis=0)
    turn = w_prev[:, 0] * w[:, 1] - w_prev[:, 1] * w[:, 0]
    return vertices + inset * normals, w, normals, vertices[turn < 0]


def _as_circles(starts: np.ndarray, normals: np.ndarray, centres: np.ndarray,
                radius: float) -> np.ndarray:
    """The offset lines (through ``starts``, unit ``normals``) and the arc circles as rows
    (alpha, lx, ly, phi) of alpha|p|^2 + ... ."""
    lines = np.column_stack([np.zeros(len(normals)), normals, -(normals * starts).sum(axis=1)])
    circles = np.column_stack([np.ones(len(centres)), -2.0 * centres,
                               (centres * centres).sum(axis=1) - radius * radius])
    return np.concatenate([lines, circles])


def _eroded_candidates(coeffs: np.ndarray, vertices: np.ndarray, inset: float,
                       tol: float) -> np.ndarray:
    """Every candidate maximiser of M on the eroded polygon (normalised coordinates; module
    docstring): its vertices, crossings on its boundary pieces, triple points inside it."""
    diffs = _pair_differences(coeffs)
    starts, directions, normals, reflex = eroded_boundary(vertices, inset)
    pieces = _as_circles(starts, normals, reflex, inset)
    ia, ib = np.triu_indices(len(pieces), k=1)
    corners = _triple_candidates(pieces[ia], pieces[ib])
    raw = np.concatenate([starts, starts + directions, corners[np.all(np.isfinite(corners),
                                                                      axis=1)],
                          _segment_candidates(diffs, starts, directions),
                          _circle_candidates(diffs, reflex, inset), _triple_points(coeffs)])
    return raw[in_eroded_region(raw, vertices, inset, tol)] if len(raw) else raw


def in_eroded_region(points: np.ndarray, vertices: np.ndarray, inset: float,
                     tol: float = 0.0) -> np.ndarray:
    """True where a point is inside the polygon at distance >= inset - tol from its boundary."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    inside = points_in_polygon(points, vertices)
    far = np.zeros(len(points), dtype=bool)
    far[inside] = boundary_distance(points[inside], vertices) >= inset - tol
    return inside & far


def _best_candidate(coeffs: np.ndarray, candidates: np.ndarray) -> tuple[np.ndarray, float]:
    best_value, best_point = -math.inf, candidates[0]
    for start in range(0, len(candidates), CHUNK):
        block = candidates[start:start + CHUNK]
        values = evaluate_functions(coeffs, block).min(axis=1)
        k = int(np.argmax(values))
        if values[k] > best_value:
            best_value, best_point = float(values[k]), block[k]
    return best_point, best_value


VERTEX_RTOL = 1e-7
"""Relative tolerance for 'three functions are equal to the envelope' at a diagram vertex."""


def diagram_vertices(poses) -> tuple[np.ndarray, np.ndarray]:
    """Vertices of the minimization diagram over the whole plane (Rao 1993, Lemma 26, Fig. 3.29).

    A vertex is a point where three distinct distance functions are equal and attain M.  Returns
    (points (m, 2), M at them); the transforms T1..T3 of Sec. 3.6.6 give the two printed triple
    points.
    """
    poses = validate_poses(poses)
    functions = distance_functions(poses)
    span = float(np.abs(poses[:, :2]).max())
    scale = span if span > 0 else 1.0
    norm = _normalise(functions.coefficients, np.zeros(2), scale)
    norm = norm[_unique_rows(norm)]
    n = len(norm)
    if n < 3:
        return np.empty((0, 2)), np.empty(0)
    a, b, c = _triples(n)
    pts = _triple_candidates(norm[a] - norm[b], norm[a] - norm[c])
    reps = len(pts) // len(a)
    a, b, c = np.tile(a, reps), np.tile(b, reps), np.tile(c, reps)
    ok = np.all(np.isfinite(pts), axis=1)
    pts, a, b, c = pts[ok], a[ok], b[ok], c[ok]
    values = evaluate_functions(norm, pts)
    m = values.min(axis=1)
    rows = np.arange(len(pts))
    tol = VERTEX_RTOL * np.maximum(np.abs(m), 1.0)
    on = ((values[rows, a] - m <= tol) & (values[rows, b] - m <= tol)
          & (values[rows, c] - m <= tol))
    pts, m = pts[on] * scale, m[on] * scale * scale
    if len(pts) == 0:
        return pts, m
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    pts, m = pts[order], m[order]
    distinct = np.ones(len(pts), dtype=bool)
    distinct[1:] = np.hypot(*(pts[1:] - pts[:-1]).T) > LENGTH_RTOL * scale
    return pts[distinct], m[distinct]


# --------------------------------------------------------------------------------------------
# The optimum
# --------------------------------------------------------------------------------------------

def place_registration_mark(outline, poses, *, sensor_accuracy: float = 0.0,
                            max_poses: int = MAX_POSES, max_vertices: int = MAX_VERTICES,
                            region_resolution: int = DEFAULT_REGION_RESOLUTION,
                            inset: float = 0.0, min_width: float = 0.0) -> MarkPlacement:
    """Optimal registration mark on a part for k poses (Rao 1993, Sec. 3.6, Eqs. 3.2-3.3, Thm 20).

    ``outline`` is the part in its own frame: a simple polygon (convex or not, any winding), or
    two points for a rod (solved by `place_rod_mark`, Thm 21).  ``poses`` are rows (x, y, psi)
    meaning T p = R(psi) p + (x, y), as in docs/conventions.md.  Returns the exact maximiser of
    the minimum distance between the mark's images, with the admissible region for
    ``sensor_accuracy`` (a distance, same unit as the outline).

    ``inset`` (same unit, >= 0; the printed mark's radius) keeps the mark's centre at least
    that far from the outline's boundary (module docstring: exact over the eroded polygon); a
    rod is shortened by ``inset`` at both ends.  A part too small for the inset is refused, and
    so is a polygon thinner than ``min_width`` (``validate_outline``; a rod has no width).
    """
    if not (isinstance(inset, (int, float)) and math.isfinite(inset) and inset >= 0):
        raise InputError(f'the inset (mark radius) must be a finite distance >= 0; got '
                         f'{inset!r}')
    sensor_accuracy = validate_sensor_accuracy(sensor_accuracy)
    if int(region_resolution) < 1:
        raise InputError('the region resolution must be at least 1 cell')
    pts = np.asarray(outline, dtype=float) if _looks_like_rod(outline) else None
    if pts is not None:
        length = float(np.hypot(*(pts[1] - pts[0])))
        if inset > 0:
            if not length > 2.0 * inset:
                raise InputError(f'the rod is {length:.6g} long; a mark of radius {inset:.6g} '
                                 'needs more than twice that so it lies fully on the rod')
            axis = (pts[1] - pts[0]) / length
            pts = np.stack([pts[0] + inset * axis, pts[1] - inset * axis])
        return place_rod_mark_between(pts[0], pts[1], poses, sensor_accuracy=sensor_accuracy,
                                      max_poses=max_poses)
    vertices = validate_outline(outline, max_vertices=max_vertices, min_width=min_width)
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    origin, scale = 0.5 * (lo + hi), float((hi - lo).max())
    poses = validate_poses(poses, max_poses=max_poses, scale=scale)
    functions = distance_functions(poses)
    norm = _normalise(functions.coefficients, origin, scale)
    norm = norm[_unique_rows(norm)]
    local = (vertices - origin) / scale
    if inset > 0:
        candidates = _eroded_candidates(norm, local, inset / scale, INSET_RTOL)
        if len(candidates) == 0:
            raise InputError(f'no point of the part is {inset:.6g} or more from its edge; a '
                             f'mark of radius {inset:.6g} does not fit on it')
    else:
        candidates = _all_candidates(norm, local)
    q, _ = _best_candidate(norm, candidates)
    point = origin + scale * q
    m, separation, closest = mark_separation(functions(point[None, :])[0], functions.pairs,
                                             scale)
    region = AdmissibleRegion(vertices, functions, sensor_accuracy, region_resolution)
    return MarkPlacement((float(point[0]), float(point[1])), separation, m, poses, closest,
                         sensor_accuracy, separation > sensor_accuracy, region, len(candidates))


def _looks_like_rod(outline) -> bool:
    try:
        pts = np.asarray(outline, dtype=float)
    except (TypeError, ValueError):
        return False
    return pts.ndim == 2 and pts.shape == (2, 2)


def poses_from_two_axis_grasp(outline, gripper_angle: float, axis_angle: float, *,
                              centre: Sequence[float] = (0.0, 0.0), length_tol: float = 0.0,
                              coordinate_rtol: float = 0.0) -> np.ndarray:
    """All final poses (k, 3) of a part after one two-axis grasp (Rao 1993, App. B), the
    outline known to ``length_tol`` (m) and ``coordinate_rtol`` (``two_axis_poses``)."""
    return two_axis_poses(outline, gripper_angle, axis_angle, centre=centre,
                          length_tol=length_tol, coordinate_rtol=coordinate_rtol).pose_array()
