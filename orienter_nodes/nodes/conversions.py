"""Message conversions between orienter_interfaces / geometry_msgs and the core's plain types."""

from __future__ import annotations

from typing import Callable, Iterable, Sequence

from geometry_msgs.msg import Point32, Polygon, Pose2D
import numpy as np
from orienter_interfaces.action import Reconfigure
from orienter_interfaces.msg import (
    HexCell, IndistinguishableGroup, ModuleIntent, ModuleSensing, PartShape, RecognitionNode)
from orienter_interfaces.srv import PlanRecognition

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.common import check_coordinates, check_finite
from orienter_nodes.nodes.recognition_params import PREFIX
from orienter_nodes.planning.recognition import (
    plan_recognition, PlanningBudget, RecognitionPlan, RecognitionTree)
from orienter_nodes.swarm.controller import Move

# --- outlines and parts ---


def polygon_coordinates(polygon, what: str = 'outline', max_points: int | None = None,
                        param: str = 'max_outline_points') -> tuple[list[float], list[float]]:
    """The x and y coordinates of a ``geometry_msgs/Polygon`` as lists, bounding its size first
    (``max_points``, the value of the node parameter named ``param``)."""
    points = polygon.points
    n = len(points)
    if max_points is not None and n > max_points:
        raise InputError(f'the {what} has {n} points; at most {max_points} are accepted '
                         f'(parameter {param})')
    return [p.x for p in points], [p.y for p in points]


def polygon_to_array(polygon, what: str = 'outline', max_points: int | None = None,
                     param: str = 'max_outline_points') -> np.ndarray:
    """Convert a ``geometry_msgs/Polygon`` to an (n, 2) float64 array, bounding its size first."""
    return np.array(polygon_coordinates(polygon, what, max_points, param),
                    dtype=np.float64).T.copy()


def polygon_msg(points) -> Polygon:
    """``geometry_msgs/Polygon`` from an (n, 2) array of metres."""
    return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])


def part_msg(name: str, points) -> PartShape:
    """``orienter_interfaces/PartShape`` from a name and an outline (metres, part frame)."""
    return PartShape(name=name, outline=polygon_msg(points))


# --- poses ---


def poses_from_msgs(poses, max_poses: int, param: str) -> np.ndarray:
    """(k, 3) array of (x, y, theta) from ``geometry_msgs/Pose2D[]``, finite and at most
    ``max_poses`` (the value of the node parameter named ``param``)."""
    if len(poses) > max_poses:
        raise InputError(f'{len(poses)} poses given; at most {max_poses} are accepted '
                         f'(parameter {param})')
    arr = np.array([(p.x, p.y, p.theta) for p in poses], dtype=float).reshape(-1, 3)
    bad = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))
    if len(bad):
        raise InputError(f'poses[{int(bad[0])}] must have a finite x, y (m) and theta (rad)')
    return arr


def pose_msgs(poses: np.ndarray) -> list[Pose2D]:
    """``geometry_msgs/Pose2D[]`` from rows (x, y, theta)."""
    return [Pose2D(x=float(x), y=float(y), theta=float(t)) for x, y, t in poses]


# --- recognition plans ---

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


def recognition_arguments(parts: Sequence, sensor_tolerance: float, planner: str, params,
                          cancelled: Callable[[], bool] | None = None) -> dict:
    """The keyword arguments of ``plan_recognition`` for a request, its fields validated
    against the ``recognition_*`` parameter values ``params`` (and the part limits,
    ``common.PART_LIMITS``), with a ``PlanningBudget`` of ``recognition_budget`` seconds from
    now that also stops when ``cancelled()`` turns true.

    Two allowances for outlines that travelled as float32 (``geometry_msgs/Point32``): symmetry
    periods and stable-orientation classes are read with ``recognition_symmetry_tolerance`` (an
    equilateral triangle must stay one, with period pi / 3), and the width tolerance is at least
    ``outline_width_resolution`` (an exact sensor, 0, cannot tell apart widths the float32
    outlines already blur, e.g. the equal widths d1 of the triangle and the house of Rao 1993,
    Fig. 2.7).
    """
    tolerance = check_finite(sensor_tolerance, 'sensor_tolerance (m)', 0.0,
                             params[PREFIX + 'max_sensor_tolerance'])
    named = parts_from_msgs(parts, params)
    for name, outline in named:
        check_coordinates(outline, f"outline of part '{name}'", params['max_coordinate'])
    symmetry_tol = params[PREFIX + 'symmetry_tolerance']
    return dict(
        parts=named, tolerance=max(tolerance, outline_width_resolution([o for _, o in named])),
        planner=planner or PlanRecognition.Request.PLANNER_SUBOPTIMAL,
        max_parts=params[PREFIX + 'max_parts'], max_faces=params[PREFIX + 'max_faces'],
        max_total_faces=params[PREFIX + 'max_total_faces'],
        max_clique=params[PREFIX + 'optimal_max_clique'],
        max_states=params[PREFIX + 'optimal_max_states'],
        symmetry_tol=symmetry_tol, class_tol=symmetry_tol,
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


# --- hex swarm ---


def cells_from_msg(cells) -> list[tuple[int, int]]:
    """``HexCell[]`` -> list of (x, y)."""
    return [(int(c.x), int(c.y)) for c in cells]


def cells_to_msg(cells: Iterable[tuple[int, int]]) -> list:
    """(x, y) pairs -> ``HexCell[]``."""
    return [HexCell(x=int(x), y=int(y)) for x, y in cells]


def move_from_intent(msg) -> Move | None:
    """``ModuleIntent`` -> the core's ``Move``, or None when the module stays."""
    if not msg.move:
        return None
    return Move(msg.module_id, msg.direction, (msg.pivot.x, msg.pivot.y))


def intent_to_msg(run: int, round_number: int, module_id: int, move: Move | None = None,
                  done: bool = False):
    """A ``ModuleIntent``: stay, or ``move`` (its direction and pivot); ``done`` as given."""
    msg = ModuleIntent(run=run, round=round_number, module_id=module_id, move=move is not None,
                       done=done)
    if move is not None:
        msg.direction = move.direction
        msg.pivot = HexCell(x=int(move.pivot[0]), y=int(move.pivot[1]))
    return msg


def sensing_msg(run_id: int, round_number: int, cell: tuple[int, int], contacts: int):
    """A ``ModuleSensing``: the module's cell and its six contact sensors for a round."""
    return ModuleSensing(run=run_id, round=round_number, cell=HexCell(x=cell[0], y=cell[1]),
                         contacts=contacts)


def check_response(response, prepared, heuristic: str):
    """Fill a ``CheckAdmissible`` response from a checked goal (``swarm.placed_goal``)."""
    result = prepared.admissibility
    response.success = True
    response.admissible = result.admissible
    if result.admissible:
        response.substrate_path = cells_to_msg(prepared.substrate_path_user())
        response.message = (f'admissible: substrate path of {len(result.path)} cells '
                            f'(heuristic {heuristic}); {prepared.orientation_message()}')
    else:
        response.message = prepared.refusal_message()
        response.refusal_case = result.refusal.case
        x, y = prepared.refusal_cell_user()
        response.refusal_cell = HexCell(x=x, y=y)
        response.has_refusal_cell = True
    return response


def reconfigure_result(run_id: int, run, success: bool, message: str, unresponsive=()):
    """The ``Reconfigure`` result of a finished ``swarm.run.ReconfigurationRun``, caller's frame."""
    world = run.world
    return Reconfigure.Result(
        success=success, message=message, rounds=world.round, moves=world.moves,
        violations=world.violations, stalls=int(world.stalled),
        final_cells=cells_to_msg(run.final_cells()), unresponsive_modules=list(unresponsive),
        accepted_moves=[intent_to_msg(run_id, r, move.module_id, move)
                        for r, move in run.move_log()])

