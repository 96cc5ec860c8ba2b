"""Synthetic overhead camera: a mono8 image of a part and its registration mark in a pose.

The camera looks straight down (orthographic) at the world plane.  The image is ``width`` x
``height`` pixels of side ``field_of_view / width`` metres, centred on the world point
``centre``; image column u grows with world x and image row v grows against world y.  Continuous
image coordinates put pixel (row i, column j) on [j, j + 1) x [i, i + 1), so its centre is at
(j + 0.5, i + 0.5).

Rendering is exact area coverage along x and supersampled along y: each pixel row is cut by
``supersampling`` horizontal sample lines, each line meets the outline in exact crossing
points (even-odd rule), and every span adds its exact overlap with each pixel.  The mark is a
disc painted over the part.  Blur is a separable Gaussian, noise is additive Gaussian in grey
levels, and the result is rounded and clipped to uint8.  This stands in for the Sony camera and
SRI Image-Calc chain of Rao 1993, Sec. 3.6.6 (3x3 Gaussian smoothing there).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError

MAX_PIXELS = 4096 * 4096
"""Largest image (pixels) the renderer accepts."""
MAX_SUPERSAMPLING = 16
"""Largest number of sample lines per pixel row."""
BLUR_RADIUS_SIGMAS = 3.0
"""The Gaussian kernel is truncated at this many standard deviations."""


@dataclass(frozen=True)
class CameraModel:
    """Orthographic overhead camera: resolution, field of view (metres across), image centre."""

    width: int = 640
    height: int = 480
    field_of_view: float = 0.32
    centre: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        if not (isinstance(self.width, int) and isinstance(self.height, int)
                and self.width > 0 and self.height > 0):
            raise InputError(f'the image size must be positive whole pixels; got '
                             f'{self.width!r} x {self.height!r}')
        if self.width * self.height > MAX_PIXELS:
            raise InputError(f'the image has {self.width * self.height} pixels; at most '
                             f'{MAX_PIXELS} allowed')
        if not (math.isfinite(self.field_of_view) and self.field_of_view > 0):
            raise InputError(f'the field of view must be a positive width in metres; got '
                             f'{self.field_of_view!r}')
        if len(self.centre) != 2 or not all(math.isfinite(c) for c in self.centre):
            raise InputError('the camera centre must be a finite (x, y) point')

    @property
    def pixel_size(self) -> float:
        """Side of one square pixel in metres."""
        return self.field_of_view / self.width

    def world_to_image(self, points) -> np.ndarray:
        """Continuous image coordinates (u, v) of world points (m, 2)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        s = self.pixel_size
        u = (p[:, 0] - self.centre[0]) / s + 0.5 * self.width
        v = 0.5 * self.height - (p[:, 1] - self.centre[1]) / s
        return np.stack([u, v], axis=1)

    def field(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """The imaged world rectangle, ((x_min, x_max), (y_min, y_max)) in metres."""
        half_x = 0.5 * self.field_of_view
        half_y = half_x * self.height / self.width
        cx, cy = self.centre
        return (cx - half_x, cx + half_x), (cy - half_y, cy + half_y)

    def in_view(self, points) -> np.ndarray:
        """For each world point (m, 2): True if it lies in the imaged rectangle (``field``)."""
        p = np.asarray(points, dtype=float).reshape(-1, 2)
        (x0, x1), (y0, y1) = self.field()
        return (p[:, 0] >= x0) & (p[:, 0] <= x1) & (p[:, 1] >= y0) & (p[:, 1] <= y1)

    def image_to_world(self, uv) -> np.ndarray:
        """World points of continuous image coordinates (m, 2)."""
        q = np.asarray(uv, dtype=float).reshape(-1, 2)
        s = self.pixel_size
        x = self.centre[0] + (q[:, 0] - 0.5 * self.width) * s
        y = self.centre[1] + (0.5 * self.height - q[:, 1]) * s
        return np.stack([x, y], axis=1)


@dataclass(frozen=True)
class RenderSettings:
    """Grey levels, mark size (metres), noise (grey levels), blur (pixels) and supersampling."""

    background: float = 40.0
    part_level: float = 140.0
    mark_level: float = 250.0
    mark_radius: float = 0.002
    noise_sigma: float = 3.0
    blur_sigma: float = 1.0
    supersampling: int = 4

    def __post_init__(self):
        for name in ('background', 'part_level', 'mark_level'):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 255.0):
                raise InputError(f'the {name.replace("_", " ")} must be a grey level in '
                                 f'[0, 255]; got {value!r}')
        if not (math.isfinite(self.mark_radius) and self.mark_radius > 0):
            raise InputError(f'the mark radius must be positive; got {self.mark_radius!r}')
        if not (math.isfinite(self.noise_sigma) and self.noise_sigma >= 0):
            raise InputError(f'the pixel noise must be >= 0 grey levels; got '
                             f'{self.noise_sigma!r}')
        if not (math.isfinite(self.blur_sigma) and 0 <= self.blur_sigma <= 20):
            raise InputError(f'the blur must be between 0 and 20 pixels; got '
                             f'{self.blur_sigma!r}')
        if not (isinstance(self.supersampling, int)
                and 1 <= self.supersampling <= MAX_SUPERSAMPLING):
            raise InputError(f'the supersampling must be a whole number in 1..'
                             f'{MAX_SUPERSAMPLING}; got {self.supersampling!r}')

    @property
    def mark_threshold(self) -> float:
        """Grey level halfway between the part and the mark, for the blob detector."""
        return 0.5 * (self.part_level + self.mark_level)


def pose_points(points, pose: Sequence[float]) -> np.ndarray:
    """Part-frame points (m, 2) moved by pose (x, y, psi): R(psi) p + (x, y)."""
    p = np.asarray(points, dtype=float).reshape(-1, 2)
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return np.stack([pose[0] + c * p[:, 0] - s * p[:, 1], pose[1] + s * p[:, 0] + c * p[:, 1]],
                    axis=1)


def _image_points(camera: CameraModel, points, pose: Sequence[float], what: str) -> np.ndarray:
    """Image coordinates of part-frame ``points`` in ``pose``; InputError if they overflow
    (a part or mark some 1e300 m away: no pixel arithmetic can place it)."""
    with np.errstate(over='ignore', invalid='ignore'):
        uv = camera.world_to_image(pose_points(points, pose))
    if not np.all(np.isfinite(uv)):
        raise InputError(f'{what} in pose ({pose[0]:.4g}, {pose[1]:.4g}, {pose[2]:.4g}) lies too '
                         'far from the camera for its image coordinates to be represented')
    return uv


def _sample_lines(v_lo: float, v_hi: float, height: int, ss: int):
    r0, r1 = max(0, int(math.floor(v_lo))), min(height, int(math.ceil(v_hi)))
    if r1 <= r0:
        return r0, r1, np.empty(0)
    rows = np.arange(r0, r1)
    lines = (rows[:, None] + (np.arange(ss) + 0.5)[None, :] / ss).ravel()
    return r0, r1, lines


def _span_coverage(lines_per_row: int, a: np.ndarray, b: np.ndarray, c0: int, c1: int):
    """Coverage (rows, cols) of spans [a, b] per sample line (L, K), NaN spans ignored."""
    cols = np.arange(c0, c1, dtype=float)
    a = np.nan_to_num(a, nan=0.0)[..., None]
    b_ = np.nan_to_num(b, nan=0.0)[..., None]
    over = np.clip(b_ - cols, 0.0, 1.0) - np.clip(a - cols, 0.0, 1.0)
    per_line = over.sum(axis=1)                                     # (L, C)
    return per_line.reshape(-1, lines_per_row, len(cols)).mean(axis=1)


def polygon_coverage(vertices_uv: np.ndarray, width: int, height: int, ss: int):
    """Exact-in-x, supersampled-in-y pixel coverage of a polygon in image coordinates.

    Returns (r0, c0, coverage) where coverage[i, j] is the covered fraction of pixel
    (r0 + i, c0 + j); the window is the polygon's bounding box clipped to the image.
    """
    u, v = vertices_uv[:, 0], vertices_uv[:, 1]
    r0, r1, lines = _sample_lines(v.min(), v.max(), height, ss)
    c0, c1 = max(0, int(math.floor(u.min()))), min(width, int(math.ceil(u.max())))
    if len(lines) == 0 or c1 <= c0:
        return r0, c0, np.zeros((0, 0))
    pu, pv = u, v
    qu, qv = np.roll(u, -1), np.roll(v, -1)
    y = lines[:, None]
    straddle = (pv <= y) != (qv <= y)
    with np.errstate(divide='ignore', invalid='ignore'):
        x = pu + (y - pv) * (qu - pu) / (qv - pv)
    x = np.where(straddle, x, np.nan)
    x.sort(axis=1)
    k = int(np.count_nonzero(straddle, axis=1).max()) // 2 * 2
    x = x[:, :k]
    return r0, c0, _span_coverage(ss, x[:, 0::2], x[:, 1::2], c0, c1)


def disc_coverage(centre_uv: np.ndarray, radius: float, width: int, height: int, ss: int):
    """Pixel coverage of a disc in image coordinates; same return as `polygon_coverage`."""
    cu, cv = float(centre_uv[0]), float(centre_uv[1])
    r0, r1, lines = _sample_lines(cv - radius, cv + radius, height, ss)
    c0, c1 = max(0, int(math.floor(cu - radius))), min(width, int(math.ceil(cu + radius)))
    if len(lines) == 0 or c1 <= c0:
        return r0, c0, np.zeros((0, 0))
    half = np.sqrt(np.maximum(radius * radius - (lines - cv) ** 2, 0.0))
    half = np.where(np.abs(lines - cv) < radius, half, np.nan)
    return r0, c0, _span_coverage(ss, (cu - half)[:, None], (cu + half)[:, None], c0, c1)


def gaussian_kernel(sigma: float) -> np.ndarray:
    """Normalised 1-D Gaussian taps truncated at BLUR_RADIUS_SIGMAS sigma."""
    radius = max(1, int(math.ceil(BLUR_RADIUS_SIGMAS * sigma)))
    t = np.arange(-radius, radius + 1, dtype=float)
    k = np.exp(-0.5 * (t / sigma) ** 2)
    return (k / k.sum()).astype(np.float32)


def blur(image: np.ndarray, sigma: float) -> np.ndarray:
    """Separable Gaussian blur with edge-replicating borders (float32 in, float32 out)."""
    if sigma <= 0:
        return image
    k = gaussian_kernel(sigma)
    r = len(k) // 2
    padded = np.pad(image, ((0, 0), (r, r)), mode='edge')
    tmp = k[0] * padded[:, 0:image.shape[1]]
    for t in range(1, len(k)):
        tmp += k[t] * padded[:, t:t + image.shape[1]]
    padded = np.pad(tmp, ((r, r), (0, 0)), mode='edge')
    out = k[0] * padded[0:image.shape[0]]
    for t in range(1, len(k)):
        out += k[t] * padded[t:t + image.shape[0]]
    return out


def render_part(outline, pose: Sequence[float], mark_point: Sequence[float] | None = None, *,
                camera: CameraModel = CameraModel(), settings: RenderSettings = RenderSettings(),
                rng: np.random.Generator | None = None) -> np.ndarray:
    """Mono8 image (height, width) of the part in ``pose`` with its mark at ``mark_point``.

    ``outline`` and ``mark_point`` are in the part frame (metres); ``pose`` is (x, y, psi) in
    the world.  ``rng`` drives the pixel noise (a fresh default generator when None).
    """
    pts = np.asarray(outline, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3 or not np.all(np.isfinite(pts)):
        raise InputError('the outline must be at least 3 finite (x, y) points')
    if len(pose) != 3 or not all(math.isfinite(float(q)) for q in pose):
        raise InputError(f'the pose must be a finite (x, y, psi); got {pose!r}')
    ss, w, h = settings.supersampling, camera.width, camera.height
    image = np.full((h, w), settings.background, dtype=np.float32)
    uv = _image_points(camera, pts, pose, 'the part outline')
    r0, c0, cov = polygon_coverage(uv, w, h, ss)
    window = image[r0:r0 + cov.shape[0], c0:c0 + cov.shape[1]]
    window += np.float32(settings.part_level - settings.background) * cov.astype(np.float32)
    boxes = [(r0, r0 + cov.shape[0], c0, c0 + cov.shape[1])] if cov.size else []
    if mark_point is not None:
        muv = _image_points(camera, [mark_point], pose, 'the mark')[0]
        radius = settings.mark_radius / camera.pixel_size
        r0m, c0m, mcov = disc_coverage(muv, radius, w, h, ss)
        mwin = image[r0m:r0m + mcov.shape[0], c0m:c0m + mcov.shape[1]]
        mcov = mcov.astype(np.float32)
        mwin *= 1.0 - mcov
        mwin += np.float32(settings.mark_level) * mcov
        if mcov.size:
            boxes.append((r0m, r0m + mcov.shape[0], c0m, c0m + mcov.shape[1]))
    if settings.blur_sigma > 0 and boxes:
        # Outside the drawn boxes the image is uniform, so only their neighbourhood changes.
        pad = len(gaussian_kernel(settings.blur_sigma)) // 2 + 1
        ra, rb = max(0, min(b[0] for b in boxes) - pad), min(h, max(b[1] for b in boxes) + pad)
        ca, cb = max(0, min(b[2] for b in boxes) - pad), min(w, max(b[3] for b in boxes) + pad)
        image[ra:rb, ca:cb] = blur(image[ra:rb, ca:cb], settings.blur_sigma)
    if settings.noise_sigma > 0:
        rng = rng if rng is not None else np.random.default_rng()
        image += np.float32(settings.noise_sigma) * rng.standard_normal((h, w), dtype=np.float32)
    np.clip(image, 0.0, 255.0, out=image)
    return np.rint(image).astype(np.uint8)
