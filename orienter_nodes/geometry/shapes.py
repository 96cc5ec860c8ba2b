"""Part outlines: the default part set and random convex polygons (metres).

Outlines are (n, 2) float64 arrays in the part frame, counter-clockwise, centred on the centroid
of their vertices.  ``l_shape`` is the one non-convex outline (the planners use its hull).
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import minimum_width

DEFAULT_PART_SIZE = 0.04
"""Characteristic size (m) of the default parts: their longest dimension is about this."""

RANDOM_12GON_SEED = 12
"""Seed of the default part set's random convex 12-gon, so that it is the same everywhere."""

_MAX_RANDOM_ATTEMPTS = 100


def _centred(vertices) -> np.ndarray:
    v = np.asarray(vertices, dtype=np.float64)
    return v - v.mean(axis=0)


def _positive(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise InputError(f'{name} must be a positive finite number, got {value!r}')


def self_intersects(points: np.ndarray) -> bool:
    """True if two edges of the closed polygon properly cross (vectorised, O(n^2), n bounded)."""
    a = points
    b = np.roll(points, -1, axis=0)

    def orient(u, v, w):
        return ((v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1])
                - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0]))

    p, q = a[:, None, :], b[:, None, :]
    r, s = a[None, :, :], b[None, :, :]
    cross = (orient(r, s, p) * orient(r, s, q) < 0) & (orient(p, q, r) * orient(p, q, s) < 0)
    return bool(cross.any())


def regular_polygon(k: int, circumradius: float = 1.0, phase: float = 0.0) -> np.ndarray:
    """Regular k-gon (k >= 3) with its first vertex at angle ``phase`` (rad)."""
    if int(k) != k or k < 3:
        raise InputError(f'a regular polygon needs an integer number of sides >= 3, got {k!r}')
    _positive(circumradius=circumradius)
    angles = phase + 2.0 * math.pi * np.arange(int(k)) / int(k)
    return circumradius * np.stack([np.cos(angles), np.sin(angles)], axis=1)


def rectangle(width: float, height: float) -> np.ndarray:
    """Axis-aligned rectangle, ``width`` along x."""
    _positive(width=width, height=height)
    return _centred([(0.0, 0.0), (width, 0.0), (width, height), (0.0, height)])


def triangle_345(scale: float = 1.0) -> np.ndarray:
    """Right triangle, legs 4 * scale (along x) and 3 * scale (along y), hypotenuse 5 * scale."""
    _positive(scale=scale)
    return _centred([(0.0, 0.0), (4.0 * scale, 0.0), (0.0, 3.0 * scale)])


def l_shape(width: float = 1.0, height: float = 1.0, thickness: float = 1.0 / 3.0) -> np.ndarray:
    """Non-convex L: a ``width`` x ``thickness`` foot and a ``thickness`` x ``height`` upright."""
    _positive(width=width, height=height, thickness=thickness)
    if thickness >= min(width, height):
        raise InputError('the thickness of an L-shape must be smaller than its width and height')
    t = thickness
    return _centred([(0.0, 0.0), (width, 0.0), (width, t), (t, t), (t, height), (0.0, height)])


def isosceles_trapezoid(bottom: float = 1.0, top: float = 0.5,
                        height: float = 0.5) -> np.ndarray:
    """Isosceles trapezoid with parallel sides ``bottom`` and ``top`` (along x)."""
    _positive(bottom=bottom, top=top, height=height)
    if top == bottom:
        raise InputError('an isosceles trapezoid needs top != bottom (otherwise use rectangle)')
    inset = 0.5 * (bottom - top)
    return _centred([(0.0, 0.0), (bottom, 0.0), (bottom - inset, height), (inset, height)])


def random_convex_polygon(n: int, rng: np.random.Generator, radius: float = 1.0) -> np.ndarray:
    """Random convex polygon with exactly n hull vertices (Valtr's method), CCW.

    The vertices are scaled so that the farthest one is ``radius`` from their centroid.  Draws
    whose hull loses a vertex to the collinearity tolerance are redrawn.
    """
    from orienter_nodes.geometry.hull import convex_hull

    if int(n) != n or n < 3:
        raise InputError(f'a random convex polygon needs n >= 3 vertices, got {n!r}')
    _positive(radius=radius)
    n = int(n)
    for _ in range(_MAX_RANDOM_ATTEMPTS):
        v = _centred(_valtr_polygon(n, rng))
        v *= radius / np.hypot(v[:, 0], v[:, 1]).max()
        hull = convex_hull(v, max_vertices=max(n, 3))
        if len(hull) == n:
            return hull
    raise RuntimeError(f'could not draw a convex {n}-gon in {_MAX_RANDOM_ATTEMPTS} attempts')


def _valtr_polygon(n: int, rng: np.random.Generator) -> np.ndarray:
    """Valtr (1995): random x and y chains, paired at random, sorted by angle, summed."""
    def chain_steps(values: np.ndarray) -> np.ndarray:
        values = np.sort(values)
        lo, hi, inner = values[0], values[-1], values[1:-1]
        upper = rng.random(n - 2) < 0.5
        up = np.concatenate([[lo], inner[upper], [hi]])
        down = np.concatenate([[lo], inner[~upper], [hi]])
        return np.concatenate([np.diff(up), -np.diff(down)])

    dx = chain_steps(rng.random(n))
    dy = rng.permutation(chain_steps(rng.random(n)))
    steps = np.stack([dx, dy], axis=1)
    steps = steps[np.argsort(np.arctan2(steps[:, 1], steps[:, 0]))]
    return np.cumsum(steps, axis=0)


def default_part_set(size: float = DEFAULT_PART_SIZE) -> dict[str, np.ndarray]:
    """The nine default parts, longest dimension about ``size`` metres.

    Asymmetric, rotationally symmetric (r = 2 to 6), non-convex and random shapes: the fixtures
    the orienting, simulator and gripper tests and the gripper benchmark share.
    """
    _positive(size=size)
    half = 0.5 * size
    return {
        'rectangle_2to1': rectangle(size, half),
        'triangle_345': triangle_345(size / 5.0),
        'l_shape': l_shape(size, size, size / 3.0),
        'isosceles_trapezoid': isosceles_trapezoid(size, half, half),
        'regular_triangle': regular_polygon(3, half),
        'square': regular_polygon(4, half, math.pi / 4.0),
        'regular_pentagon': regular_polygon(5, half),
        'regular_hexagon': regular_polygon(6, half),
        'random_12gon': random_convex_polygon(12, np.random.default_rng(RANDOM_12GON_SEED),
                                              half),
    }


def random_part(rng: np.random.Generator, min_width: float, max_vertices: int = 12) -> np.ndarray:
    """A random convex part for trials: 3 to ``max_vertices`` vertices, 2-5 cm across (the
    farthest vertex 1-2.5 cm from the centroid), drawn again until its minimum width is at least
    ``min_width`` (m; no slivers)."""
    while True:
        outline = random_convex_polygon(int(rng.integers(3, max_vertices + 1)), rng,
                                        float(rng.uniform(0.01, 0.025)))
        if minimum_width(outline) >= min_width:
            return outline
