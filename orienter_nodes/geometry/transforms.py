"""Rigid planar poses of a part and the axes that fix them.

A pose is a row (x, y, psi): T p = R(psi) p + (x, y) takes a part-frame point p to the world
(docs/conventions.md).  The planners, the vision and the scenarios share these helpers.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError

MIN_AXIS_SINE = 1e-3
"""Smallest |sin(alpha)| accepted between two axes: nearly parallel axes leave the position
they fix ill-conditioned."""


def transform_points(poses: np.ndarray, point: Sequence[float]) -> np.ndarray:
    """Images T_i p of one part-frame point under every pose (k, 3); returns (k, 2)."""
    poses = np.asarray(poses, dtype=float)
    px, py = float(point[0]), float(point[1])
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    return np.stack([poses[:, 0] + c * px - s * py, poses[:, 1] + s * px + c * py], axis=1)


def posed_outline(outline: np.ndarray, pose: Sequence[float]) -> np.ndarray:
    """A part-frame outline (n, 2) at pose (x, y, psi): R(psi) v + (x, y) for every point v."""
    pts = np.asarray(outline, dtype=float)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pts @ np.array([[c, s], [-s, c]]) + (float(pose[0]), float(pose[1]))


def centred_pose(outline: np.ndarray, psi: float) -> tuple[float, float, float]:
    """Pose (x, y, psi) that puts the outline's vertex centroid at the origin after rotation."""
    c = np.mean(np.asarray(outline, dtype=float), axis=0)
    cos, sin = math.cos(psi), math.sin(psi)
    return (-(cos * c[0] - sin * c[1]), -(sin * c[0] + cos * c[1]), psi)


def check_axis_angle(alpha: float, detail: str = '', *, subject: str | None = None) -> None:
    """Raise InputError if jaw pairs ``alpha`` apart are (nearly) parallel: |sin| < MIN_AXIS_SINE.

    The message is '<subject> rad makes the two jaw pairs (nearly) parallel' followed by
    ``detail``; ``subject`` defaults to 'the axis angle <alpha to 6 decimals>'.
    """
    if abs(math.sin(alpha)) < MIN_AXIS_SINE:
        if subject is None:
            subject = f'the axis angle {alpha:.6f}'
        raise InputError(f'{subject} rad makes the two jaw pairs (nearly) parallel{detail}')
