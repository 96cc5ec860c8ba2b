"""Scenario ``orientation``: plan every default part through ``/plan_orientation``.

Each plan is checked against the analytic model: applied to 720 initial orientations it must leave
one final orientation modulo the period (the acceptance criterion of Algorithm A, Rao 1993,
Sec. 3.1.1).
"""

from __future__ import annotations

import math

import numpy as np

from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import call_service, service_client
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult
from orienter_nodes.planning.orient import apply_plan
from orienter_nodes.planning.squeeze import SqueezeFunction

DESCRIPTION = 'sensorless orienting plans for the default parts, from /plan_orientation'
CHECK_STARTS = 720
ORIENTATION_TOL = 1e-6   # rad: two final orientations closer than this are the same


def distinct_mod(angles: np.ndarray, period: float, tol: float = ORIENTATION_TOL) -> int:
    """Number of distinct angles modulo ``period`` (circular, with tolerance)."""
    r = np.sort(np.mod(angles, period))
    gaps = np.diff(np.concatenate([r, [r[0] + period]]))
    return max(1, int(np.count_nonzero(gaps > tol)))


def _min_margin(margins) -> str:
    finite = [m for m in margins if math.isfinite(m)]
    return f'{math.degrees(min(finite)):.2f}°' if finite else 'any'


def run(ctx: ScenarioContext) -> ScenarioResult:
    from orienter_interfaces.srv import PlanOrientation

    client = service_client(ctx.node, PlanOrientation, '/plan_orientation')
    lines = [f"{'part':<20} {'hull':>4} {'steps':>5}  {'gripper angles (deg, in order)':<34} "
             f"{'period':>7} {'final width':>12} {'min margin':>10}  check"]
    ok = True
    for name, outline in ctx.config.parts.items():
        request = PlanOrientation.Request(part=part_msg(name, outline))
        response = call_service(ctx.node, client, request)
        if not response.success:
            ok = False
            lines.append(f'{name:<20} REFUSED: {response.message}')
            continue
        squeeze = SqueezeFunction.from_outline(outline)
        starts = np.linspace(0.0, 2 * math.pi, CHECK_STARTS, endpoint=False)
        finals = apply_plan(squeeze, list(response.gripper_angles), starts)
        relative = np.mod(finals - response.gripper_angles[-1], 2 * math.pi)
        n_final = distinct_mod(relative, response.period)
        predicted = min(abs(math.remainder(relative[0] - f, response.period))
                        for f in response.final_orientations)
        good = n_final == 1 and predicted < 1e-6
        ok &= good
        angles = ', '.join(f'{math.degrees(a):.1f}' for a in response.gripper_angles)
        lines.append(
            f'{name:<20} {response.hull_vertices:>4} {response.plan_length:>5}  {angles:<34} '
            f'{math.degrees(response.period):>6.1f}° {response.final_width * 1000:>9.3f} mm '
            f'{_min_margin(response.step_margins):>10}  '
            + (f'1 final orientation from {CHECK_STARTS} starts' if good
               else f'FAILED: {n_final} final orientations'))
        if ctx.plots:
            from orienter_nodes.viz.orientation_plots import plot_diameter_and_squeeze
            from orienter_nodes.planning.orient import plan_orientation
            plot_diameter_and_squeeze(squeeze, ctx.out_dir / f'orientation_{name}.png',
                                      plan=plan_orientation(squeeze), name=name,
                                      outline=outline)
    summary = (f'{len(ctx.config.parts)} parts planned, every plan leaves one orientation '
               'modulo the period' if ok else 'some plans failed the check')
    if ctx.plots:
        lines.append(f'plots of d, Gamma and each plan: {ctx.out_dir}/orientation_*.png')
    return ScenarioResult('orientation', ok, lines, summary)
