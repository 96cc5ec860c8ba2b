"""Which of the k known poses is the part in? Nearest expected mark image (Rao 1993, Sec. 3.6).

A registration mark at part-frame point p0 appears at T_i p0 in pose i.  The observed mark is
assigned to the nearest T_i p0; the margin is the gap between the second-nearest and the nearest
distance, so an observation error below margin / 2 cannot change the answer.  With the mark of
`orienter_nodes.planning.registration.place_registration_mark` every pair of images is at least
``min_separation`` apart.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.transforms import transform_points
from orienter_nodes.vision.blob import Blob, DEFAULT_BLUR, find_mark
from orienter_nodes.vision.render import CameraModel


class PoseNotIdentified(InputError):
    """The observed mark is farther than the allowed residual from every expected image."""


@dataclass(frozen=True)
class PoseIdentification:
    """The identified pose: index, pose (x, y, psi), residual distance and distance margin."""

    index: int
    pose: tuple[float, float, float]
    distance: float
    margin: float
    mark: tuple[float, float]


def _poses(poses) -> np.ndarray:
    arr = np.asarray(poses, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 3 or len(arr) == 0 or not np.all(np.isfinite(arr)):
        raise InputError('the poses must be a non-empty list of finite (x, y, psi) triples')
    return arr


def check_mark(mark_point: Sequence[float], poses, camera: CameraModel) -> None:
    """Raise InputError unless the camera can see the mark ``mark_point`` (part frame, m) in
    every known pose (k, 3): the images T_i p lie in its field (``CameraModel.field``).

    That bounds the mark by the field too: the part it is painted on has its origin within the
    field of view's size of it, or the mark would not be in the image together with the part.
    The reasons name the bounds and the parameters that set them.
    """
    p = np.asarray(mark_point, dtype=float)
    size = camera.field_of_view
    if p.shape != (2,) or not np.all(np.isfinite(p)) or np.max(np.abs(p)) > size:
        raise InputError(f'the mark must be a point on the part within field_of_view = {size:g} m '
                         f'of the part-frame origin in x and y; got {tuple(map(float, p))} m '
                         '(parameter field_of_view)')
    images = transform_points(_poses(poses), p)
    outside = np.flatnonzero(~camera.in_view(images))
    if len(outside):
        i = int(outside[0])
        (x0, x1), (y0, y1) = camera.field()
        raise InputError(f'in poses[{i}] the mark would be at ({images[i, 0]:.4g}, '
                         f'{images[i, 1]:.4g}) m, outside the camera\'s field x in [{x0:g}, '
                         f'{x1:g}] m, y in [{y0:g}, {y1:g}] m (parameters field_of_view, '
                         'centre_x, centre_y): the camera could never see it there')


def identify_pose(mark_world: Sequence[float], poses, mark_point: Sequence[float], *,
                  max_residual: float = math.inf) -> PoseIdentification:
    """Assign an observed mark position (world) to the nearest expected mark image."""
    arr = _poses(poses)
    z = np.asarray(mark_world, dtype=float)
    if z.shape != (2,) or not np.all(np.isfinite(z)):
        raise InputError(f'the observed mark must be a finite (x, y) point; got {mark_world!r}')
    expected = transform_points(arr, mark_point)
    dist = np.hypot(*(expected - z).T)
    order = np.argsort(dist)
    k = int(order[0])
    margin = float(dist[order[1]] - dist[k]) if len(dist) > 1 else math.inf
    if dist[k] > max_residual:
        raise PoseNotIdentified(f'the mark at ({z[0]:.4f}, {z[1]:.4f}) is {dist[k]:.4f} from '
                                f'the nearest expected position (pose {k}); at most '
                                f'{max_residual:.4f} allowed')
    pose = tuple(float(q) for q in arr[k])
    return PoseIdentification(k, pose, float(dist[k]), margin, (float(z[0]), float(z[1])))


def identify_from_image(image: np.ndarray, camera: CameraModel, poses,
                        mark_point: Sequence[float], threshold: float, *,
                        max_residual: float = math.inf,
                        blur_sigma: float = DEFAULT_BLUR) -> tuple[Blob, PoseIdentification]:
    """Find the mark in ``image`` (taken with ``blur_sigma`` px blur), map it to the world and
    identify the pose."""
    blob = find_mark(image, threshold, blur_sigma=blur_sigma)
    world = camera.image_to_world([[blob.u, blob.v]])[0]
    return blob, identify_pose(world, poses, mark_point, max_residual=max_residual)
