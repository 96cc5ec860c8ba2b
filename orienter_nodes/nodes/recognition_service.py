"""The ``plan_recognition`` service: a thin wrapper around ``planning.recognition``.

Converts a ``PlanRecognition`` request into the core's (name, outline) pairs, plans with
``plan_recognition`` (rao.md 2.2: SUBOPTIMAL or OPT_GRASP) and returns the decision tree as a flat
array of ``RecognitionNode`` messages plus the indistinguishable groups with their reasons.
The conversions (``parts_from_msgs``, ``plan_from_msgs``, ``tree_to_msgs``, ``groups_to_msgs``)
are shared with the ``recognizer`` node, which plans with the same parameters.

Parameters (prefix ``recognition_``, config/planner.yaml) bound every request: parts, hull faces,
outline points, sensor tolerance, and the optimal planner's clique and memo sizes.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from orienter_interfaces.msg import IndistinguishableGroup, RecognitionNode
from orienter_interfaces.srv import PlanRecognition

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.common import (
    check_finite, fail, guarded, Param, polygon_to_array, ServiceHandler)
from orienter_nodes.planning.recognition import (
    plan_recognition, RecognitionPlan, RecognitionTree)
from orienter_nodes.planning.recognition.optimal import OPTIMAL_MAX_CLIQUE, OPTIMAL_MAX_STATES
from orienter_nodes.planning.recognition.validate import MAX_FACES, MAX_PARTS

PREFIX = 'recognition_'
#: Width resolution of float32 outlines, relative to the largest coordinate (see
#: ``outline_width_resolution``).
FLOAT32_WIDTH_RTOL = 8 * 2.0 ** -24
PARAMS = (
    Param(PREFIX + 'max_parts', MAX_PARTS,
          'Largest number of candidate parts accepted in one recognition request.', 1, 10_000),
    Param(PREFIX + 'max_faces', MAX_FACES,
          'Largest convex hull (edges) of one candidate part.', 3, 100_000),
    Param(PREFIX + 'max_outline_points', 10_000,
          'Largest number of outline points of one candidate part.', 3, 10_000_000),
    Param(PREFIX + 'max_sensor_tolerance', 0.01,
          'Largest sensor_tolerance (m) a request may ask for.', 0.0, 1.0),
    Param(PREFIX + 'symmetry_tolerance', 1e-5,
          'Angles (rad) within which two squeeze steps count as equal when a part\'s symmetry '
          'period is detected; outlines arrive as float32, so keep it above about 1e-6.',
          1e-12, 1e-2),
    Param(PREFIX + 'optimal_max_clique', OPTIMAL_MAX_CLIQUE,
          "Optimal planner size limit: largest set of stable orientations with equal widths "
          "(the planner is exponential in it); larger sets are refused with 'use suboptimal'.",
          1, 64),
    Param(PREFIX + 'optimal_max_states', OPTIMAL_MAX_STATES,
          'Optimal planner size limit: most candidate sets it may solve (memo size).',
          1, 10_000_000),
)


def register(node, params):
    """Create the service on ``node``; returns it."""
    handler = _RecognitionHandler(node, params)
    return node.create_service(PlanRecognition, 'plan_recognition', handler.handle)


def parts_from_msgs(parts: Sequence, params) -> list[tuple[str, object]]:
    """``PartShape[]`` -> [(name, (n, 2) array)], bounding the count before converting outlines."""
    limit = params[PREFIX + 'max_parts']
    if len(parts) > limit:
        raise InputError(f'{len(parts)} parts requested; the limit is max_parts={limit} '
                         f'(parameter {PREFIX}max_parts)')
    return [(p.name, polygon_to_array(p.outline, f"outline of part '{p.name}'",
                                      params[PREFIX + 'max_outline_points'],
                                      PREFIX + 'max_outline_points')) for p in parts]


def outline_width_resolution(outlines: Sequence[np.ndarray]) -> float:
    """Smallest width difference (m) float32 outlines can carry: widths closer are one width.

    ``geometry_msgs/Point32`` rounds every coordinate to float32 (relative error <= 2^-24); a
    width is a difference of two vertices' projections on the jaw normal, each the sum of two
    rounded coordinates times cosines, so it errs by at most 4 rounding errors of the largest
    coordinate; the factor 2 leaves the same margin again.
    """
    largest = max((float(np.max(np.abs(o))) for o in outlines if o.size and
                   np.all(np.isfinite(o))), default=0.0)
    return FLOAT32_WIDTH_RTOL * largest


def plan_from_msgs(parts: Sequence, sensor_tolerance: float, planner: str,
                   params) -> RecognitionPlan:
    """Validate a request's fields against the parameters and plan with the core (rao.md 2.2).

    Two allowances for outlines that travelled as float32 (``geometry_msgs/Point32``): symmetry
    periods and stable-orientation classes are read with ``recognition_symmetry_tolerance`` (an
    equilateral triangle must stay one, with period pi / 3), and the width tolerance is at least
    ``outline_width_resolution`` (an exact sensor, 0, cannot tell apart widths the float32
    outlines already blur, e.g. rao.md E8's equal d1).
    """
    tolerance = check_finite(sensor_tolerance, 'sensor_tolerance (m)', 0.0,
                             params[PREFIX + 'max_sensor_tolerance'])
    named = parts_from_msgs(parts, params)
    symmetry_tol = params[PREFIX + 'symmetry_tolerance']
    return plan_recognition(
        named, tolerance=max(tolerance, outline_width_resolution([o for _, o in named])),
        planner=planner or PlanRecognition.Request.PLANNER_SUBOPTIMAL,
        max_parts=params[PREFIX + 'max_parts'], max_faces=params[PREFIX + 'max_faces'],
        max_clique=params[PREFIX + 'optimal_max_clique'],
        max_states=params[PREFIX + 'optimal_max_states'],
        symmetry_tol=symmetry_tol, class_tol=symmetry_tol)


def tree_to_msgs(tree: RecognitionTree) -> list[RecognitionNode]:
    """The tree as a flat ``RecognitionNode[]`` (same indices as ``tree.nodes``)."""
    return [RecognitionNode(
        rotate_by=float(n.rotate_by), margin=float(n.margin),
        branch_lo=[float(x) for x in n.branch_lo], branch_hi=[float(x) for x in n.branch_hi],
        branch_child=[int(c) for c in n.branch_child], is_leaf=n.is_leaf,
        candidate_parts=[c.part for c in n.candidates],
        candidate_orientations=[float(c.orientation) for c in n.candidates],
        candidate_periods=[float(c.period) for c in n.candidates],
        reason=n.reason) for n in tree.nodes]


def groups_to_msgs(groups) -> list[IndistinguishableGroup]:
    """Core ``IndistinguishableGroup``s -> messages."""
    return [IndistinguishableGroup(parts=list(g.parts), reason=g.reason, exact=bool(g.exact))
            for g in groups]


def summary(plan: RecognitionPlan) -> str:
    """One line for a person: size of the set, depth and size of the tree, groups."""
    text = (f'{len(plan.names)} part(s), {plan.n_stable} stable orientations: {plan.planner} '
            f'plan of depth {plan.depth} ({len(plan.tree.nodes)} nodes, '
            f'{len(plan.tree.leaves())} leaves), sensor tolerance {plan.tolerance:.3g} m')
    if plan.groups:
        text += '; indistinguishable: ' + '; '.join(
            '{' + ', '.join(g.parts) + '}' for g in plan.groups)
    return text + f'; planned in {plan.seconds * 1000:.1f} ms'


class _RecognitionHandler(ServiceHandler):
    @guarded(fail)
    def handle(self, request, response):
        plan = plan_from_msgs(request.parts, request.sensor_tolerance, request.planner,
                              self.params)
        response.success = True
        response.nodes = tree_to_msgs(plan.tree)
        response.groups = groups_to_msgs(plan.groups)
        response.depth = plan.depth
        response.n_stable = plan.n_stable
        response.pseudo_twin_pairs = len(plan.pseudo_twins)
        response.planning_time = float(plan.seconds)
        response.message = summary(plan)
        self.get_logger().info(response.message)
        return response
