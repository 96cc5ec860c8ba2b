"""Sub-pixel centroid of the registration mark in a mono8 image.

The mark is the bright blob above ``threshold`` (the renderer's `RenderSettings.mark_threshold`
by default: halfway between the part's and the mark's grey levels).  Steps:

1. Pixels above the threshold; their median gives a coarse centre that ignores isolated noise.
2. A square window around it, sized from the blob's pixel count plus a blur margin; the local
   base level is the median of the window's border (the part around the mark).
3. Intensity-weighted centroid of (I - base) over the window's pixels brighter than
   base + WEIGHT_FLOOR * (peak - base), with pixel centres at (j + 0.5, i + 0.5).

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
WEIGHT_FLOOR = 0.2
"""Share of (peak - base) below which a pixel gets no weight (suppresses noise bias)."""


class MarkNotFound(InputError):
    """The image holds no blob bright enough to be the registration mark."""


@dataclass(frozen=True)
class Blob:
    """The mark's sub-pixel centre (u, v) in image coordinates, pixel count and contrast."""

    u: float
    v: float
    pixels: int
    contrast: float


def find_mark(image: np.ndarray, threshold: float, *, min_pixels: int = MIN_PIXELS) -> Blob:
    """Locate the registration mark in a mono8 image (module docstring)."""
    img = np.asarray(image)
    if img.ndim != 2 or img.size == 0:
        raise InputError(f'the image must be a 2-D mono8 array; got shape {img.shape}')
    if not math.isfinite(threshold):
        raise InputError('the mark threshold must be a finite grey level')
    rows, cols = np.nonzero(img > threshold)
    if len(rows) < min_pixels:
        raise MarkNotFound(f'no mark in the image: {len(rows)} pixels above grey level '
                           f'{threshold:.0f}, at least {min_pixels} needed')
    rc, cc = int(np.median(rows)), int(np.median(cols))
    half = int(math.ceil(math.sqrt(len(rows) / math.pi))) + WINDOW_MARGIN
    r0, r1 = max(0, rc - half), min(img.shape[0], rc + half + 1)
    c0, c1 = max(0, cc - half), min(img.shape[1], cc + half + 1)
    win = img[r0:r1, c0:c1].astype(np.float32)
    border = np.concatenate([win[0], win[-1], win[1:-1, 0], win[1:-1, -1]])
    base = float(np.median(border))
    peak = float(win.max())
    weights = win - base
    weights[weights < WEIGHT_FLOOR * (peak - base)] = 0.0
    total = float(weights.sum())
    if total <= 0:
        raise MarkNotFound('the mark candidate has no contrast against its surroundings')
    v = r0 + 0.5 + float((weights.sum(axis=1) * np.arange(win.shape[0])).sum()) / total
    u = c0 + 0.5 + float((weights.sum(axis=0) * np.arange(win.shape[1])).sum()) / total
    return Blob(u, v, int(len(rows)), peak - base)
