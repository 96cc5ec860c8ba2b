"""Parts a plan cannot (or can only just) tell apart.

* **Pseudo-twins** (Rao 1993, Sec. 2.2.1, Lemma 6): vertices u, v of different parts with
  R((u, v)) = {}; u and v witness that the parts are sigma-equivalent, and no single grasp
  separates them there.  Sec. 2.2.6 separates them with two grasps when R2((u, v)) is not empty:
  R2 = union over migrations of M(u, w, v, x) x R((w, x)), with the vertex migration range
  M(u, w) = the rotations that send u to w (one step of Gamma_u) and M(u, w, v, x) =
  M(u, w) intersected with M(v, x).
* **True twins** (Sec. 2.1.2, Theorem 4): parts with the same diameter function up to a
  rotation, i.e. the same cyclic ANGLES and PARTIALS.  Every grasp reads the same width on both
  from matching orientations, so no plan of any length can separate them.  Detected exactly from
  the hull edges; for outlines known to a length tolerance the edge orientations are merged as
  the diameter function merges its breakpoints (``geometry.diameter.transition_orientations``)
  and compared within their tolerances, partials within the length tolerance per edge.

Angles are gripper rotations delta in our convention (alpha_rao = -delta, see ``sensor``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.diameter import transition_orientations
from orienter_nodes.geometry.tolerances import ANGLE_TOL, direction_tolerances, LENGTH_RTOL
from orienter_nodes.planning.recognition.budget import PlanningBudget, UNLIMITED
from orienter_nodes.planning.recognition.sensor import HALF_TURN
from orienter_nodes.planning.recognition.stable_graph import IntervalSet, StableDiameterGraph


# --------------------------------------------------------------------------- Theorem 4
@dataclass(frozen=True)
class EdgeData:
    """ANGLES (edge orientations mod pi, sorted) and PARTIALS (total length at each) of a part,
    with each angle's tolerance (rad) and the length tolerance (m) the outline is known to."""

    angles: np.ndarray
    partials: np.ndarray
    tolerances: np.ndarray
    length_tol: float = 0.0

    @property
    def perimeter(self) -> float:
        """Sum of the partials (Cauchy: also the integral of d over a half-turn)."""
        return float(np.sum(self.partials))


def edge_data(hull: np.ndarray, length_tol: float = 0.0) -> EdgeData:
    """ANGLES and PARTIALS of a convex hull (``convex_hull``'s output, Rao 1993, Sec. 2.1.2).

    Edges parallel within what ``length_tol`` (m) implies for their lengths share an angle, as
    they share a breakpoint of d (``transition_orientations``: an edge of direction gamma is
    flush at -gamma mod pi).
    """
    e = np.roll(hull, -1, axis=0) - hull
    length = np.hypot(e[:, 0], e[:, 1])
    flush, tol, edge_flush = transition_orientations(
        np.arctan2(e[:, 1], e[:, 0]), direction_tolerances(length_tol, length))
    angles = np.mod(-flush, HALF_TURN)
    angles[angles > HALF_TURN - ANGLE_TOL] = 0.0
    order = np.argsort(angles)
    partials = np.bincount(edge_flush, weights=length, minlength=len(flush))
    return EdgeData(angles[order], partials[order], tol[order], float(length_tol))


def diameter_rotation(p: EdgeData, q: EdgeData) -> float | None:
    """rho with ANGLES(Q) = ANGLES(P) + rho (mod pi) and equal PARTIALS, or None (Theorem 4).

    Partials agree within ``LENGTH_RTOL`` of the perimeter plus twice the length tolerance (a
    partial holds at most two edges, opposite sides, each known to it); angles within
    ``10 ANGLE_TOL`` plus both angles' tolerances.
    """
    m = p.angles.size
    tol = LENGTH_RTOL * max(p.perimeter, q.perimeter) + 2.0 * max(p.length_tol, q.length_tol)
    if m != q.angles.size or abs(p.perimeter - q.perimeter) > tol * m:
        return None
    if np.any(np.abs(np.sort(p.partials) - np.sort(q.partials)) > tol):
        return None
    for k in range(m):
        rho = (q.angles[k] - p.angles[0]) % HALF_TURN
        qa = np.roll(q.angles, -k)
        qp = np.roll(q.partials, -k)
        da = wrap_signed(qa - p.angles - rho, HALF_TURN)
        angle_tol = ANGLE_TOL * 10 + p.tolerances + np.roll(q.tolerances, -k)
        if np.all(np.abs(da) < angle_tol) and np.all(np.abs(qp - p.partials) <= tol):
            return float(wrap_signed(rho, HALF_TURN))
    return None


@dataclass(frozen=True)
class IndistinguishableGroup:
    """Parts the plan may end on together, and why."""

    parts: tuple[str, ...]
    reason: str
    exact: bool


def true_twin_groups(names: Sequence[str], hulls: Sequence[np.ndarray],
                     length_tol: float = 0.0, budget: PlanningBudget = UNLIMITED
                     ) -> list[IndistinguishableGroup]:
    """Groups of parts with identical diameter functions (Theorem 4), found exactly from their
    convex hulls (as ``validate_request`` returns them), known to ``length_tol`` (m); ``budget``
    is checked once per part."""
    data = [edge_data(h, length_tol) for h in hulls]
    root = list(range(len(names)))
    rot: dict[tuple[int, int], float] = {}

    def find(i: int) -> int:
        while root[i] != i:
            root[i] = root[root[i]]
            i = root[i]
        return i

    perimeter = np.array([d.perimeter for d in data])
    order = np.argsort(perimeter, kind='stable')     # equal perimeter is necessary: only the
    ranked = perimeter[order]                         # parts within tolerance are compared
    for i in range(len(names)):
        budget.check()
        tol = 1e-6 * max(1.0, round(float(perimeter[i]), 6)) + 2.0 * length_tol * len(hulls[i])
        lo = np.searchsorted(ranked, perimeter[i] - tol, side='left')
        near = order[lo:np.searchsorted(ranked, perimeter[i] + tol, side='right')]
        for j in np.sort(near[near > i]).tolist():
            if abs(perimeter[i] - perimeter[j]) > tol:
                continue
            r = diameter_rotation(data[i], data[j])
            if r is not None:
                rot[(i, j)] = r
                root[find(j)] = find(i)
    groups: dict[int, list[int]] = {}
    for i in range(len(names)):
        groups.setdefault(find(i), []).append(i)
    out = []
    for members in groups.values():
        if len(members) < 2:
            continue
        parts = tuple(names[i] for i in members)
        rots = ', '.join(f'{names[j]} = {names[i]} turned by {math.degrees(r):.3f} deg'
                         for (i, j), r in rot.items() if i in members)
        out.append(IndistinguishableGroup(parts, (
            'identical diameter functions (Theorem 4: same ANGLES and PARTIALS; '
            f'{rots}); every grasp reads the same width on them, so no plan can separate them'),
            exact=True))
    return out


# --------------------------------------------------------------------------- R2 (Sec. 2.2.6)
def migration_range(graph: StableDiameterGraph, u: int, w: int) -> IntervalSet:
    """M(u, w): gripper rotations that send vertex u to vertex w (one step of Gamma_u)."""
    return _migration_ranges(graph, u, [w])[0]


def _migration_ranges(graph: StableDiameterGraph, u: int,
                      targets: Sequence[int]) -> list[IntervalSet]:
    """M(u, w) for every w in ``targets``, from one scan of u's breaks."""
    ei = graph.elementary_intervals([u])
    return [IntervalSet.from_mask(ei.lo, ei.hi, ei.outcome[0] == w) for w in targets]


@dataclass(frozen=True)
class SecondGraspSet:
    """R2((u, v)) as a union of products M(u, w, v, x) x R((w, x))."""

    products: tuple[tuple[int, int, IntervalSet, IntervalSet], ...]

    @property
    def empty(self) -> bool:
        """True when no two-grasp sequence separates the pair."""
        return not self.products

    def contains(self, first: float, second: float) -> bool:
        """True when rotating by ``first`` then ``second`` separates the pair."""
        return any(m.contains(first) and r.contains(second) for _, _, m, r in self.products)

    def example(self) -> tuple[float, float]:
        """A robust pair: middles of the widest pieces of the first product."""
        _, _, m, r = max(self.products, key=lambda t: min(t[2].widest()[1], t[3].widest()[1]))
        return m.widest()[0], r.widest()[0]


def second_grasp_breaking_set(graph: StableDiameterGraph, u: int, v: int) -> SecondGraspSet:
    """R2((u, v)) by edge migrations (Sec. 2.2.6, 'Computation of the R2(e)')."""
    pu, pv = int(graph.part[u]), int(graph.part[v])
    ws = range(graph.offset[pu], graph.offset[pu + 1])
    xs = range(graph.offset[pv], graph.offset[pv + 1])
    from_v = _migration_ranges(graph, v, xs)             # M(v, x): the same for every w
    products = []
    for w, muw in zip(ws, _migration_ranges(graph, u, ws)):
        if muw.empty:
            continue
        for x, mvx in zip(xs, from_v):
            m = muw.intersect(mvx)
            if m.empty or w == x:
                continue
            r = graph.breaking_set(w, x)
            if not r.empty:
                products.append((int(w), int(x), m, r))
    return SecondGraspSet(tuple(products))


@dataclass(frozen=True)
class PseudoTwinPair:
    """Vertices of two parts that witness sigma-equivalence (R(e) empty)."""

    part_a: str
    orientation_a: float
    part_b: str
    orientation_b: float
    separation: tuple[float, float] | None

    @property
    def separable(self) -> bool:
        """True when a two-grasp sequence (R2) separates the pair."""
        return self.separation is not None


def pseudo_twin_pairs(graph: StableDiameterGraph, names: Sequence[str]) -> list[PseudoTwinPair]:
    """Every witnessing pair (Lemma 6: R(e) = {}), with an R2 separation where one exists.

    Only pairs that ``unseparated_pairs`` cannot rule out get the exact R(e) scan, in the order
    of the components and of their vertices.
    """
    out = []
    for comp in graph.components:
        for u, v in unseparated_pairs(graph, comp):
            if not graph.breaking_set(u, v).empty:
                continue
            r2 = second_grasp_breaking_set(graph, u, v)
            out.append(PseudoTwinPair(
                names[graph.part[u]], float(graph.orientation[u]),
                names[graph.part[v]], float(graph.orientation[v]),
                None if r2.empty else r2.example()))
    return out


PROBE_ROTATIONS = 64
"""Gripper rotations at which ``unseparated_pairs`` compares every pair's readings."""
PROBE_CLEARANCE = 1e3 * ANGLE_TOL
"""A probe this close (rad) to a vertex's break does not count for it: breaks closer than
ANGLE_TOL are merged in the exact scan, so a probe between them may not be what any of its
elementary arcs reads."""
PROBE_BLOCK = 1 << 22
"""Pair-probe comparisons per block (bounds the memory of a large component)."""


def unseparated_pairs(graph: StableDiameterGraph, vertices: Sequence[int]
                      ) -> list[tuple[int, int]]:
    """Pairs (u, v) of ``vertices`` (u first in their order) of different parts that no probe
    rotation separates: a superset of the pairs with R((u, v)) empty.

    A pseudo-twin pair reads widths within eps of each other after *every* rotation, so a single
    rotation whose readings differ by eps or more proves R((u, v)) non-empty: it lies inside an
    elementary arc of the pair (it is at least ``PROBE_CLEARANCE`` from both vertices' breaks),
    where the exact scan reads the same widths.  The probes are ``PROBE_ROTATIONS`` rotations
    spread over the half-turn, compared for all pairs at once (vectorised, in blocks), so the
    quadratic number of pairs costs array work and only the few pairs left get the exact scan.
    """
    vs = np.asarray(vertices, dtype=int)
    if vs.size < 2:
        return []
    probes = (np.arange(PROBE_ROTATIONS) + 1.0 / math.sqrt(5.0)) * (HALF_TURN / PROBE_ROTATIONS)
    readings = np.empty((vs.size, probes.size))
    usable = np.empty((vs.size, probes.size), dtype=bool)
    for row, v in enumerate(vs.tolist()):
        graph.budget.check()
        readings[row] = graph.width[graph.migrate(v, probes)]
        breaks = graph.sensors[graph.part[v]].delta_breaks(int(graph.cls[v]))
        usable[row] = _clear_of(breaks, probes, PROBE_CLEARANCE)
    parts = graph.part[vs]
    block = max(1, PROBE_BLOCK // (vs.size * probes.size))
    out: list[tuple[int, int]] = []
    for lo in range(0, vs.size - 1, block):
        graph.budget.check()
        rows = slice(lo, min(lo + block, vs.size - 1))
        apart = np.abs(readings[rows, None, :] - readings[None, :, :]) >= graph.resolution
        separated = np.any(apart & usable[rows, None, :] & usable[None, :, :], axis=2)
        index = np.arange(rows.start, rows.stop)[:, None]
        keep = ~separated & (np.arange(vs.size)[None, :] > index) \
            & (parts[rows, None] != parts[None, :])
        for i, j in zip(*np.nonzero(keep)):
            out.append((int(vs[rows.start + i]), int(vs[j])))
    return out


def _clear_of(breaks: np.ndarray, angles: np.ndarray, clearance: float) -> np.ndarray:
    """Mask of ``angles`` (in [0, pi)) farther than ``clearance`` from every one of the sorted
    ``breaks`` (in [0, pi)), the distance taken modulo pi."""
    if breaks.size == 0:
        return np.ones(angles.size, dtype=bool)
    k = np.searchsorted(breaks, angles)
    after = breaks[k % breaks.size] + np.where(k == breaks.size, HALF_TURN, 0.0)
    before = breaks[k - 1] - np.where(k == 0, HALF_TURN, 0.0)
    return np.minimum(after - angles, angles - before) > clearance


def same_constant_sensor(graph: StableDiameterGraph, parts: Sequence[int]) -> bool:
    """True when all ``parts`` read one and the same width after every grasp (sigma constant).

    Then every grasp sequence reads the same widths on all of them: no plan can separate them.
    """
    widths = np.concatenate([graph.sensors[p].class_width for p in parts])
    return bool(np.ptp(widths) < graph.resolution)


CONSTANT_REASON = ('each reads the same width after every grasp (one stable width, constant '
                   'sensor function), so no plan can separate them')


def leaf_reason(graph: StableDiameterGraph, names: Sequence[str],
                twins: Sequence[IndistinguishableGroup]):
    """Explain why a leaf holding several candidates could not be refined."""
    exact = [set(g.parts) for g in twins]

    def reason(state: Sequence[int]) -> str:
        parts = sorted({names[graph.part[v]] for v in state})
        if len(state) < 2:
            return ''
        if len(parts) == 1:
            return (f'{parts[0]} identified; its orientation is one of {len(state)} that no '
                    'grasp or two-grasp sequence tells apart')
        if any(set(parts) <= g for g in exact):
            return 'identical diameter functions (Theorem 4): no plan can separate them'
        if same_constant_sensor(graph, sorted({int(graph.part[v]) for v in state})):
            return CONSTANT_REASON
        pairs = [(u, v) for i, u in enumerate(state) for v in state[i + 1:]
                 if graph.part[u] != graph.part[v]]
        if all(graph.breaking_set(u, v).empty for u, v in pairs):
            return ('pseudo-twins at their witnessing orientations: R(e) is empty for every '
                    'pair and no two-grasp sequence (R2, Rao 1993, Sec. 2.2.6) separates them')
        return (f'every grasp and two-grasp sequence reads widths that chain within the sensor '
                f'tolerance {graph.resolution:.3g} across them')

    return reason
