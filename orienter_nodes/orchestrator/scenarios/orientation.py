"""Scenario ``orientation``: plan every default part through ``/plan_orientation``.

Each plan is checked against the analytic model: applied to 720 initial orientations it must leave
one final orientation modulo the period (the acceptance criterion of Algorithm A, Rao 1993,
Sec. 3.1.1).  The curved parts (``curved_parts`` of the config) get squeeze plans by Algorithm A'
(Rao 1993, Secs. 3.2-3.3), and the parts listed under ``orientation: push_grasp`` push-grasp plans
too (Sec. 3.4), checked the same way against their step-ramp transfer functions; the curved
parts' plots show d, Gamma and Gamma o p with the ramps shaded.
"""

from __future__ import annotations

import math

import numpy as np

from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import call_service, service_client
from orienter_nodes.orchestrator.scenarios import (min_margin_text, ScenarioContext,
                                                  ScenarioResult)
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.push_grasp import push_grasp_function
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.step_ramp import squeeze_function

DESCRIPTION = 'sensorless orienting plans for the default parts, from /plan_orientation'
CHECK_STARTS = 720
ORIENTATION_TOL = 1e-6   # rad: two final orientations closer than this are the same


def distinct_mod(angles: np.ndarray, period: float, tol: float = ORIENTATION_TOL) -> int:
    """Number of distinct angles modulo ``period`` (circular, with tolerance)."""
    r = np.sort(np.mod(angles, period))
    gaps = np.diff(np.concatenate([r, [r[0] + period]]))
    return max(1, int(np.count_nonzero(gaps > tol)))


def _requests(ctx: ScenarioContext):
    """(label, PartShape, action, transfer function or None for a polygon squeeze, outline)
    of every plan the scenario asks for."""
    push = set((ctx.config.sections.get('orientation') or {}).get('push_grasp') or ())
    for name, outline in ctx.config.parts.items():
        yield name, part_msg(name, outline), 'squeeze', None, outline
        if name in push:
            yield (f'{name} (push)', part_msg(name, outline), 'push_grasp',
                   push_grasp_function(GPPart.from_bulges(outline)), outline)
    for name, part in ctx.config.curved_parts.items():
        msg = part_msg(name, part.vertices, part.bulges)
        yield name, msg, 'squeeze', squeeze_function(part)[0], part.sample()
        if name in push:
            yield f'{name} (push)', msg, 'push_grasp', push_grasp_function(part), part.sample()


def _check(fn, response) -> tuple[bool, str]:
    """Does the plan leave one orientation modulo its period from every start under ``fn``?"""
    if not response.gripper_angles:
        return True, 'constant width: always oriented'
    starts = np.linspace(0.0, 2 * math.pi, CHECK_STARTS, endpoint=False)
    finals = apply_plan(fn, list(response.gripper_angles), starts)
    relative = np.mod(finals - response.gripper_angles[-1], 2 * math.pi)
    n_final = distinct_mod(relative, response.period)
    predicted = min(abs(math.remainder(relative[0] - f, response.period))
                    for f in response.final_orientations)
    good = n_final == 1 and predicted < 1e-6
    return good, (f'1 final orientation from {CHECK_STARTS} starts' if good
                  else f'FAILED: {n_final} final orientations')


def run(ctx: ScenarioContext) -> ScenarioResult:
    from orienter_interfaces.srv import PlanOrientation

    client = service_client(ctx.node, PlanOrientation, '/plan_orientation')
    lines = [f"{'part':<20} {'hull':>4} {'steps':>5}  {'gripper angles (deg, in order)':<34} "
             f"{'period':>7} {'final width':>12} {'min margin':>10}  check"]
    ok = True
    plans = {}
    count = 0
    for label, msg, action, fn, outline in _requests(ctx):
        count += 1
        response = call_service(ctx.node, client, PlanOrientation.Request(part=msg,
                                                                          action=action))
        if not response.success:
            ok = False
            lines.append(f'{label:<20} REFUSED: {response.message}')
            continue
        squeeze = SqueezeFunction.from_outline(outline) if fn is None else None
        good, check = _check(squeeze if fn is None else fn, response)
        ok &= good
        angles = ', '.join(f'{math.degrees(a):.1f}' for a in response.gripper_angles)
        lines.append(
            f'{label:<20} {response.hull_vertices:>4} {response.plan_length:>5}  {angles:<34} '
            f'{math.degrees(response.period):>6.1f}° {response.final_width * 1000:>9.3f} mm '
            f'{min_margin_text(response.step_margins):>10}  {check}')
        plans[(msg.name, action)] = response
        if ctx.plots and squeeze is not None:
            from orienter_nodes.viz.orientation_plots import plot_diameter_and_squeeze
            from orienter_nodes.planning.orient import plan_orientation
            plot_diameter_and_squeeze(squeeze, ctx.out_dir / f'orientation_{label}.png',
                                      plan=plan_orientation(squeeze), name=label,
                                      outline=outline)
    if ctx.plots:
        _plot_curved(ctx, plans)
    summary = (f'{count} plans made ({len(ctx.config.curved_parts)} curved parts), every plan '
               'leaves one orientation modulo the period' if ok else 'some plans failed the check')
    if ctx.plots:
        lines.append(f'plots of d, Gamma and each plan: {ctx.out_dir}/orientation_*.png')
    return ScenarioResult('orientation', ok, lines, summary)


def _plot_curved(ctx: ScenarioContext, plans: dict) -> None:
    """out/orientation_<name>.png of each curved part: d, Gamma, Gamma o p and the plans the
    service answered (the plans' intervals come from the core, which made the same plan)."""
    from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp
    from orienter_nodes.planning.push_grasp import plan_push_grasp
    from orienter_nodes.viz.curved_plots import plot_curved_plans
    for name, part in ctx.config.curved_parts.items():
        fn, diameter = squeeze_function(part)
        push = push_grasp_function(part) if (name, 'push_grasp') in plans else None
        plot_curved_plans(ctx.out_dir / f'orientation_{name}.png', name, diameter, fn,
                          plan_step_ramp(fn, diameter=diameter) if fn.has_steps else None,
                          push, plan_push_grasp(part) if push is not None else None,
                          outline=part.sample())
