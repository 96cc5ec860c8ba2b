"""Is the part where its plan says it is?  The outline check of the cell's last stage.

A squeeze plan fixes the part's orientation relative to the last gripper angle beta up to the
plan's symmetry period T (Rao 1993, Sec. 3.1.1; Eq. 1.1): the outline the plan was made for,
turned to beta + phi_f + k T for a final orientation phi_f, is what the part must look like in
the world.  The check compares that predicted outline with the part's actual one, both moved to
their area centroid, by the larger of the two one-sided distances from one polygon's vertices to
the other's boundary (a Hausdorff distance of convex polygons, which their vertices attain).
It compares outlines, not angles, so it holds whichever frame each outline was given in: the
catalogue's, or the sensor's world frame at the moment of sensing, and a symmetric part matches
at every rotation that maps it onto itself.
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
    copies = max(1, int(round(2 * math.pi / period))) if period > 0 else 1
    for phi in final_orientations:
        for k in range(copies):
            psi = last_angle + float(phi) + k * period
            dist = outline_distance(actual, centred(planned_outline, psi))
            if dist < best.distance:
                best = PoseCheck(dist <= tolerance, dist, float(psi % (2 * math.pi)))
    return best
