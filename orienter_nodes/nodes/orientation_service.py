"""The ``plan_orientation`` service: a thin wrapper around ``planning.part_plan.plan_part``.

A polygon's squeeze plan is ``planning.orient.plan_orientation`` on the outline's hull, answered
by the compiled kernel for outlines of up to ``KERNEL_MAX_POINTS`` (1024) points (by the
reference pipeline otherwise, and for every request it must refuse with a reason); outlines with
arcs (``PartShape.bulges``) and push-grasp plans go through Algorithm A' (Rao 1993, Secs.
3.2-3.4).  A part of constant width is answered with an empty plan: it is always oriented.

The outline arrives as float32 (``geometry_msgs/Point32``) and is planned within the
``length_tolerance`` (m, one of the planner's part limits, ``common.PART_LIMITS``), raised
where needed to cover that rounding (docs/conventions.md, 'Tolerances'), so a part gets the same
plan at any pose.  Parts thinner than ``min_part_width`` and points beyond ``max_coordinate``
(the other part limits) are refused.  Plans are kept for parts asked for again
(``plan_cache``, bounded by ``plan_cache_size`` entries and ``plan_cache_bytes``), keyed also
by the friction coefficient and model.

Jaw friction (``friction_coefficient`` mu, ``friction_model``; Rao 1993, Sec. 3.5) goes to
``planning.part_plan.plan_part_with_friction``; mu = 0 is the frictionless plan, exactly as
without these fields.  The response names the case (guaranteed, deterministic model only, or
no guaranteed plan: refused above c2) with atan mu and Theorem 19's c1 and c2, and its message
says what to expect of the plan.
"""

from __future__ import annotations

from array import array
import math

import numpy as np
from orienter_interfaces.srv import PlanOrientation

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import FLOAT32_RTOL
from orienter_nodes.nodes.common import (
    check_finite, check_part_outline, fail, guarded, Param)
from orienter_nodes.nodes.conversions import fill_friction, part_bulges, polygon_coordinates
from orienter_nodes.nodes.plan_cache import digest, PlanCache
from orienter_nodes.nodes.service_handler import ServiceHandler
from orienter_nodes.planning.friction import (MAX_FRICTION, MODELS, NON_DETERMINISTIC,
                                              NoGuaranteedPlan)
from orienter_nodes.planning.part_plan import ACTIONS, plan_part_with_friction

PARAMS = (
    Param('max_outline_points', 100_000,
          'Largest number of outline points accepted in one request.', 3, 10_000_000,
          dynamic=True),
    Param('max_hull_vertices', 1024,
          'Largest convex hull (vertices) the planner accepts.', 3, 100_000, dynamic=True),
    Param('symmetry_tolerance', 1e-5,
          'Extra slack (rad) when two squeeze steps are compared to detect the symmetry period, '
          'on top of what length_tolerance implies for them.', 1e-12, 1e-2, dynamic=True),
    Param('max_angular_tolerance', 0.5,
          'Largest angular_tolerance (rad) a request may ask for.', 0.0, math.pi / 2,
          dynamic=True),
    Param('plan_cache_size', 256,
          'Plans kept for parts asked for again (same outline, same tolerance); a feeding cell '
          'sees the same part types over and over. 0 disables the cache.', 0, 100_000,
          dynamic=True),
    Param('plan_cache_bytes', 4_000_000,
          'Bytes the kept plans may take in all (keys are 16-byte digests of the outline, so an '
          'entry is a plan: about 1-3 kB); the least recently used go first. 0 disables the '
          'cache.', 0, 1_000_000_000, dynamic=True),
    Param('log_summary_every', 100,
          'Every this many plans served, one info line sums them up (each plan is logged at '
          'debug level); 0 = never.', 0, 1_000_000_000, dynamic=True),
)
"""All dynamic: a new value applies to the next request, and the kept plans, made with the old
values, are dropped (``_OrientationHandler.reset_cache``)."""

PLAN_INPUTS = {p.name for p in PARAMS if p.name != 'log_summary_every'} | {'min_part_width', 'max_part_size', 'length_tolerance'}
"""The parameters a kept plan depends on (the cache's own size among them)."""


class _OrientationHandler(ServiceHandler):
    srv_type, srv_name = PlanOrientation, 'plan_orientation'

    def __init__(self, node, params) -> None:
        super().__init__(node, params)
        self.served = 0
        self.reset_cache()
        self.params.on_change(lambda names: self.reset_cache() if names & PLAN_INPUTS else None)

    def reset_cache(self) -> None:
        """A new, empty plan cache of the current size (a request being served when the
        parameters change finishes with the old one, which is then dropped)."""
        self.plan_cache = PlanCache(self.params['plan_cache_size'],
                                    self.params['plan_cache_bytes'])

    def _plan(self, xs: list, ys: list, bulges: list, action: str, coordinates: np.ndarray,
              tol: float, mu: float = 0.0, model: str = NON_DETERMINISTIC):
        """(``FrictionPlan``, hull features) of the outline ``xs``, ``ys`` with ``bulges`` for
        ``action`` at friction ``mu`` under ``model`` (``coordinates``: the outline as an
        array), from the cache when the same request was planned before; a refusal raises and
        is not stored."""
        key = digest(coordinates, tol, ACTIONS.index(action), mu,
                     MODELS.index(model) if mu else 0, *bulges)
        answer = self.plan_cache.get(key)
        if answer is None:
            answer = plan_part_with_friction(
                xs, ys, bulges, friction=mu, friction_model=model, action=action,
                angle_tolerance=tol, symmetry_tol=self.params['symmetry_tolerance'],
                length_tol=self.params['length_tolerance'], coordinate_rtol=FLOAT32_RTOL,
                max_points=self.params['max_outline_points'],
                max_vertices=self.params['max_hull_vertices'],
                min_width=self.params['min_part_width'])
            self.plan_cache.put(key, answer)
        return answer

    @guarded(fail)
    def handle(self, request, response):
        action = request.action or PlanOrientation.Request.ACTION_SQUEEZE
        if action not in ACTIONS:
            raise InputError(f"unknown action '{action}'; supported: "
                             + ', '.join(repr(a) for a in ACTIONS))
        model = request.friction_model or NON_DETERMINISTIC
        if model not in MODELS:
            raise InputError(f"unknown friction_model '{model}'; supported: "
                             + ', '.join(repr(m) for m in MODELS))
        mu = check_finite(request.friction_coefficient, 'friction_coefficient', 0.0,
                          MAX_FRICTION)
        tol = check_finite(request.angular_tolerance, 'angular_tolerance',
                           0.0, self.params['max_angular_tolerance'])
        what = f"outline of part '{request.part.name}'"
        xs, ys = polygon_coordinates(request.part.outline, what,
                                     self.params['max_outline_points'])
        coordinates = np.array((xs, ys), dtype=np.float64)
        check_part_outline(coordinates.T, what, self.params)
        bulges = part_bulges(request.part, len(xs))
        try:
            friction, hull_vertices = self._plan(xs, ys, bulges, action, coordinates, tol, mu,
                                                 model)
        except NoGuaranteedPlan as refusal:
            fill_friction(response, PlanOrientation.Request.CASE_NO_GUARANTEED_PLAN,
                          refusal.alpha, refusal.bounds)
            raise
        plan = friction.plan
        fill_friction(response, friction.case, friction.alpha, friction.bounds)
        # The plan's fields are already Python floats (OrientationPlan); array('d') is what the
        # message stores, so the setters take it as it is.
        response.success = True
        response.gripper_angles = array('d', plan.gripper_angles)
        response.final_orientations = array('d', plan.final_orientations)
        response.period = plan.period
        response.final_width = plan.final_width
        response.plan_length = len(plan.gripper_angles)
        response.step_margins = array('d', plan.margins)
        response.hull_vertices = hull_vertices
        response.push_distance = plan.push_distance
        if not plan.gripper_angles:
            response.message = (f"part '{request.part.name}' has constant width "
                                f'{plan.final_width:.6g} m: always oriented, no {action} needed')
        else:
            response.message = (
                f"part '{request.part.name}': {response.plan_length} {action}(s), period "
                f'{math.degrees(plan.period):.2f} deg, final width {plan.final_width:.6g} m')
        if mu:
            response.message += f'; {friction.message}'
        self.get_logger().debug(response.message)   # per request: debug; refusals: warning
        self.served += 1
        every = self.params['log_summary_every']
        if every and self.served % every == 0:
            info = self.plan_cache.cache_info()
            self.get_logger().info(
                f'plan_orientation: {self.served} plans served so far ({info.hits} of the '
                f'current cache\'s {info.hits + info.misses} lookups answered from it); '
                f'last: {response.message}')
        return response


register = _OrientationHandler.register
"""Create ``plan_orientation`` on a node; returns its handler."""
