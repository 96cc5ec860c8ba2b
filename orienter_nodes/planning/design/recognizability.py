"""Design for recognizability: the smallest chamfer that lets the jaw-width sensor tell two
parts apart.  Rao 1993, Sec. 3.6.4 ("Design for recognizability") states the principle for the
registration mark only: shape the part for what the sensor must see.  The method here, which
changes the part's outline so that its diameter function differs, is this project's
(``docs/design_for_recognizability.md``).

Two parts are never separated when they have one diameter function (Theorem 4), and not at a
sensor tolerance eps when every grasp sequence reads widths within eps on both.  Cutting a
vertex v with a chamfer of leg s (the new edge joins the points s from v along its two edges)
adds an edge direction, so the diameter functions differ (Theorem 4 no longer holds), and
lowers the width of every stable orientation in which v touches a jaw by up to
s cos(theta / 2), theta the interior angle at v.  Whether that suffices is the recognition
planner's to say: a candidate is accepted only when ``plan_recognition`` of the changed pair
at eps ends every branch on a single part.

The search (``suggest_chamfer``): every hull vertex of either part is a candidate; the legs
grow geometrically from eps up to ``MAX_LEG_FRACTION`` of the shorter adjacent edge; the first
leg at which some vertex works is refined by bisection between it and the last leg that failed
there, and the smallest refined leg wins (ties: the shallower, then the smaller recognition
plan). No leg is shorter than eps: a smaller cut gives the part a resting face narrower than
the sensor resolves, whose plan relies on landing on that face (its basin shrinks with the
cut), which no designer should build on. The result is the smallest chamfer on that search,
verified; a separation that is not monotone in the leg could hide a smaller one between grid
points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL
from orienter_nodes.planning.design.catalogue import CataloguePart
from orienter_nodes.planning.recognition import plan_recognition, RecognitionPlan

MAX_LEG_FRACTION = 0.45
"""Largest chamfer leg, as a fraction of the shorter edge at the vertex (the cut must leave
both edges)."""
GROWTH = 1.5
"""Ratio between consecutive legs of the search grid."""
BISECTIONS = 10
"""Bisection steps that refine the first working leg (to 2^-10 of a grid step)."""


@dataclass(frozen=True)
class Chamfer:
    """A chamfer of leg ``leg`` (m) at vertex ``vertex`` (index in the outline, at
    ``corner``, m, part frame) of part ``part``; ``cut`` (m) is the new edge's length."""

    part: str
    vertex: int
    corner: tuple[float, float]
    leg: float
    cut: float


@dataclass
class Suggestion:
    """The change that separates a pair, the changed outline and its verified plan."""

    pair: tuple[str, str]
    chamfer: Chamfer
    outline: np.ndarray
    plan: RecognitionPlan
    tried: int

    def describe(self) -> str:
        c = self.chamfer
        other = self.pair[1] if c.part == self.pair[0] else self.pair[0]
        return (f"chamfer vertex {c.vertex} of '{c.part}' at ({c.corner[0] * 1e3:.3f}, "
                f'{c.corner[1] * 1e3:.3f}) mm: leg {c.leg * 1e3:.3f} mm, cut edge '
                f"{c.cut * 1e3:.3f} mm; then '{c.part}' and '{other}' are told apart by a "
                f'recognition plan of depth {self.plan.depth} '
                f'({len(self.plan.tree.nodes)} nodes; {self.tried} candidates tried)')


def chamfered(points, vertex: int, leg: float) -> np.ndarray:
    """``points`` (an outline, m) with vertex ``vertex`` cut by a chamfer of leg ``leg``:
    the vertex is replaced by the two points ``leg`` from it along its edges."""
    v = np.asarray(points, dtype=np.float64)
    n = len(v)
    here, before, after = v[vertex], v[(vertex - 1) % n], v[(vertex + 1) % n]
    lengths = np.hypot(*(before - here)), np.hypot(*(after - here))
    if not 0.0 < leg < min(lengths):
        raise InputError(f'a chamfer leg must lie in (0, {min(lengths):g}) m at vertex '
                         f'{vertex}; got {leg!r}')
    cut = [here + leg * (before - here) / lengths[0], here + leg * (after - here) / lengths[1]]
    return np.concatenate((v[:vertex], cut, v[vertex + 1:]))


def _hull_vertices(points: np.ndarray) -> list[int]:
    """Indices of the outline points that are hull vertices (only they touch a jaw)."""
    hull = convex_hull(points)
    return [int(np.argmin(np.hypot(*(points - h).T))) for h in hull]


def _max_leg(points: np.ndarray, vertex: int) -> float:
    n = len(points)
    here = points[vertex]
    return MAX_LEG_FRACTION * min(np.hypot(*(points[(vertex - 1) % n] - here)),
                                  np.hypot(*(points[(vertex + 1) % n] - here)))


def separates(outlines: dict[str, np.ndarray], pair: tuple[str, str], tolerance: float,
              length_tol: float) -> RecognitionPlan | None:
    """The recognition plan of ``outlines`` at ``tolerance`` when it tells the two parts of
    ``pair`` apart (no leaf holds both), else None."""
    try:
        plan = plan_recognition(outlines, tolerance=tolerance, length_tol=length_tol,
                                max_parts=len(outlines))
    except InputError:
        return None
    if any(set(pair) <= set(g.parts) for g in plan.groups):
        return None
    return plan


def suggest_chamfer(a: CataloguePart, b: CataloguePart, *, sensor_tolerance: float = 1e-4,
                    length_tol: float = DEFAULT_LENGTH_TOL,
                    others: Sequence[CataloguePart] = ()) -> Suggestion:
    """The smallest chamfer (module docstring) on a vertex of ``a`` or ``b`` after which the
    recognition planner at ``sensor_tolerance`` (m) tells them apart, also among ``others``
    (the rest of the catalogue) when given; ``InputError`` when no chamfer on the search does,
    or for a part with arcs."""
    if a.curved or b.curved:
        raise InputError('chamfers are suggested for polygons; the recognition planner takes '
                         'no arcs')
    if not math.isfinite(sensor_tolerance) or sensor_tolerance <= 0.0:
        raise InputError(f'the sensor tolerance must be a width > 0; got {sensor_tolerance!r}')
    pair = (a.name, b.name)
    base = {p.name: np.asarray(p.points, dtype=np.float64) for p in (*others, a, b)}
    candidates = [(p.name, k) for p in (a, b) for k in _hull_vertices(base[p.name])]
    tried = 0

    def attempt(name: str, vertex: int, leg: float):
        nonlocal tried
        tried += 1
        outlines = dict(base)
        outlines[name] = chamfered(base[name], vertex, leg)
        return separates(outlines, pair, sensor_tolerance, length_tol), outlines[name]

    leg = previous = sensor_tolerance
    largest = max(_max_leg(base[n], k) for n, k in candidates)
    while leg <= largest:
        working = [(n, k) for n, k in candidates if leg < _max_leg(base[n], k)
                   and attempt(n, k, leg)[0] is not None]
        if working:
            low = previous if previous < leg else None
            return _refined(working, low, leg, attempt, pair, base, lambda: tried)
        previous, leg = leg, leg * GROWTH
    raise InputError(f"no chamfer up to {MAX_LEG_FRACTION:g} of an edge at any vertex lets "
                     f"the sensor tell '{a.name}' and '{b.name}' apart at "
                     f'{sensor_tolerance * 1e3:g} mm')


def _refined(working, low: float | None, high: float, attempt, pair, base, tried
             ) -> Suggestion:
    """Bisect between ``low`` (fails; None: ``high`` is the smallest leg allowed) and
    ``high`` (works) for each working vertex; the smallest verified chamfer."""
    best = None
    for name, vertex in working:
        lo, hi = low, high
        plan, outline = attempt(name, vertex, hi)
        for _ in range(BISECTIONS if lo is not None else 0):
            mid = 0.5 * (lo + hi)
            found, changed = attempt(name, vertex, mid)
            if found is None:
                lo = mid
            else:
                hi, plan, outline = mid, found, changed
        key = (hi, plan.depth, len(plan.tree.nodes))
        if best is None or key < best[0]:
            best = (key, name, vertex, plan, outline)
    (leg, _, _), name, vertex, plan, outline = best
    corner = base[name][vertex]
    cut = float(np.hypot(*(outline[vertex + 1] - outline[vertex])))
    chamfer = Chamfer(name, vertex, (float(corner[0]), float(corner[1])), float(leg), cut)
    return Suggestion(pair, chamfer, outline, plan, tried())


MAX_SUGGESTED_PAIRS = 20
"""Most pairs one catalogue gets a suggestion for (each is a search of recognition plans)."""


def catalogue_pairs(result) -> list[tuple[str, str]]:
    """The pairs of a ``CatalogueCheck`` the sensor cannot tell apart: within every Theorem 4
    group and every group not separated at the tolerance, each part with the group's first."""
    pairs = []
    for group in [*result.twins, *(g for g, _ in result.unseparated)]:
        pairs += [(group[0], other) for other in group[1:]]
    return pairs


def suggest_for_catalogue(result, parts: Sequence[CataloguePart]
                          ) -> tuple[list[Suggestion], list[str]]:
    """(a verified ``Suggestion`` per indistinguishable pair of the check ``result`` of
    ``parts``, at most ``MAX_SUGGESTED_PAIRS``; a sentence for each pair without one)."""
    by_name = {p.name: p for p in parts}
    found, failed = [], []
    polygons = [p for p in parts if not p.curved]
    for a, b in catalogue_pairs(result)[:MAX_SUGGESTED_PAIRS]:
        others = [p for p in polygons if p.name not in (a, b)] if len(polygons) <= 50 else []
        try:
            found.append(suggest_chamfer(by_name[a], by_name[b],
                                         sensor_tolerance=result.settings.sensor_tolerance,
                                         length_tol=result.settings.length_tol,
                                         others=others))
        except InputError as exc:
            failed.append(f'{a} / {b}: {exc}')
    return found, failed
