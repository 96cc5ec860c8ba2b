"""Sub-pixel centroid of the registration mark in a mono8 image.

The mark is the bright blob above ``threshold`` (the renderer's `RenderSettings.mark_threshold`
by default: halfway between the part's and the mark's grey levels).  The image near the mark is
I = U + (L - U) g, where L is the mark's level, U the scene under it (part, table, or both when
the mark sits at the part's edge or a vertex) and g the blurred mark coverage.  The centroid of g
is the mark's centre (the blur is symmetric), so the weights must be g, the mark's excess over
its *local* surround, and must not count part pixels.  Steps:

1. Pixels above the threshold; their median gives a coarse centre that ignores isolated noise,
   their count a first radius R = sqrt(count / pi).
2. A square window around it, sized from R plus a blur margin; the mark level L is the median of
   the brighter half of the above-threshold pixels (the mark's plateau).
3. ``CENTROID_ITERATIONS`` times: the surround level U(p) of each pixel p is the (bilinear) image
   value where the ray from the current centre through p meets the circle of radius
   R + SURROUND_GAP + SURROUND_BLUR * blur_sigma, just outside the blurred rim; the weight is
   w(p) = clip((I - U) / (L - U), 0, 1) (the excess over the level below, clipped at 0) inside
   that circle and 0 outside; the centre becomes the w-weighted centroid with pixel centres at
   (j + 0.5, i + 0.5), and R = sqrt(sum w / pi).

On the mark's plateau w = 1 whatever lies beneath, so the part's brightness only enters through
the rim pixels where the part's edge crosses the rim (a single base level for the whole window,
e.g. read off its border, would pull the centroid about 3 px toward the part when the mark sits at
an edge).  Validated to 0.25 px for marks on the part, across its edges and on its vertices, with
blur up to 1 px and the default noise (test/test_vision_blob.py).

Coordinates follow `orienter_nodes.vision.render`: u along columns, v along rows.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from orienter_nodes.errors import InputError

MIN_PIXELS = 3
"""Fewest above-threshold pixels accepted as a mark."""
WINDOW_MARGIN = 4
"""Pixels added around the blob's equivalent radius for the centroid window (blur margin)."""
WINDOW_BLUR_MARGIN = 2.0
"""Further window margin per pixel of blur sigma."""
SURROUND_GAP = 1.0
"""Pixels between the mark's rim and the circle where the surround level is read."""
SURROUND_BLUR = 0.5
"""Further surround distance per pixel of blur sigma (the blurred rim is wider)."""
CENTROID_ITERATIONS = 3
"""Re-estimations of centre and radius with the surround read around the previous centre."""
MIN_CONTRAST = 1.0
"""Grey levels: the smallest mark-over-surround step a weight is divided by."""
DEFAULT_BLUR = 1.0
"""Blur sigma (pixels) assumed when the caller does not give one (the renderer's default)."""


class MarkNotFound(InputError):
    """The image holds no blob bright enough to be the registration mark."""


@dataclass(frozen=True)
class Blob:
    """The mark's sub-pixel centre (u, v) in image coordinates, pixel count and contrast."""

    u: float
    v: float
    pixels: int
    contrast: float


def _bilinear(win: np.ndarray, y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Bilinear samples of ``win`` at fractional (row, column) indices, clamped to the window."""
    h, w = win.shape
    x = np.clip(x, 0.0, max(w - 1.0, 0.0))
    y = np.clip(y, 0.0, max(h - 1.0, 0.0))
    x0 = np.minimum(np.floor(x).astype(int), max(w - 2, 0))
    y0 = np.minimum(np.floor(y).astype(int), max(h - 2, 0))
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = x - x0, y - y0
    return ((win[y0, x0] * (1 - fx) + win[y0, x1] * fx) * (1 - fy)
            + (win[y1, x0] * (1 - fx) + win[y1, x1] * fx) * fy)


def find_mark(image: np.ndarray, threshold: float, *, min_pixels: int = MIN_PIXELS,
              blur_sigma: float = DEFAULT_BLUR) -> Blob:
    """Locate the registration mark in a mono8 image (module docstring).

    ``blur_sigma`` (pixels) is the optical blur the image was taken with; it sets how far
    outside the mark's rim the surround level is read.
    """
    img = np.asarray(image)
    if img.ndim != 2 or img.size == 0:
        raise InputError(f'the image must be a 2-D mono8 array; got shape {img.shape}')
    if not math.isfinite(threshold):
        raise InputError('the mark threshold must be a finite grey level')
    if not (math.isfinite(blur_sigma) and blur_sigma >= 0):
        raise InputError(f'the blur must be a finite sigma >= 0 pixels; got {blur_sigma!r}')
    rows, cols = np.nonzero(img > threshold)
    if len(rows) < min_pixels:
        raise MarkNotFound(f'no mark in the image: {len(rows)} pixels above grey level '
                           f'{threshold:.0f}, at least {min_pixels} needed')
    rc, cc = int(np.median(rows)), int(np.median(cols))
    radius = math.sqrt(len(rows) / math.pi)
    half = int(math.ceil(radius + WINDOW_MARGIN + WINDOW_BLUR_MARGIN * blur_sigma))
    r0, r1 = max(0, rc - half), min(img.shape[0], rc + half + 1)
    c0, c1 = max(0, cc - half), min(img.shape[1], cc + half + 1)
    win = img[r0:r1, c0:c1].astype(np.float64)
    bright = np.sort(img[rows, cols].astype(np.float64))
    level = float(np.median(bright[len(bright) // 2:]))
    ii, jj = np.mgrid[0:win.shape[0], 0:win.shape[1]].astype(np.float64)
    cy, cx = float(rc - r0), float(cc - c0)
    surround = radius + SURROUND_GAP + SURROUND_BLUR * blur_sigma
    total, base = 0.0, float(threshold)
    for _ in range(CENTROID_ITERATIONS):
        dy, dx = ii - cy, jj - cx
        rho = np.hypot(dy, dx)
        scale = surround / np.where(rho > 0, rho, 1.0)
        below = _bilinear(win, cy + dy * scale, cx + dx * scale)
        weights = np.clip((win - below) / np.maximum(level - below, MIN_CONTRAST), 0.0, 1.0)
        weights[rho > surround] = 0.0
        total = float(weights.sum())
        if total <= 0:
            raise MarkNotFound('the mark candidate has no contrast against its surroundings')
        cy = float((weights.sum(axis=1) * np.arange(win.shape[0])).sum()) / total
        cx = float((weights.sum(axis=0) * np.arange(win.shape[1])).sum()) / total
        base = float(np.median(below[rho <= surround]))
        radius = math.sqrt(total / math.pi)
        surround = radius + SURROUND_GAP + SURROUND_BLUR * blur_sigma
    return Blob(c0 + 0.5 + cx, r0 + 0.5 + cy, int(len(rows)), level - base)
