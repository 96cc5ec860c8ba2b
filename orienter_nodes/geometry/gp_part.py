"""Generalized polygonal parts (GP-parts): outlines of line segments and circular arcs.

Rao 1993, Sec. 3.3 (after Laumond): a GP-part is bounded by segments and circular arcs.  The
outline is given the way CAD exports it, as a closed DXF-style polyline: vertices p_0, ..., p_{n-1}
and one *bulge* per vertex, b_i = tan(theta_i / 4), where theta_i is the included angle of the arc
from p_i to p_{i+1} (positive counter-clockwise, |theta_i| < 2 pi); b_i = 0 is a straight segment,
so all-zero bulges are a polygon and b = 1 is a half circle.  On a counter-clockwise outline a
positive bulge bows outwards (convex), a negative one inwards.

``GPPart.from_bulges`` validates the outline and stores it counter-clockwise; every arc is known
exactly by its centre, radius and the normal angles it spans, which is all the hull, the diameter
and radius functions and the centre of mass need.  ``sample`` gives a polygon through points of
the outline for rendering only: no planner uses it.
"""

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import AREA_RTOL, LENGTH_RTOL

MAX_FEATURES = 4096
"""Largest number of vertices (segments plus arcs) an outline may have."""

MAX_BULGE = 1e3
"""Largest |bulge| accepted: tan(theta / 4) = 1e3 is an arc of 359.77 deg, all but a full circle
on a chord 1/1000 of its diameter; beyond it the chord no longer fixes the arc to float64."""

_SAMPLES_PER_TURN = 64


@dataclass(frozen=True)
class Arc:
    """A circular arc of the outline from ``start`` to ``end``: ``centre``, ``radius`` and the
    included angle ``sweep`` (rad, positive counter-clockwise, |sweep| < 2 pi).  ``start_angle``
    is the direction of ``start`` seen from the centre."""

    start: tuple[float, float]
    end: tuple[float, float]
    centre: tuple[float, float]
    radius: float
    sweep: float
    start_angle: float


class GPPart:
    """A simple closed outline of segments and circular arcs, counter-clockwise.

    ``vertices`` (n, 2) and ``bulges`` (n,): edge i runs from vertex i to vertex i + 1 (mod n),
    straight when its bulge is 0, else along the arc of included angle 4 atan(bulge).
    """

    def __init__(self, vertices: np.ndarray, bulges: np.ndarray):
        """Use ``from_bulges``: it validates and orients the outline."""
        self.vertices = vertices
        self.bulges = bulges

    @classmethod
    def from_bulges(cls, points, bulges=None, *, max_features: int = MAX_FEATURES) -> 'GPPart':
        """Validate a closed polyline with per-vertex bulges (DXF convention, see the module).

        ``bulges`` may be omitted or empty (a polygon).  A clockwise outline is reversed (its
        bulges negated and moved to the reversed edges).  Raises ``InputError`` for non-finite or
        misshapen input, more than ``max_features`` vertices, repeated consecutive vertices, a
        bulge beyond ``MAX_BULGE``, or an outline without area.
        """
        try:
            pts = np.array(points, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError('the outline must be a sequence of (x, y) points') from None
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise InputError(f'the outline must be an (n, 2) array of points; got shape '
                             f'{pts.shape}')
        n = len(pts)
        if n > max_features:
            raise InputError(f'the outline has {n} vertices; at most {max_features} are '
                             'accepted')
        if bulges is None or len(bulges) == 0:
            bulge = np.zeros(n)
        else:
            try:
                bulge = np.array(bulges, dtype=np.float64).reshape(-1)
            except (TypeError, ValueError):
                raise InputError('bulges must be numbers, one per vertex') from None
            if len(bulge) != n:
                raise InputError(f'the outline has {n} vertices but {len(bulge)} bulges; give '
                                 'one bulge per vertex (0 for a straight edge) or none')
        if not (np.all(np.isfinite(pts)) and np.all(np.isfinite(bulge))):
            raise InputError('the outline and its bulges must be finite numbers')
        if np.any(np.abs(bulge) > MAX_BULGE):
            raise InputError(f'a bulge is {float(np.max(np.abs(bulge))):g}; at most {MAX_BULGE:g}'
                             ' in magnitude is accepted (bulge = tan(included angle / 4))')
        if n < 2 or (n == 2 and not np.any(bulge != 0.0)):
            raise InputError(f'the outline has {n} vertices; a part needs at least 3, or 2 '
                             'joined by at least one arc')
        scale = float(np.max(np.ptp(pts, axis=0))) if n else 0.0
        chords = np.roll(pts, -1, axis=0) - pts
        if scale == 0.0 or np.any(np.hypot(chords[:, 0], chords[:, 1]) <= LENGTH_RTOL * scale):
            raise InputError('the outline repeats a vertex (two consecutive points coincide); '
                             'remove the duplicate')
        # An arc whose sagitta (|bulge| chord / 2 for a flat arc) is within the length tolerance
        # is straight: its centre would lie ~chord / |bulge| away, beyond float64's reach.
        lengths = np.hypot(chords[:, 0], chords[:, 1])
        bulge = np.where(0.5 * np.abs(bulge) * lengths <= LENGTH_RTOL * scale, 0.0, bulge)
        part = cls(pts, bulge)
        area = part.area()
        if abs(area) <= AREA_RTOL * scale * scale:
            raise InputError('the outline encloses no area')
        if area < 0.0:
            part = cls(pts[::-1].copy(), -np.roll(bulge[::-1], -1))
        return part

    @property
    def is_polygon(self) -> bool:
        """True when every edge is straight."""
        return not np.any(self.bulges)

    def arcs(self) -> list[tuple[int, Arc]]:
        """(edge index, ``Arc``) for every curved edge."""
        out = []
        for i in np.flatnonzero(self.bulges).tolist():
            out.append((i, self._arc(i)))
        return out

    def _arc(self, i: int) -> Arc:
        a = self.vertices[i]
        b = self.vertices[(i + 1) % len(self.vertices)]
        bulge = float(self.bulges[i])
        chord = b - a
        length = math.hypot(chord[0], chord[1])
        sweep = 4.0 * math.atan(bulge)
        radius = length * (1.0 + bulge * bulge) / (4.0 * abs(bulge))
        # The centre lies off the chord's midpoint, along its left normal, by
        # (chord / 2) cot(sweep / 2) = (chord / 2) (1 - b^2) / (2 b).
        offset = 0.25 * (1.0 - bulge * bulge) / bulge
        centre = 0.5 * (a + b) + offset * np.array([-chord[1], chord[0]])
        start_angle = math.atan2(a[1] - centre[1], a[0] - centre[0])
        return Arc(tuple(a.tolist()), tuple(b.tolist()), tuple(centre.tolist()), radius, sweep,
                   start_angle)

    def area(self) -> float:
        """Signed area (positive counter-clockwise): the polygon plus the circular segments."""
        return self._moments()[0]

    def centre_of_mass(self) -> np.ndarray:
        """Centre of mass of the uniform part bounded by the outline (Rao 1993, Sec. 3.4).

        The polygon of the vertices by the shoelace formula, plus or minus each circular segment
        between an arc and its chord: area r^2 (theta - sin theta) / 2, centroid on the arc's
        bisector 4 r sin^3(theta / 2) / (3 (theta - sin theta)) from the centre.
        """
        area, moment = self._moments()
        return moment / area

    def _moments(self) -> tuple[float, np.ndarray]:
        """(signed area, first moment (Sx, Sy)) of the region the outline bounds."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        area = 0.5 * float(cross.sum())
        moment = np.array([float(((v[:, 0] + w[:, 0]) * cross).sum()),
                           float(((v[:, 1] + w[:, 1]) * cross).sum())]) / 6.0
        for _, arc in self.arcs():
            theta = abs(arc.sweep)
            segment = 0.5 * arc.radius ** 2 * (theta - math.sin(theta))
            mid = arc.start_angle + 0.5 * arc.sweep
            reach = (4.0 * arc.radius * math.sin(0.5 * theta) ** 3
                     / (3.0 * (theta - math.sin(theta))))
            centroid = np.array(arc.centre) + reach * np.array([math.cos(mid), math.sin(mid)])
            sign = 1.0 if arc.sweep > 0.0 else -1.0
            area += sign * segment
            moment += sign * segment * centroid
        return area, moment

    def transformed(self, angle: float, offset=(0.0, 0.0), scale: float = 1.0) -> 'GPPart':
        """The same part scaled by ``scale`` > 0, turned by ``angle`` (rad, counter-clockwise)
        and moved by ``offset``: bulges are unchanged by similarities."""
        c, s = math.cos(angle), math.sin(angle)
        rotation = np.array([[c, -s], [s, c]])
        v = scale * self.vertices @ rotation.T + np.asarray(offset, dtype=np.float64)
        return GPPart(v, self.bulges.copy())

    def sample(self, points_per_turn: int = _SAMPLES_PER_TURN) -> np.ndarray:
        """A polygon through points of the outline (arcs at ``points_per_turn`` points per full
        turn): for drawing and rendering only, never for planning."""
        out = []
        for i, p in enumerate(self.vertices):
            out.append(p)
            if self.bulges[i] == 0.0:
                continue
            arc = self._arc(i)
            k = max(2, int(math.ceil(abs(arc.sweep) / (2 * math.pi) * points_per_turn)))
            t = arc.start_angle + arc.sweep * np.arange(1, k) / k
            out.extend(np.stack([arc.centre[0] + arc.radius * np.cos(t),
                                 arc.centre[1] + arc.radius * np.sin(t)], axis=1))
        return np.array(out)

