"""Recognition requests and plans: ``PartShape[]`` in, ``RecognitionNode[]`` and groups out."""

from __future__ import annotations

import math
from typing import Callable, Sequence

import numpy as np
from orienter_interfaces.msg import IndistinguishableGroup, RecognitionNode
from orienter_interfaces.srv import PlanRecognition

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.tolerances import covering_length_tol, FLOAT32_RTOL
from orienter_nodes.nodes.common import check_finite, check_part_outline
from orienter_nodes.nodes.conversions.shapes import polygon_to_array, refuse_arcs
from orienter_nodes.nodes.recognition_params import PREFIX
from orienter_nodes.planning.recognition import (
    plan_recognition, PlanningBudget, RecognitionPlan, RecognitionTree)


FLOAT32_WIDTH_RTOL = 8 * 2.0 ** -24
"""Width resolution of float32 outlines, relative to the largest coordinate (see
``outline_width_resolution``)."""


def parts_from_msgs(parts: Sequence, params) -> list[tuple[str, object]]:
    """``PartShape[]`` -> [(name, (n, 2) array)], bounding the count before converting outlines
    (``params``: the ``recognition_*`` parameter values)."""
    limit = params[PREFIX + 'max_parts']
    if len(parts) > limit:
        raise InputError(f'{len(parts)} parts requested; the limit is max_parts={limit} '
                         f'(parameter {PREFIX}max_parts)')
    for p in parts:
        refuse_arcs(p, 'recognition')
    return [(p.name, polygon_to_array(p.outline, f"outline of part '{p.name}'",
                                      params[PREFIX + 'max_outline_points'],
                                      PREFIX + 'max_outline_points')) for p in parts]


def largest_coordinate(outlines: Sequence[np.ndarray]) -> float:
    """The largest |x| or |y| (m) of the finite outlines (0 for none): what float32 rounding
    errs in proportion to."""
    return max((float(np.max(np.abs(o))) for o in outlines if o.size and
                np.all(np.isfinite(o))), default=0.0)


def outline_width_resolution(outlines: Sequence[np.ndarray]) -> float:
    """Smallest width difference (m) float32 outlines can carry: widths closer are one width.

    ``geometry_msgs/Point32`` rounds every coordinate to float32 (relative error <= 2^-24); a
    width is a difference of two vertices' projections on the jaw normal, each the sum of two
    rounded coordinates times cosines, so it errs by at most 4 rounding errors of the largest
    coordinate; the factor 2 leaves the same margin again.
    """
    return FLOAT32_WIDTH_RTOL * largest_coordinate(outlines)


def recognition_arguments(parts: Sequence, sensor_tolerance: float, planner: str, params,
                          cancelled: Callable[[], bool] | None = None) -> dict:
    """The keyword arguments of ``plan_recognition`` for a request, its fields validated
    against the ``recognition_*`` parameter values ``params`` (and the part limits,
    ``common.PART_LIMITS``), with a ``PlanningBudget`` of ``recognition_budget`` seconds from
    now that also stops when ``cancelled()`` turns true.

    The outlines are planned within the ``length_tolerance`` (m), raised to cover the float32
    rounding of the request's largest coordinate (``geometry_msgs/Point32``;
    ``tolerances.covering_length_tol``), as ``plan_orientation`` plans them: stable orientations,
    pseudo-twins and the true twins of Theorem 4 are read from squeeze functions that merge what
    is equal within it, so a symmetric part sent at an angle gains no spurious stable
    orientation or twin (docs/conventions.md, 'Tolerances').  Two more allowances for float32
    outlines: stable-orientation classes are snapped with ``recognition_symmetry_tolerance``
    (an equilateral triangle must stay one, with period pi / 3), and the width tolerance is at
    least ``outline_width_resolution`` (an exact sensor, 0, cannot tell apart widths the float32
    outlines already blur, e.g. the equal widths d1 of the triangle and the house of Rao 1993,
    Fig. 2.7).
    """
    tolerance = check_finite(sensor_tolerance, 'sensor_tolerance (m)', 0.0,
                             params[PREFIX + 'max_sensor_tolerance'])
    named = parts_from_msgs(parts, params)
    for name, outline in named:
        check_part_outline(outline, f"outline of part '{name}'", params)
    symmetry_tol = params[PREFIX + 'symmetry_tolerance']
    outlines = [o for _, o in named]
    return dict(
        parts=named, tolerance=max(tolerance, outline_width_resolution(outlines)),
        planner=planner or PlanRecognition.Request.PLANNER_SUBOPTIMAL,
        max_parts=params[PREFIX + 'max_parts'], max_faces=params[PREFIX + 'max_faces'],
        max_total_faces=params[PREFIX + 'max_total_faces'],
        max_clique=params[PREFIX + 'optimal_max_clique'],
        max_states=params[PREFIX + 'optimal_max_states'],
        symmetry_tol=symmetry_tol, class_tol=symmetry_tol,
        length_tol=covering_length_tol(params['length_tolerance'], largest_coordinate(outlines),
                                       FLOAT32_RTOL),
        min_width=params['min_part_width'],
        budget=PlanningBudget(params[PREFIX + 'budget'], cancelled, PREFIX + 'budget'))


def recognition_plan_from_msgs(parts: Sequence, sensor_tolerance: float, planner: str,
                               params, cancelled: Callable[[], bool] | None = None
                               ) -> RecognitionPlan:
    """Validate a request's fields (``recognition_arguments``) and plan with the core, in this
    thread (Rao 1993, Sec. 2.2); ``cancelled()`` true stops the planning (an ``InputError``)."""
    return plan_recognition(**recognition_arguments(parts, sensor_tolerance, planner, params,
                                                    cancelled))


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


def recognition_plan_summary(plan: RecognitionPlan) -> str:
    """One line for a person (a response's ``message``, the log): size of the set, depth and
    size of the tree, groups."""
    text = (f'{len(plan.names)} part(s), {plan.n_stable} stable orientations: {plan.planner} '
            f'plan of depth {plan.depth} ({len(plan.tree.nodes)} nodes, '
            f'{len(plan.tree.leaves())} leaves), sensor tolerance {plan.tolerance:.3g} m')
    if plan.groups:
        text += '; indistinguishable: ' + '; '.join(
            '{' + ', '.join(g.parts) + '}' for g in plan.groups)
    return text + f'; planned in {plan.seconds * 1000:.1f} ms'


def fill_recognition_result(result, ident, reason: str, final_pose, gripper_angle: float):
    """Fill a ``RecognizePart`` result from the core's ``Identification`` (``reason``: the
    leaf's, ``gripper_angle``: rad, world, of the last grasp) with a sentence for a person."""
    result.success = True
    result.identified = ident.identified
    result.part = ident.part or ''
    result.candidate_parts = [c.part for c in ident.candidates]
    result.candidate_orientations = [float(c.orientation) for c in ident.candidates]
    result.candidate_periods = [float(c.period) for c in ident.candidates]
    result.reason = reason
    result.grasps = ident.grasps
    result.final_pose = final_pose
    if ident.orientation is not None:
        c = ident.candidates[0]
        result.orientation_known = True
        result.orientation = float(c.orientation)
        result.period = float(c.period)
        result.world_orientation = float(wrap(gripper_angle + c.orientation, c.period))
    if ident.identified:
        what = f"identified '{ident.part}'"
        if result.orientation_known:
            what += (f' at {math.degrees(result.orientation):.2f} deg to the gripper '
                     f'(mod {math.degrees(result.period):.1f} deg)')
        else:
            what += f' (orientation one of {len(ident.candidates)})'
    else:
        what = 'indistinguishable: ' + ', '.join(ident.parts) + (f' ({reason})' if reason
                                                                 else '')
    result.message = what
    return result
