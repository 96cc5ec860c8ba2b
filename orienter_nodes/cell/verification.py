"""Is the part where its plan says it is?  The checks of the cell's last stage.

A squeeze plan fixes the part's orientation relative to the last gripper angle beta up to the
plan's symmetry period T (Rao 1993, Sec. 3.1.1; Eq. 1.1): the outline the plan was made for,
turned to beta + phi_f + k T for a final orientation phi_f, is what the part must look like in
the world.  The check compares that predicted outline with the part's actual one, both moved to
their area centroid, by the larger of the two one-sided distances from one polygon's vertices to
the other's boundary (a Hausdorff distance of convex polygons, which their vertices attain).
It compares outlines, not angles, so it holds whichever frame each outline was given in: the
catalogue's, or the sensor's world frame at the moment of sensing, and a symmetric part matches
at every rotation that maps it onto itself.

A catalogue part is verified by what the cell can see instead (Rao 1993, Sec. 3.6): a two-axis
grasp at the plan's last gripper angle leaves it in one of k known poses (App. B), the camera
names the pose from the registration mark, and ``check_camera_pose`` compares that pose's
orientation with the plan's prediction.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from orienter_nodes.geometry.hull import convex_hull, polygon_area


@dataclass(frozen=True)
class PoseCheck:
    """Outcome of a check: verified or not, the best distance (m) and the rotation it used."""

    verified: bool
    distance: float
    orientation: float          # rad, world orientation of the predicted outline that matched


def centred(outline: np.ndarray, psi: float) -> np.ndarray:
    """The convex hull of ``outline`` turned by ``psi``, its area centroid at the origin."""
    c, s = math.cos(psi), math.sin(psi)
    pts = convex_hull(np.asarray(outline, dtype=float) @ np.array([[c, s], [-s, c]]))
    return pts - area_centroid(pts)


def area_centroid(poly: np.ndarray) -> np.ndarray:
    """Area centroid of a counter-clockwise polygon."""
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (
        6.0 * polygon_area(poly))


def boundary_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Distance of each point to the boundary of the polygon ``poly`` (its edges)."""
    a, b = poly, np.roll(poly, -1, axis=0)
    d = b - a
    rel = points[:, None, :] - a[None, :, :]
    t = np.clip((rel * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
    foot = a[None] + t[..., None] * d[None]
    return np.sqrt(((points[:, None, :] - foot) ** 2).sum(-1)).min(axis=1)


def outline_distance(p: np.ndarray, q: np.ndarray) -> float:
    """Hausdorff distance of two convex polygons (the larger vertex-to-boundary distance)."""
    return float(max(boundary_distance(p, q).max(), boundary_distance(q, p).max()))


def check_final_pose(actual_outline, actual_psi: float, planned_outline, last_angle: float,
                     final_orientations, period: float, tolerance: float) -> PoseCheck:
    """Does the part (``actual_outline`` at world orientation ``actual_psi``) look like the
    planned outline at ``last_angle + phi_f + k * period`` for some final orientation phi_f?"""
    actual = centred(actual_outline, actual_psi)
    best = PoseCheck(False, math.inf, math.nan)
    for psi in predicted_orientations(last_angle, final_orientations, period):
        dist = outline_distance(actual, centred(planned_outline, psi))
        if dist < best.distance:
            best = PoseCheck(dist <= tolerance, dist, psi)
    return best


def predicted_orientations(last_angle: float, final_orientations, period: float) -> list[float]:
    """Every world orientation in [0, 2 pi) the plan may leave the part in: ``last_angle +
    phi_f + k T`` for each final orientation phi_f and each copy k of the period T."""
    copies = max(1, int(round(2 * math.pi / period))) if period > 0 else 1
    return [float((last_angle + float(phi) + k * period) % (2 * math.pi))
            for phi in final_orientations for k in range(copies)]


# --------------------------------------------------------------------------------------------
# Catalogue parts: the two-axis grasp, the camera and the registration mark (Rao 1993, Sec. 3.6)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class MarkPlan:
    """The registration mark of one catalogue part for one two-axis grasp (Rao 1993, Sec. 3.6,
    App. B): the mark (part frame, m), the k poses (x, y, psi; world) the grasp at
    ``gripper_angle`` / ``axis_angle`` can leave the part in, and the least distance between
    the mark's images in them (m)."""

    mark: tuple[float, float]
    poses: np.ndarray
    gripper_angle: float
    axis_angle: float
    min_separation: float


@dataclass(frozen=True)
class CameraReading:
    """What the camera says after the grasp: the known pose it names (index, pose), the mark's
    residual and margin (m), and the part's ground-truth pose after the grasp (for the report
    only; the check never reads it)."""

    index: int
    pose: tuple[float, float, float]
    residual: float
    margin: float
    true_pose: tuple[float, float, float]


def check_camera_pose(camera_psi: float, last_angle: float, final_orientations, period: float,
                      tolerance: float) -> PoseCheck:
    """Is the orientation the camera read one the plan predicts, ``last_angle + phi_f + k T``
    (Rao 1993, Sec. 3.1.1; Eq. 1.1), within ``tolerance`` rad?  ``distance`` is the angle (rad)
    to the nearest predicted orientation, ``orientation`` that orientation in [0, 2 pi)."""
    best = PoseCheck(False, math.inf, math.nan)
    for psi in predicted_orientations(last_angle, final_orientations, period):
        gap = abs(math.remainder(camera_psi - psi, 2 * math.pi))
        if gap < best.distance:
            best = PoseCheck(gap <= tolerance, gap, psi)
    return best
