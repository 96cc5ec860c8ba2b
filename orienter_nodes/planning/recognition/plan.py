"""Top-level entry: ``plan_recognition`` (Rao 1993, Sec. 2.2) and the plan it returns."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Mapping, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import ANGLE_TOL, check_length_tol
from orienter_nodes.planning.recognition.budget import BudgetExceeded, PlanningBudget, UNLIMITED
from orienter_nodes.planning.recognition.builder import TreeBuilder
from orienter_nodes.planning.recognition.optimal import (
    OPTIMAL_MAX_CLIQUE, OPTIMAL_MAX_STATES, OptimalPlanner)
from orienter_nodes.planning.recognition.sensor import SensorFunction
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph
from orienter_nodes.planning.recognition.suboptimal import suboptimal_policy
from orienter_nodes.planning.recognition.tree import RecognitionTree
from orienter_nodes.planning.recognition.twins import (
    CONSTANT_REASON, IndistinguishableGroup, PseudoTwinPair, leaf_reason, pseudo_twin_pairs,
    true_twin_groups)
from orienter_nodes.planning.recognition.validate import (
    MAX_FACES, MAX_PARTS, MAX_TOTAL_FACES, PLANNERS, PartsArg, check_positive, validate_request)


@dataclass
class RecognitionPlan:
    """A recognition plan and what it found about the part set."""

    names: list[str]
    tree: RecognitionTree
    groups: list[IndistinguishableGroup]
    pseudo_twins: list[PseudoTwinPair]
    graph: StableDiameterGraph
    planner: str
    tolerance: float
    seconds: float

    @property
    def depth(self) -> int:
        """Longest grasp sequence (the grasp length max_i X_i of Sec. 2.2.2)."""
        return self.tree.depth()

    @property
    def n_stable(self) -> int:
        """Stable orientations in [0, pi) over all parts (the dissertation's n)."""
        return sum(s.n_stable for s in self.graph.sensors)

    @property
    def n_vertices(self) -> int:
        """Vertices of the graph (stable orientations modulo each part's period)."""
        return self.graph.n_vertices

    @property
    def largest_clique(self) -> int:
        """q: the largest set of stable orientations one first reading leaves."""
        return max(len(c) for c in self.graph.components)


def _groups_from_leaves(tree: RecognitionTree, exact: list[IndistinguishableGroup]
                        ) -> list[IndistinguishableGroup]:
    out: list[IndistinguishableGroup] = list(exact)
    covered = [set(g.parts) for g in exact]
    seen: set[tuple[str, ...]] = set()
    for i in tree.leaves():
        node = tree.nodes[i]
        parts = tuple(sorted(node.parts))
        if len(parts) < 2 or parts in seen or any(set(parts) <= c for c in covered):
            continue
        seen.add(parts)
        exact_group = node.reason == CONSTANT_REASON
        out.append(IndistinguishableGroup(parts, node.reason, exact=exact_group))
    return out


def plan_from_sensors(names: Sequence[str], sensors: Sequence[SensorFunction], *,
                      tolerance: float = 0.0, planner: str = 'suboptimal',
                      max_clique: int = OPTIMAL_MAX_CLIQUE,
                      max_states: int = OPTIMAL_MAX_STATES,
                      twins: Sequence[IndistinguishableGroup] = (),
                      report_pseudo_twins: bool = True,
                      budget: PlanningBudget = UNLIMITED) -> RecognitionPlan:
    """Plan from sensor functions (e.g. step functions known only by their steps, as those of
    Rao 1993, Sec. 2.2.6, Fig. 2.11), within ``budget`` (``BudgetExceeded`` or
    ``PlanningCancelled`` when it runs out)."""
    if planner not in PLANNERS:
        raise InputError(f'unknown planner {planner!r}; choose one of {", ".join(PLANNERS)}')
    if not math.isfinite(tolerance) or tolerance < 0:
        raise InputError(f'the sensor tolerance must be a finite width >= 0, got {tolerance!r}')
    check_positive(max_clique=max_clique, max_states=max_states)
    names = list(names)
    if not names or len(names) != len(sensors):
        raise InputError(f'need one name per sensor function and at least one part; got '
                         f'{len(names)} names for {len(sensors)} sensor functions')
    if len(set(names)) != len(names):
        raise InputError('duplicate part names; every part needs its own name')
    start = time.perf_counter()
    graph = StableDiameterGraph(sensors, tolerance, budget)
    try:
        if planner == 'optimal':
            policy = OptimalPlanner(graph, max_clique, max_states).policy
        else:
            policy = suboptimal_policy(graph)
        tree = TreeBuilder(graph, names, policy, leaf_reason(graph, names, list(twins))).build()
        groups = _groups_from_leaves(tree, list(twins))
        pairs = pseudo_twin_pairs(graph, names) if report_pseudo_twins else []
    except BudgetExceeded as exc:
        raise BudgetExceeded(
            f'{exc}: {len(names)} parts with {graph.n_vertices} stable orientations (modulo '
            f'symmetry), {max(len(c) for c in graph.components)} of them with widths within '
            f'the sensor tolerance of one another; give fewer or more distinct parts, a finer '
            'sensor tolerance, or a larger budget') from None
    finally:
        graph.budget = UNLIMITED                      # the plan's graph outlives its budget
    return RecognitionPlan(list(names), tree, groups, pairs, graph, planner, float(tolerance),
                           time.perf_counter() - start)


def plan_recognition(parts: PartsArg | Mapping[str, object], *, tolerance: float = 0.0,
                     planner: str = 'suboptimal', max_parts: int = MAX_PARTS,
                     max_faces: int = MAX_FACES, max_clique: int = OPTIMAL_MAX_CLIQUE,
                     max_states: int = OPTIMAL_MAX_STATES,
                     report_pseudo_twins: bool = True, symmetry_tol: float = ANGLE_TOL,
                     class_tol: float = 0.0, length_tol: float = 0.0,
                     max_total_faces: int = MAX_TOTAL_FACES, min_width: float = 0.0,
                     budget: PlanningBudget = UNLIMITED) -> RecognitionPlan:
    """Plan how to recognise a part of a known set by its jaw widths (Rao 1993, Sec. 2.2).

    ``parts`` maps names to outlines (points in the part frame, any order; the hull is used), or is
    a list of (name, outline) pairs.  ``tolerance`` is the sensor resolution eps of Sec. 2.2.3:
    widths closer than eps count as one reading, and the plan is guaranteed for reading errors
    below eps / 2.  ``planner`` is 'suboptimal' (O(n^2 log n)) or 'optimal' (OPT_GRASP, bounded by
    ``max_clique`` and ``max_states``).  Raises InputError for a request it cannot plan.

    Each tree node says how far to *rotate the gripper* (counter-clockwise, relative to the previous
    grasp) before squeezing; with the part at relative orientation phi that squeeze leaves it at
    Gamma(phi - rotate_by), i.e. the dissertation's grasp angle is alpha = -rotate_by (``sensor``).
    Leaves give the orientation relative to the gripper at the last grasp, modulo the part's
    period.

    ``length_tol`` (m) is for outlines known only to some precision (CAD rounding, float32
    ``geometry_msgs/Point32``; docs/conventions.md, 'Tolerances'): each squeeze function merges
    what is equal within it and is exactly periodic, so symmetric copies of a stable orientation
    are one class and a part sent at any pose gets the same plan; true twins are compared within
    it, and widths closer than twice it (two contacts, each known to it) are one reading.
    ``symmetry_tol`` (rad) adds slack to the period detection (``SqueezeFunction``) and
    ``class_tol`` (rad) snaps stable orientations that close to one class
    (``SensorFunction.from_squeeze``), for callers without a length tolerance.

    Bounded work: ``max_total_faces`` bounds the hull edges of all parts together (the planner's
    work grows with it, ``bench/results/recognition.md``), and ``budget`` (a deadline and a
    cancel hook, checked as the planner works) stops it with ``BudgetExceeded`` or
    ``PlanningCancelled``.  ``min_width`` (m) refuses parts thinner than parallel jaws can hold
    (``convex_hull``).
    """
    from orienter_nodes.planning.squeeze import SqueezeFunction

    check_positive(max_parts=max_parts, max_faces=max_faces, max_total_faces=max_total_faces)
    names, outlines = validate_request(parts, tolerance, planner, max_parts, max_faces,
                                       max_total_faces, min_width)
    length_tol = check_length_tol(length_tol)
    start = time.perf_counter()
    sensors = []
    try:
        for h in outlines:
            budget.check()
            sensors.append(SensorFunction.from_squeeze(
                SqueezeFunction(h, symmetry_tol=symmetry_tol, length_tol=length_tol), class_tol))
        twins = true_twin_groups(names, outlines, length_tol, budget)
    except BudgetExceeded as exc:
        raise BudgetExceeded(f'{exc}: {len(names)} parts with {sum(len(h) for h in outlines)} '
                             'hull faces in all; give fewer parts or a larger budget') from None
    plan = plan_from_sensors(names, sensors, tolerance=max(float(tolerance), 2.0 * length_tol),
                             planner=planner, max_clique=max_clique, max_states=max_states,
                             twins=twins, report_pseudo_twins=report_pseudo_twins,
                             budget=budget)
    plan.seconds = time.perf_counter() - start
    return plan
