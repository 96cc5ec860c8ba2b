"""Test data shared by several test modules (importable: pytest puts test/ on sys.path)."""

import math

import numpy as np


def star_polygon(rng, n, r_min=0.3):
    """Random simple star-shaped (usually non-convex) polygon around the origin, radius <= 1."""
    t = (np.arange(n) + rng.uniform(0.05, 0.95, n)) * 2 * math.pi / n
    r = rng.uniform(r_min, 1.0, n)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def random_poses(rng, k):
    """k random rigid poses (x, y, theta): positions ~ N(0, 1), angles uniform."""
    return np.column_stack([rng.normal(0, 1.0, (k, 2)), rng.uniform(0, 2 * math.pi, k)])


def e8_parts(d1, d2):
    """rao.md E8: equilateral triangle of altitude d1, a house of widths d1 / d2, a square of
    side d2."""
    side = 2 * d1 / math.sqrt(3)
    return {
        'triangle': [(0, 0), (side, 0), (side / 2, d1)],
        'house': [(0, 0), (d2, 0), (d2, 0.7 * d1), (d2 / 2, d1), (0, 0.7 * d1)],
        'square': [(0, 0), (d2, 0), (d2, d2), (0, d2)],
    }
