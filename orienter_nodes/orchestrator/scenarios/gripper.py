"""Scenario ``gripper``: the simulated gripper executes each default part's orienting plan.

Each part of ``config.parts`` is placed (vertex centroid at the gripper centre) at a random
orientation through ``/gripper/place_part``; ``/plan_orientation`` gives its plan (Algorithm A,
Rao 1993, Sec. 3.1.1) and ``/gripper/execute_plan`` runs it, physics deciding every squeeze.  The
report puts the final orientation relative to the last gripper angle, modulo the period, beside
the predicted one (the nearest of the plan's ``final_orientations``), and the measured jaw widths
beside the predicted final width.  A part passes when both agree within the ``gripper:``
section's ``orientation_tolerance`` and ``width_rtol``.  The curved parts (``curved_parts``, arcs
simulated as fine chords) follow, and the parts listed under ``gripper: push_grasp`` run a
push-grasp plan too (Rao 1993, Sec. 3.4: the lower jaw pushes, then the jaws close).

The plans are made for the gripper that executes them: the scenario reads that gripper's
``angular_accuracy`` parameter (through its parameter service, node ``gripper_node``) and asks
``/plan_orientation`` for ``angular_tolerance`` = max(that, the section's ``angular_tolerance``),
so every step margin covers the gripper's real angle error (a squeeze that starts closer than that
to an unstable equilibrium may cross it).  Squeeze plans are asked for that gripper's
``contact_friction`` too (``friction_coefficient``, Rao 1993, Sec. 3.5); push-grasp plans are
frictionless, the only ones the planner makes.  A part no plan can give such margins is refused by the
planner with the largest tolerance that works, and fails.

No exception is made for zero-torque stops: the cell's gripper (config/gripper.yaml,
``modified_grasp_delta``) runs Rao's modified grasp (Rao 1993, App. A.1), which moves a part off
a unilaterally unstable orientation (Sec. 1.4.2, e.g. ``triangle_345`` with a leg flush) as Gamma
predicts, so such a stop is a failure like any other.
"""

from __future__ import annotations

import math

from orienter_nodes.geometry.angles import wrap, wrap_signed
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (
    action_client, call_service, CallTimeout, get_parameter, ParameterUnavailable, run_action,
    service_client)
from orienter_nodes.orchestrator.scenarios import (gripper_friction, min_margin_text,
                                                  ScenarioContext, ScenarioResult)

DESCRIPTION = ('each default part dropped at a random orientation is oriented by the simulated '
               'gripper executing its /plan_orientation plan')
DEFAULTS = {'orientation_tolerance': math.radians(1.0), 'width_rtol': 0.005, 'timeout': 120.0,
            'place_service': '/gripper/place_part', 'action': '/gripper/execute_plan',
            'gripper_node': '/gripper', 'angular_tolerance': 0.0}


def planning_tolerance(ctx: ScenarioContext, cfg: dict) -> tuple[float, float]:
    """(angular_tolerance to plan with, the gripper's angular_accuracy), rad: the gripper node's
    ``angular_accuracy`` parameter, at least the section's ``angular_tolerance``.  Raises
    ``ParameterUnavailable`` or ``CallTimeout`` when the gripper cannot be asked."""
    accuracy = get_parameter(ctx.node, cfg['gripper_node'], 'angular_accuracy')
    if (isinstance(accuracy, bool) or not isinstance(accuracy, (int, float))
            or not math.isfinite(accuracy) or accuracy < 0.0):
        raise ParameterUnavailable(f"{cfg['gripper_node']} reported angular_accuracy "
                                   f'{accuracy!r}, not an angle (rad) >= 0')
    return max(float(accuracy), float(cfg['angular_tolerance'])), float(accuracy)


def orientation_check(final_psi: float, last_angle: float, predicted, period: float
                      ) -> tuple[float, float, float]:
    """(final phi, nearest predicted phi in [0, period), |difference|), rad.

    phi = psi - beta_last modulo the period, written as predicted + signed difference so that a
    final orientation just below the period reads as just below the prediction 0.
    """
    phi = float(wrap(final_psi - last_angle, period))
    nearest = min(predicted, key=lambda p: abs(wrap_signed(phi - p, period)))
    nearest = float(wrap(nearest, period))
    diff = float(wrap_signed(phi - nearest, period))
    return nearest + diff, nearest, abs(diff)


def _trials(ctx: ScenarioContext, push: set):
    """(label, PartShape, vertices for the pose, action) of every plan to execute."""
    parts = [(name, part_msg(name, outline), outline)
             for name, outline in ctx.config.parts.items()]
    parts += [(name, part_msg(name, part.vertices, part.bulges), part.vertices)
              for name, part in ctx.config.curved_parts.items()]
    for name, msg, vertices in parts:
        yield name, msg, vertices, 'squeeze'
        if name in push:
            yield f'{name} (push)', msg, vertices, 'push_grasp'


def run(ctx: ScenarioContext) -> ScenarioResult:
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.action import ExecutePlan
    from orienter_interfaces.srv import PlacePart, PlanOrientation

    cfg = {**DEFAULTS, **(ctx.config.sections.get('gripper') or {})}
    rng = ctx.rng   # this scenario's own stream (orchestrator main)
    planner = service_client(ctx.node, PlanOrientation, '/plan_orientation')
    place = service_client(ctx.node, PlacePart, cfg['place_service'])
    action = action_client(ctx.node, ExecutePlan, cfg['action'])
    try:
        tolerance, accuracy = planning_tolerance(ctx, cfg)
    except (ParameterUnavailable, CallTimeout) as exc:
        why = f"cannot read the gripper's angular accuracy: {exc}"
        return ScenarioResult('gripper', False, [f'FAILED: {why}'], why)
    try:
        mu = gripper_friction(ctx, cfg['gripper_node'])
    except (ParameterUnavailable, CallTimeout) as exc:
        why = f"cannot read the gripper's friction coefficient: {exc}"
        return ScenarioResult('gripper', False, [f'FAILED: {why}'], why)
    lines = [f'plans with angular_tolerance {math.degrees(tolerance):.3f}° (the angular_accuracy '
             f"of {cfg['gripper_node']}: {math.degrees(accuracy):.3f}°) and friction "
             f'coefficient {mu:g} (its contact_friction)',
             f"{'part':<20} {'start':>7} {'steps':>5} {'margin':>7} {'final':>8} "
             f"{'predicted':>9} {'period':>7}  {'widths (mm)':<28} {'predicted':>9}  check"]
    good = total = 0
    for name, msg, vertices, kind in _trials(ctx, set(cfg.get('push_grasp') or ())):
        total += 1
        psi = float(rng.uniform(0.0, 2 * math.pi))
        plan = call_service(ctx.node, planner, PlanOrientation.Request(
            part=msg, action=kind, angular_tolerance=tolerance,
            friction_coefficient=mu if kind == 'squeeze' else 0.0), timeout=30.0)
        if not plan.success:
            lines.append(f'{name:<20} /plan_orientation refused: {plan.message}')
            continue
        x, y, theta = centred_pose(vertices, psi)
        placed = call_service(ctx.node, place, PlacePart.Request(
            part=msg, pose=Pose2D(x=x, y=y, theta=theta)))
        if not placed.success:
            lines.append(f'{name:<20} place_part refused: {placed.message}')
            continue
        goal = ExecutePlan.Goal(gripper_angles=list(plan.gripper_angles), action=kind,
                                push_distance=plan.push_distance)
        accepted, result = run_action(ctx.node, action, goal, timeout=float(cfg['timeout']))
        if not accepted or not result.success:
            why = 'goal rejected' if not accepted else result.message
            lines.append(f'{name:<20} execute_plan failed: {why}')
            continue
        phi, predicted, error = orientation_check(result.final_pose.theta,
                                                  plan.gripper_angles[-1],
                                                  plan.final_orientations, plan.period)
        width_error = abs(result.measured_widths[-1] - plan.final_width) / plan.final_width
        ok = error <= cfg['orientation_tolerance'] and width_error <= cfg['width_rtol']
        off = f'off {math.degrees(error):.3f}°, width {width_error * 100:.3f}%'
        check = f'ok ({off})' if ok else f'FAILED ({off})'
        good += ok
        widths = ', '.join(f'{w * 1000:.3f}' for w in result.measured_widths)
        lines.append(
            f'{name:<20} {math.degrees(psi):6.1f}° {len(plan.gripper_angles):>5} '
            f'{min_margin_text(plan.step_margins):>7} '
            f'{math.degrees(phi):7.2f}° {math.degrees(predicted):8.2f}° '
            f'{math.degrees(plan.period):6.1f}°  {widths:<28} {plan.final_width * 1000:9.3f}  '
            + check)
        ctx.log(f'{name}: final {math.degrees(phi):.2f} deg, predicted '
                f'{math.degrees(predicted):.2f} deg')
    lines.append('final / predicted: orientation relative to the last gripper angle, modulo '
                 'the period; widths: measured at the end of each squeeze (or push-grasp)')
    summary = f'{good}/{total} plans ended in the predicted orientation and width'
    return ScenarioResult('gripper', good == total, lines, summary)
