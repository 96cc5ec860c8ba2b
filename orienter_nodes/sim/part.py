"""The simulated part: a rigid, uniform-density plate built from an outline.

The collision shape is the outline's convex hull: a parallel-jaw gripper only ever touches the
hull (Rao 1993, Sec. 1.4, assumptions 1-2).  An outline with circular arcs (a GP-part, per-vertex
bulges in the DXF convention) becomes a chain of chords, each spanning ``ARC_STEP`` at most:
where the jaws rest on an arc (a ramp of the transfer function, Rao 1993, Sec. 3.3) the chain
turns the part to the nearest chord, at most ARC_STEP / 2 away, far below the gripper's angular
accuracy, and where they rest on a segment the chain is exact; ``CHORD_LENGTH`` says why large
arcs get finer chords.  Mass, centre of mass and moment of inertia come
from the outline itself when it is a simple polygon (uniform areal density), so a non-convex part
has its true inertia; a point set that is not a simple polygon gets the inertia of its hull.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
import pymunk

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import check_angle
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.hull import convex_hull, maximum_width, minimum_width, polygon_area
from orienter_nodes.geometry.shapes import self_intersects
from orienter_nodes.geometry.tolerances import AREA_RTOL
from orienter_nodes.sim.config import GripperConfig

ARC_STEP = math.radians(0.25)
"""rad: the largest angle an arc's chord spans in the collision shape."""
FINE_ARC_STEP = math.radians(0.05)
"""rad: the smallest angle a chord spans (a large arc is not cut finer than this)."""
CHORD_LENGTH = 2e-5
"""m: the longest chord, between those two angles.  Each chord's normal is a kink of the chain's
diameter function, where its slope jumps by the chord's length: where d is nearly flat (two arcs
almost concentric) a long chord holds the part at its kink short of the true minimum (0.25 deg
chords on 20 mm arcs stopped random rounded hexagons up to 3 deg short in 1 squeeze of 300;
20 um chords keep them within 0.7 deg), while small fillets keep the cheap 0.25 deg chords (the
collision test's cost grows with the chords)."""
MAX_CHAIN_POINTS = 8192
"""Largest outline, arcs as chords included, a part becomes (bounds the collision shape)."""


class PartPose(NamedTuple):
    """Part pose in the world frame: position (m) of the part-frame origin and psi in [0, 2 pi)."""

    x: float
    y: float
    psi: float


def check_pose(pose: Sequence[float]) -> PartPose:
    """Return ``pose`` (x, y, psi) as a PartPose if it holds three finite numbers, psi within
    ``MAX_ANGLE`` (reduced into [0, 2 pi)); whether the part is in reach is the gripper's
    check."""
    try:
        values = [float(v) for v in pose]
    except (TypeError, ValueError):
        raise InputError(f'a part pose is (x, y, psi) in metres and radians, got {pose!r}') \
            from None
    if len(values) != 3:
        raise InputError(f'a part pose has 3 numbers (x, y, psi), got {len(values)}')
    if not all(math.isfinite(v) for v in values):
        raise InputError(f'a part pose must be finite, got {tuple(values)}')
    return PartPose(values[0], values[1], check_angle(values[2], 'the part angle theta'))


def part_outline(outline, config: GripperConfig,
                 bulges=None) -> tuple[np.ndarray, np.ndarray, float]:
    """Validate an outline (part frame, metres); return it as an (n, 2) array, its hull and the
    hull's diameter (m, the part's size).

    Accepts anything ``convex_hull`` reads as (n, 2), or an object with an ``outline``,
    ``points`` or ``vertices`` attribute holding one (a ``PartShape``).  ``bulges`` (one per
    point, DXF convention; None or empty: a polygon) turn edges into arcs, which the returned
    outline carries as chains of chords (``arc_chain``).  Refuses, with ``InputError``, what
    ``convex_hull`` refuses (NaN, fewer than 3 distinct points, all points on a line), what
    ``GPPart.from_bulges`` refuses, more than ``max_vertices`` points, and parts outside the
    size bounds.
    """
    outline = _points_of(outline)
    limit = config.max_vertices
    if bulges is not None and np.any(np.asarray(bulges, dtype=np.float64) != 0.0):
        outline = arc_chain(outline, bulges, config.max_vertices)
        limit = len(outline)
    hull = convex_hull(outline, max_points=limit, max_vertices=limit)
    points = np.asarray(outline, dtype=np.float64)
    size = maximum_width(hull)
    if not config.min_part_size <= size <= config.max_part_size:
        raise InputError(f'the part is {size:.4g} m across; the gripper takes parts from '
                         f'{config.min_part_size} to {config.max_part_size} m '
                         f'(parameters min_part_size, max_part_size)')
    thinnest = minimum_width(hull)
    if thinnest < config.min_part_width:
        raise InputError(f'the part is only {thinnest:.4g} m thick at its thinnest; the jaws '
                         f'need at least {config.min_part_width} m (parameter min_part_width)')
    return points, hull, size


def arc_chain(outline, bulges, max_vertices: int) -> np.ndarray:
    """The outline of a GP-part (points and bulges, at most ``max_vertices`` points) with every
    arc replaced by chords spanning CHORD_LENGTH / radius, within [FINE_ARC_STEP, ARC_STEP];
    refuses more than ``MAX_CHAIN_POINTS``."""
    part = GPPart.from_bulges(outline, bulges, max_features=max_vertices)
    arcs = dict(part.arcs())
    out = []
    for i, vertex in enumerate(part.vertices):
        out.append(vertex)
        if i not in arcs:
            continue
        arc = arcs[i]
        step = min(ARC_STEP, max(FINE_ARC_STEP, CHORD_LENGTH / arc.radius))
        k = max(2, int(math.ceil(abs(arc.sweep) / step)))
        if len(out) + k > MAX_CHAIN_POINTS:
            raise InputError(f'the arcs of the part need more than {MAX_CHAIN_POINTS} chords '
                             f'of {math.degrees(FINE_ARC_STEP):g}-{math.degrees(ARC_STEP):g} '
                             'deg (at most CHORD_LENGTH long); the simulated gripper takes no '
                             'more')
        t = arc.start_angle + arc.sweep * np.arange(1, k) / k
        out.extend(np.stack([arc.centre[0] + arc.radius * np.cos(t),
                             arc.centre[1] + arc.radius * np.sin(t)], axis=1))
    return np.array(out)


class PartBody(NamedTuple):
    """A part on the table: its pymunk body and hull shape, and its true mass (kg)."""

    body: pymunk.Body
    shape: pymunk.Poly
    mass: float


def build_part_body(points: np.ndarray, hull: np.ndarray, size: float, pose: PartPose,
                    config: GripperConfig) -> PartBody:
    """Make the dynamic pymunk body and hull shape of a validated outline at ``pose``.

    ``points``, ``hull`` and ``size`` are what ``part_outline`` returns.

    The body origin is the part-frame origin, so ``body.position`` and ``body.angle`` are the
    pose (x, y, psi) of the conventions: a part-frame point v lies at R(psi) v + (x, y).  The
    centre of gravity is the outline's centroid.  The angle is set before the position: pymunk
    turns a body about its centre of gravity, so the other order would leave the origin at
    (x, y) + c - R(psi) c.  The body moves on the table as ``table_drag`` says.
    """
    polygon = _mass_polygon(points, hull, size)
    mass = config.areal_density * abs(polygon_area(polygon))
    centroid = _centroid(polygon)
    moment = pymunk.moment_for_poly(mass, [tuple(p) for p in polygon],
                                    offset=(-centroid[0], -centroid[1]))
    scale = config.time_step / config.drag_time
    body = pymunk.Body(mass * scale, moment * scale)
    body.center_of_gravity = centroid
    body.angle = pose.psi
    body.position = (pose.x, pose.y)
    body.velocity_func = table_drag
    shape = pymunk.Poly(body, [tuple(v) for v in hull])
    shape.friction = 1.0        # the jaws carry the coefficient (pymunk multiplies the two)
    shape.elasticity = 0.0
    return PartBody(body, shape, mass)


def exact_outline(outline, hull: np.ndarray, bulges=None) -> GPPart:
    """The part as the planner sees it: its outline with exact arcs, or for a polygon its hull
    (``outline``, ``hull`` and ``bulges`` as ``part_outline`` took and returned them)."""
    if bulges is not None and np.any(np.asarray(bulges, dtype=np.float64) != 0.0):
        return GPPart.from_bulges(_points_of(outline), bulges)
    return GPPart(np.asarray(hull, dtype=np.float64), np.zeros(len(hull)))


def _points_of(outline):
    """The points of an outline, or of an object with an ``outline``, ``points`` or
    ``vertices`` attribute holding them (a ``PartShape``)."""
    for attribute in ('outline', 'points', 'vertices'):
        if hasattr(outline, attribute) and not isinstance(outline, np.ndarray):
            return getattr(outline, attribute)
    return outline


def table_drag(body: pymunk.Body, gravity, damping: float, dt: float) -> None:
    """Velocity integrator of a part on the table: it starts every step at rest.

    Quasi-static sliding (Rao 1993, Sec. 1.4, assumption 5): the table is a viscous drag in its
    inertia-free limit.  A force f moves the part at the drag-limited velocity
    f * drag_time / m, a torque t turns it at t * drag_time / I, and no momentum carries over
    from one step to the next, so the part moves only while the jaws push it.  The solver gets
    exactly that from a body whose velocity starts every step at zero and whose mass and moment
    are m * time_step / drag_time and I * time_step / drag_time (``build_part_body``), so the
    motion does not depend on the time step.
    """
    pymunk.Body.update_velocity(body, gravity, 0.0, dt)


def squeeze_force(mass: float, config: GripperConfig) -> float:
    """Jaw force (N) for a part of ``mass`` kg: ``squeeze_force``, more for heavy parts.

    The gripper squeezes with at least ``squeeze_force_per_mass`` times the part's mass: the
    squeeze torque grows with the part's size but its moment of inertia, and so the table's
    resistance to turning, with the fourth power, so at one force a large part turns orders of
    magnitude slower than a small one and may not come to rest within ``max_squeeze_time``.
    """
    return max(config.squeeze_force, config.squeeze_force_per_mass * mass)


def _mass_polygon(points: np.ndarray, hull: np.ndarray, size: float) -> np.ndarray:
    """The polygon whose area carries the mass: the outline if it is simple, else its hull.

    ``size`` is the hull's diameter (m); it scales the test for an outline of (near) zero area.
    """
    if self_intersects(points):
        return hull
    if abs(polygon_area(points)) <= AREA_RTOL * size ** 2:
        return hull
    return points


def _centroid(polygon: np.ndarray) -> tuple[float, float]:
    """Area centroid of a simple polygon (either winding), by the shoelace formula."""
    x, y = polygon[:, 0], polygon[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    six_area = 3.0 * cross.sum()
    return (float(((x + xn) * cross).sum() / six_area),
            float(((y + yn) * cross).sum() / six_area))
