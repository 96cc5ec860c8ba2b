"""GP-parts for examples, tests and benchmarks: the dissertation's curved parts and random ones.

* ``pie``, ``disc``, ``reuleaux_polygon``: the pie slice of Rao 1993, Figs. 1.3, 3.6, 3.19 and
  two parts of constant width (Sec. 1.4.3);
* ``rounded_polygon``: a convex polygon whose edges bow outwards by random arcs (no ramps: no two
  arcs share a centre);
* ``cut_disc``: a disc with disjoint caps cut off by chords; the remaining arcs share the disc's
  centre, so wherever two of them face each other d is constant (ramps of Gamma);
* ``filleted_rectangle``: a rectangle with its four corners rounded (four arcs), as CAD draws
  machined plates;
* ``flattened_disc``: the part of Rao 1993, Fig. 3.11 (Thm 12): a disc with two short parallel
  flats, two arcs and two segments; Gamma has one step of width 2 z per half turn, the rest a ramp.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.shapes import random_convex_polygon


def rounded_polygon(n: int, rng: np.random.Generator, radius: float = 1.0,
                    arc_share: float = 0.5) -> GPPart:
    """A random convex n-gon (``random_convex_polygon``) with about ``arc_share`` of its edges
    turned into outward arcs; each arc's included angle is at most the smaller exterior angle at
    its ends, so the outline stays convex."""
    v = random_convex_polygon(n, rng, radius)
    edges = np.roll(v, -1, axis=0) - v
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turn = np.mod(np.roll(heading, -1) - heading, 2 * math.pi)      # at the end of edge i
    room = np.minimum(turn, np.roll(turn, 1))                        # both ends of edge i
    sweep = np.where(rng.random(n) < arc_share, rng.uniform(0.1, 0.9, n) * room, 0.0)
    return GPPart.from_bulges(v, np.tan(sweep / 4.0))


def cut_disc(k: int, rng: np.random.Generator, radius: float = 1.0,
             max_cut: float = 0.8) -> GPPart:
    """A disc of ``radius`` with k disjoint caps cut off at random (each chord spans at most
    ``max_cut`` of its share 2 pi / k of the circle)."""
    if k < 1:
        raise InputError(f'a cut disc needs at least one cut, got {k}')
    share = 2 * math.pi / k
    offset = rng.uniform(0.0, 2 * math.pi)
    points, bulges = [], []
    for j in range(k):
        span = rng.uniform(0.15, max_cut) * share
        lo = offset + j * share + rng.uniform(0.0, share - span)
        points += [(math.cos(lo), math.sin(lo)), (math.cos(lo + span), math.sin(lo + span))]
        bulges += [0.0, None]
    angles = [math.atan2(y, x) for x, y in points]
    for j in range(k):
        gap = (angles[(2 * j + 2) % (2 * k)] - angles[2 * j + 1]) % (2 * math.pi)
        bulges[2 * j + 1] = math.tan(gap / 4.0)
    return GPPart.from_bulges(radius * np.array(points), bulges)


def flattened_disc(z: float, radius: float = 1.0) -> GPPart:
    """Rao 1993, Fig. 3.11: two arcs of one circle and two flats at normal angles +-pi/2, each
    flat seen from the centre under 2 z (0 < z < pi / 2): a step of width 2 z centred on the
    flats' stable orientation, a ramp elsewhere."""
    if not 0.0 < z < 0.5 * math.pi:
        raise InputError(f'z must lie in (0, pi / 2) rad, got {z!r}')
    a, h = radius * math.sin(z), radius * math.cos(z)
    arc = math.tan((math.pi - 2.0 * z) / 4.0)
    return GPPart.from_bulges([(a, h), (-a, h), (-a, -h), (a, -h)], [0.0, arc, 0.0, arc])


def filleted_rectangle(width: float, height: float, radius: float) -> GPPart:
    """A ``width`` x ``height`` rectangle centred on the origin whose corners are quarter
    circles of ``radius`` (0 < radius < half the shorter side)."""
    if not 0.0 < radius < 0.5 * min(width, height):
        raise InputError(f'a fillet radius must lie in (0, {0.5 * min(width, height):g}), '
                         f'got {radius!r}')
    x, y, r = 0.5 * width, 0.5 * height, radius
    quarter = math.tan(math.pi / 8.0)
    points = [(-x + r, -y), (x - r, -y), (x, -y + r), (x, y - r), (x - r, y), (-x + r, y),
              (-x, y - r), (-x, -y + r)]
    return GPPart.from_bulges(points, [0.0, quarter] * 4)


def pie(radius: float, half_angle: float) -> GPPart:
    """The pie-shaped part of Rao 1993, Figs. 1.3, 3.6, 3.19: apex at the origin, an arc of
    ``radius`` from direction pi / 2 - half_angle to pi / 2 + half_angle (rad)."""
    a, b = math.pi / 2 - half_angle, math.pi / 2 + half_angle
    pts = [(0.0, 0.0), (radius * math.cos(a), radius * math.sin(a)),
           (radius * math.cos(b), radius * math.sin(b))]
    return GPPart.from_bulges(pts, [0.0, math.tan(half_angle / 2.0), 0.0])


def disc(radius: float, centre=(0.0, 0.0)) -> GPPart:
    """A disc: two half circles (bulge 1)."""
    x, y = centre
    return GPPart.from_bulges([(x - radius, y), (x + radius, y)], [1.0, 1.0])


def reuleaux_polygon(k: int, circumradius: float = 1.0) -> GPPart:
    """A Reuleaux polygon of odd order k: each side an arc centred at the opposite vertex, so
    the part has constant width (Rao 1993, Sec. 1.4.3)."""
    if k < 3 or k % 2 == 0:
        raise InputError(f'a Reuleaux polygon needs an odd order >= 3, got {k}')
    t = 2 * math.pi * np.arange(k) / k
    pts = circumradius * np.stack([np.cos(t), np.sin(t)], axis=1)
    return GPPart.from_bulges(pts, np.full(k, math.tan(math.pi / (4 * k))))
