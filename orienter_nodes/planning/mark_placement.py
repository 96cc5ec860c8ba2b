"""What every registration-mark solver shares: distance functions, checked inputs, the result.

Rao 1993, Sec. 3.6: a mechanism leaves the part in one of k known poses T_1..T_k; a mark at the
part-frame point p appears at T_i p in pose i, and the squared distance between two of its images
is a distance function d_ij(p) = |T_i p - T_j p|^2.  The polygon solver
(`orienter_nodes.planning.registration`) and the rod solver (`orienter_nodes.planning.rod_mark`)
both build the d_ij here, check the poses and the sensor accuracy here, and return a
`MarkPlacement`, with the admissible region {M > sensor accuracy} of Sec. 3.6.4 for polygons.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap, wrap_signed
from orienter_nodes.geometry.hull import polygon_area
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL
from orienter_nodes.geometry.transforms import transform_points

MAX_POSES = 16
"""Default upper bound on k; the candidate count grows like k^6 / 48 (triples of pairs)."""
DEFAULT_REGION_RESOLUTION = 128
"""Raster cells along the longer side of the part's bounding box for the admissible region."""


@dataclass(frozen=True)
class DistanceFunctions:
    """The N = k(k-1)/2 squared distance functions d_ij = A|p|^2 + D x + E y + F (Sec. 3.6.2).

    ``coefficients`` has one row (A, D, E, F) per pair; ``pairs`` the pose indices (i, j), i < j.
    """

    coefficients: np.ndarray
    pairs: np.ndarray

    def __call__(self, points: np.ndarray) -> np.ndarray:
        """Evaluate every function at ``points`` (m, 2); returns an (m, N) array."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        return evaluate_functions(self.coefficients, points)

    def envelope(self, points: np.ndarray) -> np.ndarray:
        """Lower envelope M(p) = min_ij d_ij(p) (squared distances) at ``points`` (m, 2)."""
        return self(points).min(axis=1)


def distance_functions(poses: np.ndarray) -> DistanceFunctions:
    """Coefficients of d_ij for poses (k, 3) of rows (x, y, psi): T p = R(psi) p + (x, y).

    With R_i - R_j applied to p, |(R_i - R_j) p|^2 = 2 (1 - cos(psi_i - psi_j)) |p|^2 and the
    cross term is 2 ((R_i - R_j)^T (t_i - t_j)) . p (Rao 1993, Sec. 3.6.2).
    """
    poses = np.asarray(poses, dtype=float)
    i, j = np.triu_indices(len(poses), k=1)
    ci, si = np.cos(poses[i, 2]), np.sin(poses[i, 2])
    cj, sj = np.cos(poses[j, 2]), np.sin(poses[j, 2])
    dc, ds = ci - cj, si - sj
    tx, ty = poses[i, 0] - poses[j, 0], poses[i, 1] - poses[j, 1]
    a = 2.0 * (1.0 - np.cos(poses[i, 2] - poses[j, 2]))
    # (R_i - R_j) = [[dc, -ds], [ds, dc]]; its transpose applied to t gives the linear term.
    d = 2.0 * (dc * tx + ds * ty)
    e = 2.0 * (-ds * tx + dc * ty)
    f = tx * tx + ty * ty
    return DistanceFunctions(np.stack([a, d, e, f], axis=1), np.stack([i, j], axis=1))


def evaluate_functions(coeffs: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Every row (A, D, E, F) of ``coeffs`` at ``points`` (m, 2); returns an (m, N) array."""
    x, y = points[:, 0:1], points[:, 1:2]
    return coeffs[:, 0] * (x * x + y * y) + coeffs[:, 1] * x + coeffs[:, 2] * y + coeffs[:, 3]


def points_in_polygon(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Even-odd test of ``points`` (m, 2) against a simple polygon; boundary points undefined."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    px, py = points[:, 0:1], points[:, 1:2]
    ax, ay = vertices[:, 0], vertices[:, 1]
    bx, by = np.roll(ax, -1), np.roll(ay, -1)
    straddles = (ay > py) != (by > py)
    with np.errstate(divide='ignore', invalid='ignore'):
        x_cross = ax + (py - ay) * (bx - ax) / (by - ay)
    crossings = straddles & (px < x_cross)
    return (np.count_nonzero(crossings, axis=1) % 2) == 1


def finite_rows(values, columns: int, expected: str, not_finite: str) -> np.ndarray:
    """``values`` as a float (n, columns) array of finite numbers, else InputError: ``expected``
    (with the shape when it is the wrong one) or ``not_finite``."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InputError(expected) from None
    if arr.ndim != 2 or arr.shape[1] != columns:
        raise InputError(f'{expected}; got shape {arr.shape}')
    if not np.all(np.isfinite(arr)):
        raise InputError(not_finite)
    return arr


def validate_poses(poses, *, max_poses: int = MAX_POSES, scale: float = 1.0) -> np.ndarray:
    """Check k poses (rows x, y, psi); refuse fewer than 2, more than max_poses, or duplicates."""
    arr = finite_rows(poses, 3, 'the poses must be a list of (x, y, psi) triples',
                      'a pose contains a NaN or infinite value')
    if len(arr) < 2:
        raise InputError(f'{len(arr)} pose given; a registration mark needs at least 2 poses '
                         'to tell apart')
    if len(arr) > max_poses:
        raise InputError(f'{len(arr)} poses given; at most {max_poses} are allowed')
    arr = arr.copy()
    arr[:, 2] = wrap(arr[:, 2])
    i, j = np.triu_indices(len(arr), k=1)
    dpsi = np.abs(wrap_signed(arr[i, 2] - arr[j, 2]))
    dpos = np.hypot(arr[i, 0] - arr[j, 0], arr[i, 1] - arr[j, 1])
    size = max(scale, float(np.abs(arr[:, :2]).max()))
    same = (dpsi <= ANGLE_TOL) & (dpos <= LENGTH_RTOL * size)
    if np.any(same):
        a, b = int(i[same][0]), int(j[same][0])
        raise InputError(f'poses {a} and {b} are the same; no mark can tell them apart')
    return arr


def validate_sensor_accuracy(sensor_accuracy) -> float:
    """The sensor accuracy as a float; InputError unless it is a finite distance >= 0."""
    if not (isinstance(sensor_accuracy, (int, float)) and math.isfinite(sensor_accuracy)
            and sensor_accuracy >= 0):
        raise InputError(f'the sensor accuracy must be a finite distance >= 0; got '
                         f'{sensor_accuracy!r}')
    return float(sensor_accuracy)


def mark_separation(values: np.ndarray, pairs: np.ndarray, scale: float
                    ) -> tuple[float, float, tuple[tuple[int, int], ...]]:
    """(M, its square root, the closest pairs) from ``values`` (N,), every d_ij at the mark.

    A pair is closest when its value is within 1e-9 of M, relative to max(|M|, 1e-6 scale^2)
    (``scale``: the part's size).
    """
    m = float(values.min())
    tol = 1e-9 * max(abs(m), scale * scale * 1e-6)
    closest = tuple((int(a), int(b)) for a, b in pairs[values <= m + tol])
    return m, math.sqrt(max(m, 0.0)), closest


class AdmissibleRegion:
    """The admissible region {p in P : M(p) > d_s^2} (Rao 1993, Sec. 3.6.4).

    ``contains`` is the exact predicate.  ``area``, ``fraction`` and ``raster`` come from a
    raster of square cells of side ``cell_size`` (the longer side of the part's bounding box over
    ``resolution``), each cell classified by its centre; the area estimate is therefore exact up
    to the cells cut by the region's boundary (error below perimeter * cell_size).
    """

    def __init__(self, vertices: np.ndarray, functions: DistanceFunctions, threshold: float,
                 resolution: int = DEFAULT_REGION_RESOLUTION):
        self.vertices = vertices
        self.functions = functions
        self.sensor_accuracy = threshold
        self.resolution = int(resolution)
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        self.cell_size = float((hi - lo).max()) / self.resolution
        self._origin = lo
        self._raster: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None

    def contains(self, points) -> np.ndarray:
        """True where a point lies inside the part and M there exceeds the sensor accuracy^2."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        inside = points_in_polygon(pts, self.vertices)
        return inside & (self.functions.envelope(pts) > self.sensor_accuracy ** 2)

    def raster(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(mask[rows, cols], x of column centres, y of row centres) over the bounding box."""
        if self._raster is None:
            span = self.vertices.max(axis=0) - self._origin
            nx, ny = (np.maximum(1, np.ceil(span / self.cell_size - 1e-9))).astype(int)
            xs = self._origin[0] + (np.arange(nx) + 0.5) * self.cell_size
            ys = self._origin[1] + (np.arange(ny) + 0.5) * self.cell_size
            gx, gy = np.meshgrid(xs, ys)
            mask = self.contains(np.stack([gx.ravel(), gy.ravel()], axis=1)).reshape(gx.shape)
            self._raster = (mask, xs, ys)
        return self._raster

    @property
    def area(self) -> float:
        """Raster estimate of the region's area (part units squared)."""
        return float(np.count_nonzero(self.raster()[0])) * self.cell_size ** 2

    @property
    def fraction(self) -> float:
        """Estimated share of the part's area that is admissible."""
        return self.area / abs(polygon_area(self.vertices))


@dataclass(frozen=True)
class MarkPlacement:
    """Optimal registration mark (Rao 1993, Sec. 3.6): the point, its separations, and the poses.

    ``min_separation`` is the distance between the two closest images of the mark (metres when
    the inputs are metres); ``min_squared_separation`` is M at the point (the dissertation's
    squared convention, e.g. M(0, 0) = 1 in the experiment of Sec. 3.6.6).  ``closest_pairs``
    lists the pose pairs (i, j) at that separation.  ``admissible`` is min_separation >
    sensor_accuracy.
    """

    point: tuple[float, float]
    min_separation: float
    min_squared_separation: float
    poses: np.ndarray
    closest_pairs: tuple[tuple[int, int], ...]
    sensor_accuracy: float
    admissible: bool
    region: AdmissibleRegion | None = field(default=None, repr=False)
    candidates: int = 0

    @property
    def mark_images(self) -> np.ndarray:
        """World positions T_i p0 of the mark in every pose, (k, 2)."""
        return transform_points(self.poses, self.point)
