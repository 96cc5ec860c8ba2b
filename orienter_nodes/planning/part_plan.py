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
from orienter_nodes.planning.fast_plan import plan_outline, reference_squeeze
from orienter_nodes.planning.friction import (BOUNDS_NOT_COMPUTED, friction_angle,
                                              FrictionPlan, GUARANTEED, MODELS, NON_DETERMINISTIC,
                                              plan_with_friction)
from orienter_nodes.planning.orient import OrientationPlan
from orienter_nodes.planning.push_grasp import plan_push_grasp
from orienter_nodes.planning.step_ramp import squeeze_function, StepRampFunction
from orienter_nodes.planning.wedging import periodic_orientations, wedging_orientations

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
    part, features, length_tol = _checked_part(xs, ys, bulges if curved else None,
                                               length_tol=length_tol,
                                               coordinate_rtol=coordinate_rtol,
                                               max_points=max_points, max_vertices=max_vertices)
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


def plan_part_with_friction(xs, ys, bulges=(), *, friction: float = 0.0,
                            friction_model: str = NON_DETERMINISTIC, action: str = SQUEEZE,
                            angle_tolerance: float = 0.0, symmetry_tol: float = ANGLE_TOL,
                            length_tol: float = 0.0, coordinate_rtol: float = 0.0,
                            max_points: int = 100_000, max_vertices: int = 1024,
                            min_width: float = 0.0) -> tuple[FrictionPlan, int]:
    """(the plan under jaw friction ``friction`` and ``friction_model`` with the case it falls
    in, the number of hull features) for the outline of ``plan_part`` (Rao 1993, Sec. 3.5).

    At friction 0 the plan is exactly ``plan_part``'s, its case ``GUARANTEED`` and its bounds
    not computed (``BOUNDS_NOT_COMPUTED``: today's path, at today's cost).  Otherwise the
    squeeze function of the part (any point set for a polygon, as ``plan_part`` reads it) is
    planned by ``friction.plan_with_friction``; above c_2 that raises ``NoGuaranteedPlan``.
    A polygon wedges where its contact chord lies in the friction cones
    (``wedging.wedging_orientations``: the orientations of Rao 1993, Sec. 3.5.1 and those the
    text's rule misses); a curved part within alpha of the ends of Gamma's steps and ramps.
    Push-grasp plans under friction are refused: Sec. 3.5 models the squeeze only, and a push
    slides the part along the pushing jaw, which friction changes in a way the model does not
    cover.
    """
    if friction_model not in MODELS:
        raise InputError(f"unknown friction model {friction_model!r}; use one of "
                         + ', '.join(repr(m) for m in MODELS))
    alpha = friction_angle(friction)
    kwargs = dict(angle_tolerance=angle_tolerance, symmetry_tol=symmetry_tol,
                  length_tol=length_tol, coordinate_rtol=coordinate_rtol,
                  max_points=max_points, max_vertices=max_vertices, min_width=min_width)
    if alpha == 0.0:
        plan, features = plan_part(xs, ys, bulges, action=action, **kwargs)
        return (FrictionPlan(plan, GUARANTEED, friction_model, 0.0, BOUNDS_NOT_COMPUTED,
                             'frictionless plan'), features)
    if action not in ACTIONS:
        raise InputError(f"unknown action '{action}'; supported: "
                         + ', '.join(repr(a) for a in ACTIONS))
    if action == PUSH_GRASP:
        raise InputError(f'push-grasp plans are made for frictionless jaws only, not for '
                         f'friction coefficient {float(friction):g}: the friction model (Rao '
                         f'1993, Sec. 3.5) covers the squeeze; ask for a squeeze plan')
    fn, diameter, features, hull = _friction_squeeze(xs, ys, bulges, **kwargs)
    zones = None if hull is None else periodic_orientations(wedging_orientations(hull, alpha),
                                                            fn.period)
    return (plan_with_friction(fn, friction, model=friction_model, diameter=diameter,
                               angle_tolerance=angle_tolerance, zones=zones), features)


def _friction_squeeze(xs, ys, bulges, *, angle_tolerance, symmetry_tol, length_tol,
                      coordinate_rtol, max_points, max_vertices, min_width):
    """(Gamma as a step-ramp function, d, hull features, the hull of a polygon or None) of
    the outline, checked as ``plan_part`` checks it."""
    curved = len(bulges) > 0 and any(b != 0.0 for b in bulges)
    if not curved:
        if len(xs) != len(ys):
            raise InputError(f'the outline has {len(xs)} x but {len(ys)} y coordinates')
        try:
            points = np.array((xs, ys), dtype=np.float64).T
        except (TypeError, ValueError):
            points = list(zip(xs, ys))                  # not numbers: convex_hull words it
        squeeze, vertices = reference_squeeze(
            points, symmetry_tol=symmetry_tol, length_tol=length_tol,
            coordinate_rtol=coordinate_rtol, max_points=max_points,
            max_vertices=max_vertices, min_width=min_width)
        return StepRampFunction.from_squeeze(squeeze), squeeze.diameter, vertices, squeeze.hull
    part, features, length_tol = _checked_part(xs, ys, bulges, length_tol=length_tol,
                                               coordinate_rtol=coordinate_rtol,
                                               max_points=max_points, max_vertices=max_vertices)
    fn, diameter = squeeze_function(part, length_tol, symmetry_tol)
    _check_width(part, length_tol, min_width)
    return fn, diameter, features, None


def _checked_part(xs, ys, bulges, *, length_tol, coordinate_rtol, max_points, max_vertices
                  ) -> tuple[GPPart, int, float]:
    """(the part of a simple closed outline, its hull features, the length tolerance raised to
    cover the coordinates' rounding); ``bulges`` None for a polygon."""
    if len(xs) != len(ys):
        raise InputError(f'the outline has {len(xs)} x but {len(ys)} y coordinates')
    if len(xs) > max_points:
        raise InputError(f'the outline has {len(xs)} points; at most {max_points} are allowed')
    points = np.array((xs, ys), dtype=np.float64).T.reshape(-1, 2)
    part = GPPart.from_bulges(points, bulges, max_features=max_points)
    features = len(gp_convex_hull(part).starts)
    if features > max_vertices:
        raise InputError(f'the convex hull has {features} vertices and arcs; at most '
                         f'{max_vertices} are accepted')
    if coordinate_rtol > 0.0:
        length_tol = covering_length_tol(length_tol, float(np.abs(points).max()),
                                         coordinate_rtol)
    return part, features, length_tol
