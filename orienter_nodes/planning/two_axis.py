"""Final poses of a polygonal part after one grasp by a two-axis frictionless gripper.

Rao 1993, App. B, Fig. B.1: two jaw pairs, (H1, L1) at gripper angle beta and
(H2, L2) at beta + alpha, both close symmetrically toward the gripper centre C.  H1 L1 closes as
far as it can first, then H2 L2 closes.  The model implemented here:

1. The first pair is a single-axis squeeze (Rao 1993, Sec. 1.4.1, Fact 1): the part's orientation
   psi goes to beta + Gamma(psi - beta), a stable orientation (a strict local minimum of the
   diameter function), and the part's extent across the first jaws is centred on C.
2. The first pair then holds its separation d(Gamma(phi)).  Because that width is a strict local
   minimum, the part cannot turn inside the slab between the jaws; the frictionless second pair
   slides it along the slab until both second jaws touch, which centres its extent across the
   second jaws on C.  This needs alpha != 0 (mod pi).

So each step of Gamma (over the whole circle) yields exactly one final pose (x, y, psi) and the
poses are at most the 2n stable orientations of Thm 1, within App. B's bound of 4n.  The final
position solves two linear equations: n_k . t = n_k . C - mid_k for the jaw normals n_1, n_2,
where mid_k is the midpoint of the rotated outline's extent along n_k.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import check_angle, TWO_PI, wrap
from orienter_nodes.geometry.tolerances import ANGLE_TOL, outline_length_tol
from orienter_nodes.geometry.transforms import check_axis_angle
from orienter_nodes.planning.squeeze import SqueezeFunction

MATCH_TOL = 1e-6
"""Largest orientation difference (rad) at which `TwoAxisGrasp.index_of` still matches a pose."""


@dataclass(frozen=True)
class TwoAxisPose:
    """One final pose (x, y, psi) and the initial orientations [start, end) that lead to it.

    ``basin_start`` and ``basin_end`` are absolute part orientations (radians, end may exceed
    2 pi); ``fraction`` is the share of uniformly random initial orientations ending here.
    """

    x: float
    y: float
    psi: float
    basin_start: float
    basin_end: float

    @property
    def fraction(self) -> float:
        """Share of the circle of initial orientations whose grasp ends in this pose."""
        return (self.basin_end - self.basin_start) / TWO_PI

    def as_tuple(self) -> tuple[float, float, float]:
        """The pose as (x, y, psi)."""
        return (self.x, self.y, self.psi)


@dataclass(frozen=True)
class TwoAxisGrasp:
    """All final poses of one two-axis grasp, sorted by orientation psi in [0, 2 pi)."""

    gripper_angle: float
    axis_angle: float
    centre: tuple[float, float]
    poses: tuple[TwoAxisPose, ...]

    def pose_array(self) -> np.ndarray:
        """The poses as a (k, 3) array of rows (x, y, psi)."""
        return np.array([p.as_tuple() for p in self.poses], dtype=float).reshape(-1, 3)

    def index_of(self, psi: float) -> int:
        """Index of the pose whose orientation is psi (mod 2 pi); InputError if none."""
        diff = np.abs(np.angle(np.exp(1j * (self.pose_array()[:, 2] - psi))))
        k = int(np.argmin(diff))
        if diff[k] > MATCH_TOL:
            raise InputError(f'no final pose has orientation {psi:.6f} rad')
        return k


def _check_centre(centre) -> np.ndarray:
    c = np.asarray(centre, dtype=float)
    if c.shape != (2,) or not np.all(np.isfinite(c)):
        raise InputError(f'the gripper centre must be a finite (x, y) point; got {centre!r}')
    return c


def _outline_points(outline) -> np.ndarray:
    try:
        pts = np.asarray(outline, dtype=float)
    except (TypeError, ValueError):
        raise InputError('the outline must be a list of (x, y) points') from None
    if pts.ndim != 2 or pts.shape[1] != 2 or not np.all(np.isfinite(pts)):
        raise InputError('the outline must be a list of finite (x, y) points')
    return pts


def _squeeze_function(points: np.ndarray, length_tol: float,
                      coordinate_rtol: float) -> SqueezeFunction:
    """The squeeze function of the first pair, for an outline known to ``length_tol`` (m),
    raised to cover coordinates rounded with relative error ``coordinate_rtol``
    (``tolerances.outline_length_tol``; docs/conventions.md, 'The length tolerance')."""
    return SqueezeFunction.from_outline(
        points, length_tol=outline_length_tol(points, length_tol, coordinate_rtol))


def _absolute(beta: float, phi: np.ndarray) -> np.ndarray:
    """Absolute orientations beta + phi in [0, 2 pi); those within ``ANGLE_TOL`` below 2 pi are
    0, so that a pose and the final orientation of any start in its basin are one number."""
    psi = np.atleast_1d(wrap(beta + phi))
    return np.where(psi >= TWO_PI - ANGLE_TOL, 0.0, psi)


def _grasp_inputs(gripper_angle, axis_angle, centre, outline, parallel_detail: str = ''):
    """(beta, alpha, centre, outline points) of a grasp, checked in this order (InputError);
    the angles reduced into [0, 2 pi) before alpha is added to beta."""
    beta = check_angle(gripper_angle, 'the gripper angle')
    alpha = check_angle(axis_angle, 'the axis angle')
    check_axis_angle(alpha, parallel_detail)
    return beta, alpha, _check_centre(centre), _outline_points(outline)


def jaw_normal(angle: float) -> np.ndarray:
    """Unit closing direction (gripper y-axis) of a jaw pair at ``angle``: (-sin, cos)."""
    return np.array([-math.sin(angle), math.cos(angle)])


def centred_position(points: np.ndarray, psi: np.ndarray, beta: float, alpha: float,
                     centre: np.ndarray) -> np.ndarray:
    """Translation(s) t centring the part at orientation(s) psi between both jaw pairs.

    Solves n_k . t = n_k . C - (max_i n_k . R(psi) v_i + min_i n_k . R(psi) v_i) / 2 for the
    normals n_1 (angle beta) and n_2 (angle beta + alpha); Rao 1993, App. B.  Returns (m, 2).
    """
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    normals = np.stack([jaw_normal(beta), jaw_normal(beta + alpha)])        # (2, 2)
    c, s = np.cos(psi), np.sin(psi)
    # Projection of R(psi) v on n: n^T R(psi) v, for every psi (m), normal (2), vertex (n).
    rx = c[:, None] * points[None, :, 0] - s[:, None] * points[None, :, 1]
    ry = s[:, None] * points[None, :, 0] + c[:, None] * points[None, :, 1]
    proj = normals[None, :, 0, None] * rx[:, None, :] + normals[None, :, 1, None] * ry[:, None, :]
    mid = 0.5 * (proj.max(axis=2) + proj.min(axis=2))                      # (m, 2)
    rhs = (normals @ centre)[None, :] - mid
    return np.linalg.solve(normals, rhs.T).T


def two_axis_poses(outline, gripper_angle: float = 0.0, axis_angle: float = math.pi / 2, *,
                   centre: Sequence[float] = (0.0, 0.0), length_tol: float = 0.0,
                   coordinate_rtol: float = 0.0) -> TwoAxisGrasp:
    """Every final pose of the part after one two-axis grasp, from every initial orientation.

    ``outline`` is the part in its own frame; ``gripper_angle`` is beta of the first jaw pair and
    ``axis_angle`` is alpha, the second pair's angle relative to the first (Rao 1993, App. B).  The
    initial orientations are enumerated by the steps of Gamma, one pose per step.  An outline
    known only to ``length_tol`` (m; CAD rounding) or with coordinates rounded to relative
    precision ``coordinate_rtol`` (``tolerances.FLOAT32_RTOL`` for ``geometry_msgs/Point32``)
    gets the steps of the drawn part, so the pose count does not depend on where it sits.
    """
    beta, alpha, c, pts = _grasp_inputs(
        gripper_angle, axis_angle, centre, outline,
        '; the second pair must be at least 0.001 rad off the first (mod pi)')
    g = _squeeze_function(pts, length_tol, coordinate_rtol)   # its steps cover [0, 2 pi) once
    psi = _absolute(beta, g.step_fixed)
    pos = centred_position(pts, psi, beta, alpha, c)
    poses = [TwoAxisPose(float(p[0]), float(p[1]), float(q), beta + float(b), beta + float(e))
             for p, q, b, e in zip(pos, psi, g.step_starts, g.step_ends)]
    poses.sort(key=lambda p: p.psi)
    return TwoAxisGrasp(beta, alpha, (float(c[0]), float(c[1])), tuple(poses))


def grasp_two_axis(outline, initial_psi, gripper_angle: float = 0.0,
                   axis_angle: float = math.pi / 2, *,
                   centre: Sequence[float] = (0.0, 0.0), length_tol: float = 0.0,
                   coordinate_rtol: float = 0.0) -> np.ndarray:
    """Final poses (m, 3) from initial orientations ``initial_psi`` (vectorised; App. B model),
    the outline known to ``length_tol`` and ``coordinate_rtol`` as in ``two_axis_poses``."""
    beta, alpha, c, pts = _grasp_inputs(gripper_angle, axis_angle, centre, outline)
    psi0 = np.atleast_1d(np.asarray(initial_psi, dtype=float))
    if not np.all(np.isfinite(psi0)):
        raise InputError('the initial orientations must be finite angles')
    g = _squeeze_function(pts, length_tol, coordinate_rtol)
    psi = _absolute(beta, np.asarray(g(wrap(psi0 - beta)), dtype=float))
    pos = centred_position(pts, psi, beta, alpha, c)
    return np.column_stack([pos, psi])
