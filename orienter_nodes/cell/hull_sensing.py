"""The cell's hull sensor: an overhead image of a part, and its convex hull's extreme points.

Rao 1993, Sec. 3.1, Fig. 3.2: the sensor S reads the extreme points of the convex hull of each
part on the belt; the feeder then plans for that hull.  Here the image comes from the
synthetic camera of ``orienter_nodes.vision.render`` (exact area coverage, blur, Gaussian pixel
noise) and the hull is read back from the pixels alone:

1. the part mask: pixels above the grey level halfway between background and part, kept only
   where at least 5 of the 3 x 3 neighbourhood agree (an isolated noise pixel is not the part);
2. boundary points: in every mask row the first and last part pixel, and in every column the
   top and bottom one, each moved to the sub-pixel position where the grey level, linearly
   interpolated between the two pixel centres around it, crosses the threshold;
3. their convex hull (``geometry.hull.convex_hull``), then the vertices that lie within
   ``simplify_tolerance`` pixels of the line through their neighbours are dropped, flattest
   first: a straight edge sampled by pixel rows is one edge again;
4. the corners: blur and row sampling round a corner into a few short edges.  Every edge longer
   than ``corner_length`` pixels gets a least-squares line through the boundary points along its
   middle 80 %, and the short edges between two such edges are replaced by the two lines'
   intersection, so the extreme points are the part's corners, not the blur's.

The result is the measured outline in world coordinates (metres).  It says nothing about the
part's orientation, and the feeder does not need it to: a squeeze plan orients the part
whatever its starting orientation (Goldberg 1993).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.vision.render import CameraModel, render_part, RenderSettings

MIN_MASK_NEIGHBOURS = 5
"""Pixels of the 3 x 3 neighbourhood (itself included) that must be above the threshold."""


@dataclass(frozen=True)
class HullSensor:
    """An overhead camera over the belt's sensing spot, and how its image becomes a hull."""

    camera: CameraModel = field(default_factory=lambda: CameraModel(
        width=640, height=480, field_of_view=0.1))
    settings: RenderSettings = field(default_factory=lambda: RenderSettings(
        noise_sigma=3.0, blur_sigma=0.7))
    simplify_tolerance: float = 0.6      # pixels
    corner_length: float = 6.0           # pixels: shorter hull edges are a rounded corner
    max_vertices: int = 64

    def __post_init__(self):
        if not (np.isfinite(self.simplify_tolerance) and 0.0 <= self.simplify_tolerance <= 20.0):
            raise InputError('the hull simplification tolerance must be 0..20 pixels; got '
                             f'{self.simplify_tolerance!r}')
        if not (isinstance(self.max_vertices, int) and self.max_vertices >= 3):
            raise InputError(f'max_vertices must be a whole number >= 3; got '
                             f'{self.max_vertices!r}')

    @property
    def threshold(self) -> float:
        """Grey level halfway between the background and the part."""
        return 0.5 * (self.settings.background + self.settings.part_level)

    def image(self, outline, pose, rng: np.random.Generator | None = None) -> np.ndarray:
        """The mono8 frame of the part ``outline`` (part frame, m) in ``pose`` (x, y, psi)."""
        return render_part(outline, pose, None, camera=self.camera, settings=self.settings,
                           rng=rng)

    def measure(self, outline, pose, rng: np.random.Generator | None = None) -> np.ndarray:
        """The hull (world frame, m, counter-clockwise) the sensor reads for a part in ``pose``."""
        return self.extract(self.image(outline, pose, rng))

    def extract(self, image: np.ndarray) -> np.ndarray:
        """The convex hull's extreme points (m, world frame) of the part in a frame."""
        image = np.asarray(image)
        if image.shape != (self.camera.height, self.camera.width):
            raise InputError(f'the frame is {image.shape}; the camera makes '
                             f'{(self.camera.height, self.camera.width)}')
        grey = image.astype(float)
        mask = part_mask(grey, self.threshold)
        if mask.sum() < 9:
            raise InputError('no part in the sensor image (fewer than 9 part pixels)')
        if mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any():
            raise InputError('the part touches the border of the sensor image: its hull is cut '
                             'off (move the part into the field of view)')
        uv = np.concatenate([row_edges(grey, mask, self.threshold),
                             row_edges(grey.T, mask.T, self.threshold)[:, ::-1]])
        hull_uv = convex_hull(uv)
        hull_uv = simplify_hull(hull_uv, self.simplify_tolerance)
        hull_uv = sharpen_corners(hull_uv, uv, self.corner_length)
        if len(hull_uv) > self.max_vertices:
            raise InputError(f'the measured hull has {len(hull_uv)} vertices; at most '
                             f'{self.max_vertices} (parameter max_vertices)')
        world = self.camera.image_to_world(hull_uv)
        return world[::-1] if _area(world) < 0 else world   # image v grows against world y


def part_mask(grey: np.ndarray, threshold: float) -> np.ndarray:
    """Pixels above ``threshold`` backed by at least ``MIN_MASK_NEIGHBOURS`` of their 3 x 3."""
    above = (grey > threshold).astype(np.int8)
    padded = np.pad(above, 1)
    h, w = above.shape
    count = sum(padded[i:i + h, j:j + w] for i in range(3) for j in range(3))
    return (above > 0) & (count >= MIN_MASK_NEIGHBOURS)


def row_edges(grey: np.ndarray, mask: np.ndarray, threshold: float) -> np.ndarray:
    """Sub-pixel (u, v) of the first and last part pixel of every row that has one.

    A row's edge lies between the centre of its first part pixel j and the centre of pixel
    j - 1, where the grey level interpolated linearly between them crosses ``threshold``.
    """
    rows = np.flatnonzero(mask.any(axis=1))
    if len(rows) == 0:
        return np.empty((0, 2))
    sub = mask[rows]
    first = sub.argmax(axis=1)
    last = sub.shape[1] - 1 - sub[:, ::-1].argmax(axis=1)
    g = grey[rows]
    idx = np.arange(len(rows))
    inner_l, outer_l = g[idx, first], g[idx, np.maximum(first - 1, 0)]
    inner_r, outer_r = g[idx, last], g[idx, np.minimum(last + 1, g.shape[1] - 1)]
    u_left = first + 0.5 - _fraction(inner_l, outer_l, threshold)
    u_right = last + 0.5 + _fraction(inner_r, outer_r, threshold)
    v = rows + 0.5
    return np.concatenate([np.stack([u_left, v], 1), np.stack([u_right, v], 1)])


def _fraction(inner: np.ndarray, outer: np.ndarray, threshold: float) -> np.ndarray:
    """How far (0..1 of a pixel) from the inner pixel's centre the threshold is crossed."""
    span = inner - outer
    with np.errstate(divide='ignore', invalid='ignore'):
        t = np.where(span > 0, (inner - threshold) / span, 0.0)
    return np.clip(t, 0.0, 1.0)


def simplify_hull(hull: np.ndarray, tolerance: float) -> np.ndarray:
    """Drop, flattest first, the vertices within ``tolerance`` of their neighbours' chord."""
    pts = [tuple(p) for p in np.asarray(hull, dtype=float)]
    while len(pts) > 3:
        heights = [_height(pts[i - 1], pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
        i = int(np.argmin(heights))
        if heights[i] > tolerance:
            break
        del pts[i]
    return np.asarray(pts)


def sharpen_corners(hull: np.ndarray, boundary: np.ndarray, corner_length: float) -> np.ndarray:
    """Replace runs of edges shorter than ``corner_length`` by the meeting point of the fitted
    lines of the long edges on either side (step 4 of the module docstring)."""
    n = len(hull)
    nxt = np.roll(hull, -1, axis=0)
    lengths = np.hypot(*(nxt - hull).T)
    long_edges = np.flatnonzero(lengths >= corner_length)
    if len(long_edges) < 3:
        return hull
    lines = {int(i): _fitted_line(hull[i], nxt[i], boundary) for i in long_edges}
    corners = []
    for k, i in enumerate(long_edges):
        j = int(long_edges[(k + 1) % len(long_edges)])
        end, start = nxt[i], hull[j]          # the short run between edge i and edge j
        point = _intersection(lines[int(i)], lines[j])
        reach = corner_length + float(np.hypot(*(start - end)))
        run = [hull[(i + 1 + m) % n] for m in range((j - i - 1) % n + 1)]
        if point is not None and min(np.hypot(*(point - q)) for q in run) <= reach:
            corners.append(point)
        else:
            corners.extend(run)
    return convex_hull(np.asarray(corners)) if len(corners) >= 3 else hull


def _fitted_line(a: np.ndarray, b: np.ndarray, boundary: np.ndarray):
    """(point, unit direction) of the total-least-squares line through the boundary points within
    one pixel of the segment ab and along its middle 80 %; the segment itself if too few."""
    d = b - a
    length = float(np.hypot(*d))
    t = (boundary - a) @ d / (length * length)
    off = np.abs((boundary - a) @ np.array([-d[1], d[0]]) / length)
    near = boundary[(t > 0.1) & (t < 0.9) & (off <= 1.0)]
    if len(near) < 3:
        return a, d / length
    centre = near.mean(axis=0)
    _, _, vt = np.linalg.svd(near - centre, full_matrices=False)
    direction = vt[0] if vt[0] @ d >= 0 else -vt[0]
    return centre, direction


def _intersection(line1, line2):
    """Meeting point of two (point, direction) lines, None when (nearly) parallel."""
    (p, u), (q, v) = line1, line2
    det = u[0] * v[1] - u[1] * v[0]
    if abs(det) < 1e-6:
        return None
    t = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / det
    return p + t * u


def _height(a, b, c) -> float:
    """Distance of ``b`` from the line through ``a`` and ``c``."""
    ax, ay = c[0] - a[0], c[1] - a[1]
    length = float(np.hypot(ax, ay))
    if length == 0.0:
        return 0.0
    return abs(ax * (b[1] - a[1]) - ay * (b[0] - a[0])) / length


def _area(poly: np.ndarray) -> float:
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
