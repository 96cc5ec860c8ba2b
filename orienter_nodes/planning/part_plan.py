"""One entry point for the orientation service: squeeze or push-grasp plans of polygons and
GP-parts (outlines with arcs).

* a squeeze plan of a polygon (no bulges) is Algorithm A on its hull (``fast_plan.plan_outline``,
  the compiled kernel), exactly as before;
* a squeeze plan of a GP-part is Algorithm A' on its step-ramp squeeze function (Rao 1993,
  Secs. 3.2-3.3, ``step_ramp.squeeze_function``, ``algorithm_a_prime.plan_step_ramp``);
* a push-grasp plan of either is Algorithm A' on Gamma o p (Rao 1993, Sec. 3.4,
  ``push_grasp.plan_push_grasp``), with the centre of mass of the uniform part bounded by the
  outline.  Its period is 2 pi unless the part is symmetric, convex and homogeneous.

A part of constant width (a disc, a Reuleaux polygon) is always oriented: the plan is empty with
period 0 (Rao 1993, Sec. 3.2, footnote).  Every refusal is an ``InputError`` with a reason.
"""

from __future__ import annotations

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.tolerances import ANGLE_TOL, covering_length_tol
from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp
from orienter_nodes.planning.fast_plan import plan_outline
from orienter_nodes.planning.orient import OrientationPlan
from orienter_nodes.planning.push_grasp import plan_push_grasp
from orienter_nodes.planning.step_ramp import squeeze_function

SQUEEZE = 'squeeze'
PUSH_GRASP = 'push_grasp'
ACTIONS = (SQUEEZE, PUSH_GRASP)


def plan_part(xs, ys, bulges=(), *, action: str = SQUEEZE, angle_tolerance: float = 0.0,
              symmetry_tol: float = ANGLE_TOL, length_tol: float = 0.0,
              coordinate_rtol: float = 0.0, max_points: int = 100_000,
              max_vertices: int = 1024, min_width: float = 0.0
              ) -> tuple[OrientationPlan, int]:
    """(the shortest plan of ``action``, the number of hull features) for the outline
    (xs[i], ys[i]) with per-vertex ``bulges`` (DXF convention; empty = a polygon).

    The tolerances and bounds are those of ``fast_plan.plan_outline``; ``max_vertices`` bounds
    the hull's features (vertices and arcs).  A polygon squeeze goes through ``plan_outline``
    unchanged (any point set); every other case needs a simple closed outline
    (``GPPart.from_bulges``).
    """
    if action not in ACTIONS:
        raise InputError(f"unknown action '{action}'; supported: "
                         + ', '.join(repr(a) for a in ACTIONS))
    curved = len(bulges) > 0 and any(b != 0.0 for b in bulges)
    if action == SQUEEZE and not curved:
        return plan_outline(xs, ys, angle_tolerance=angle_tolerance, symmetry_tol=symmetry_tol,
                            length_tol=length_tol, coordinate_rtol=coordinate_rtol,
                            max_points=max_points, max_vertices=max_vertices,
                            min_width=min_width)
    if len(xs) != len(ys):
        raise InputError(f'the outline has {len(xs)} x but {len(ys)} y coordinates')
    if len(xs) > max_points:
        raise InputError(f'the outline has {len(xs)} points; at most {max_points} are allowed')
    points = np.array((xs, ys), dtype=np.float64).T.reshape(-1, 2)
    part = GPPart.from_bulges(points, bulges if curved else None, max_features=max_points)
    features = len(gp_convex_hull(part).starts)
    if features > max_vertices:
        raise InputError(f'the convex hull has {features} vertices and arcs; at most '
                         f'{max_vertices} are accepted')
    if coordinate_rtol > 0.0:
        length_tol = covering_length_tol(length_tol, float(np.abs(points).max()),
                                         coordinate_rtol)
    if action == PUSH_GRASP:
        plan = plan_push_grasp(part, angle_tolerance=angle_tolerance, length_tol=length_tol,
                               symmetry_tol=symmetry_tol)
    else:
        fn, diameter = squeeze_function(part, length_tol, symmetry_tol)
        plan = plan_step_ramp(fn, diameter=diameter, angle_tolerance=angle_tolerance)
    _check_width(part, length_tol, min_width)
    return plan, features


def _check_width(part: GPPart, length_tol: float, min_width: float) -> None:
    """InputError when the part is thinner than ``min_width`` (m) at its thinnest: the smallest
    value of d, reached at a stable orientation (a step's value) or anywhere on a ramp."""
    if min_width <= 0.0:
        return
    fn, diameter = squeeze_function(part, length_tol)
    at = fn.values[~fn.ramp] if fn.has_steps else np.zeros(1)
    thinnest = float(np.min(diameter(np.mod(at, math.pi))))
    if thinnest < min_width:
        raise InputError(f'the part is only {thinnest:.4g} m thick at its thinnest; plans are '
                         f'made for parts at least {min_width:g} m thick (parameter '
                         'min_part_width)')
