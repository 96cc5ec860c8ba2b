"""Graph of stable diameters and breaking sets R(e) (Rao 1993, Sec. 2.2.3: Lemma 6, Theorem 8).

Vertices are the stable orientations of every part, taken modulo each part's symmetry period (the
dissertation counts them in [0, pi); symmetric copies are indistinguishable by construction, so
they collapse into one vertex).  Two vertices are joined when their widths agree within the sensor
resolution eps: the tolerance graph G_eps of Sec. 2.2.3, whose connected components (single-linkage
clusters of the widths) are what one width reading cannot separate.

R(e) for e = (u, v) is the set of gripper rotations delta with |sigma_u(phi_u - delta) -
sigma_v(phi_v - delta)| >= eps.  In the dissertation's angle alpha = -delta this is exactly
eps R(e) of Sec. 2.2.3.  It is built by the merged scan of Lemma 6 over the step ends of the two
sensor functions (here: the *elementary intervals* of the merged break lists).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np

from orienter_nodes.planning.recognition.budget import PlanningBudget, UNLIMITED
from orienter_nodes.planning.recognition.sensor import (
    HALF_TURN, WIDTH_REL_TOL, SensorFunction, distinct_breaks)


@dataclass(frozen=True)
class IntervalSet:
    """A union of open arcs (lo_i, hi_i) of the circle R / pi Z, with lo_i in [0, pi), hi_i > lo_i.

    Endpoints are excluded on purpose: a plan only ever uses interior angles (Rao 1993, Sec. 2.2:
    pick alpha in the middle of its admissible range to tolerate control error).
    """

    lo: np.ndarray
    hi: np.ndarray

    @property
    def empty(self) -> bool:
        """True when no rotation is in the set."""
        return self.lo.size == 0

    def measure(self) -> float:
        """Total length (rad)."""
        return float(np.sum(self.hi - self.lo))

    def contains(self, delta: float) -> bool:
        """True when ``delta`` (any real, taken mod pi) lies strictly inside one of the arcs."""
        x = float(delta) % HALF_TURN
        return bool(np.any(((self.lo < x) & (x < self.hi))
                           | ((self.lo < x + HALF_TURN) & (x + HALF_TURN < self.hi))))

    def widest(self) -> tuple[float, float]:
        """(middle mod pi, half-width) of the widest arc."""
        i = int(np.argmax(self.hi - self.lo))
        return float(((self.lo[i] + self.hi[i]) / 2) % HALF_TURN), float(
            (self.hi[i] - self.lo[i]) / 2)

    @classmethod
    def from_mask(cls, lo: np.ndarray, hi: np.ndarray, mask: np.ndarray) -> 'IntervalSet':
        """Merge consecutive selected elementary arcs (cyclically) into maximal arcs."""
        if not np.any(mask):
            return cls(np.empty(0), np.empty(0))
        if np.all(mask):
            return cls(np.array([lo[0]]), np.array([lo[0] + HALF_TURN]))
        m = mask.size
        start = int(np.argmin(mask))                     # an unselected arc: begin after it
        los: list[float] = []
        his: list[float] = []
        open_lo = None
        for k in range(1, m + 1):
            j = (start + k) % m
            shift = HALF_TURN if start + k >= m else 0.0
            if mask[j] and open_lo is None:
                open_lo = lo[j] + shift
            if not mask[j] and open_lo is not None:
                los.append(open_lo)
                his.append(lo[j] + shift)
                open_lo = None
        if open_lo is not None:
            los.append(open_lo)
            his.append(hi[start] + HALF_TURN)
        los_a = np.asarray(los)
        his_a = np.asarray(his)
        shift = np.floor(los_a / HALF_TURN) * HALF_TURN
        return cls(los_a - shift, his_a - shift)

    def intersect(self, other: 'IntervalSet') -> 'IntervalSet':
        """Intersection of two arc sets."""
        los, his = [], []
        for a, b in zip(self.lo, self.hi):
            for c, d in zip(other.lo, other.hi):
                for s in (-HALF_TURN, 0.0, HALF_TURN):
                    lo, hi = max(a, c + s), min(b, d + s)
                    if hi > lo:
                        los.append(lo % HALF_TURN)
                        his.append(lo % HALF_TURN + hi - lo)
        return IntervalSet(np.asarray(los), np.asarray(his))


@dataclass(frozen=True)
class ElementaryIntervals:
    """The arcs between consecutive merged breaks of several vertices (Lemma 6, Lemma 9).

    Inside one arc every vertex's grasp outcome is constant, so the arcs' middles are the only
    rotations a planner needs to try (Corollary to Lemma 9).  ``outcome[k, j]`` is the vertex that
    vertex ``vertices[k]`` migrates to when the gripper rotates by ``mid[j]``.
    """

    vertices: tuple[int, ...]
    lo: np.ndarray
    hi: np.ndarray
    outcome: np.ndarray

    @property
    def mid(self) -> np.ndarray:
        """Middle of every arc, in [0, pi)."""
        return ((self.lo + self.hi) / 2) % HALF_TURN

    @property
    def half_width(self) -> np.ndarray:
        """Half-width of every arc: the rotation error the middle tolerates."""
        return (self.hi - self.lo) / 2


class StableDiameterGraph:
    """Vertices = stable classes of all parts; adjacency = equal width within eps (Theorem 8).

    ``budget`` is checked by the two operations every planner loop is made of (a scan of
    elementary intervals, a width clustering), so a plan on this graph stops when it runs out.
    """

    def __init__(self, sensors: Sequence[SensorFunction], tolerance: float = 0.0,
                 budget: PlanningBudget = UNLIMITED) -> None:
        self.budget = budget
        self.sensors = tuple(sensors)
        part, cls = [], []
        for p, s in enumerate(self.sensors):
            part.extend([p] * s.n_classes)
            cls.extend(range(s.n_classes))
        self.part = np.asarray(part, dtype=int)
        self.cls = np.asarray(cls, dtype=int)
        self.offset = np.concatenate([[0], np.cumsum([s.n_classes for s in self.sensors])])
        self.width = np.concatenate([s.class_width for s in self.sensors])
        self.orientation = np.concatenate([s.class_orientation for s in self.sensors])
        scale = float(np.max(self.width)) if self.width.size else 1.0
        #: Widths closer than this are one reading (the eps of Sec. 2.2.3, never below round-off).
        self.resolution = max(float(tolerance), WIDTH_REL_TOL * scale)
        self._breaking: dict[tuple[int, int], IntervalSet] = {}

    @property
    def n_vertices(self) -> int:
        """Number of vertices."""
        return int(self.part.size)

    def vertex(self, part: int, cls: int) -> int:
        """Global vertex id of class ``cls`` of part ``part``."""
        return int(self.offset[part] + cls)

    def clusters(self, vertices: Sequence[int], widths: np.ndarray | None = None
                 ) -> list[list[int]]:
        """Connected components of G_eps on ``vertices``: single-linkage groups of widths.

        Sorted by width; consecutive widths closer than the resolution share a group.
        """
        self.budget.check()
        v = np.asarray(vertices, dtype=int)
        if v.size == 0:
            return []
        w = self.width[v] if widths is None else np.asarray(widths)
        order = np.argsort(w, kind='stable')
        cut = np.flatnonzero(np.diff(w[order]) >= self.resolution) + 1
        return [sorted(set(int(x) for x in v[g])) for g in np.split(order, cut)]

    @cached_property
    def components(self) -> tuple[tuple[int, ...], ...]:
        """``clusters`` of all the vertices: the components of G_eps, computed once."""
        return tuple(tuple(c) for c in self.clusters(range(self.n_vertices)))

    def migrate(self, vertex: int, delta) -> np.ndarray:
        """Vertex reached from ``vertex`` by rotating the gripper by ``delta`` and squeezing."""
        p = int(self.part[vertex])
        return self.offset[p] + self.sensors[p].grasp_class(int(self.cls[vertex]), delta)

    def elementary_intervals(self, vertices: Sequence[int]) -> ElementaryIntervals:
        """Merged scan of the break lists of ``vertices`` (Lemma 6: two; Lemma 9: a clique)."""
        self.budget.check()
        vs = tuple(int(v) for v in vertices)
        brk = [self.sensors[self.part[v]].delta_breaks(int(self.cls[v])) for v in vs]
        allb = np.sort(np.concatenate(brk)) if brk else np.empty(0)
        if allb.size:                    # breaks closer than ANGLE_TOL are one break
            allb = allb[distinct_breaks(allb)]
        if allb.size == 0:
            lo, hi = np.array([0.0]), np.array([HALF_TURN])
        else:
            lo = allb
            hi = np.append(allb[1:], allb[0] + HALF_TURN)
        mid = ((lo + hi) / 2) % HALF_TURN
        outcome = np.empty((len(vs), lo.size), dtype=int)
        for row, v in enumerate(vs):          # a large set's rows are most of a split's work
            self.budget.check()
            outcome[row] = self.migrate(v, mid)
        return ElementaryIntervals(vs, lo, hi, outcome)

    def breaking_set(self, u: int, v: int) -> IntervalSet:
        """R((u, v)): rotations after which u and v read widths at least eps apart (Lemma 6)."""
        key = (min(u, v), max(u, v))
        if key not in self._breaking:
            ei = self.elementary_intervals(key)
            diff = np.abs(self.width[ei.outcome[0]] - self.width[ei.outcome[1]])
            self._breaking[key] = IntervalSet.from_mask(ei.lo, ei.hi, diff >= self.resolution)
        return self._breaking[key]
