"""Scenario ``friction``: one part planned without and with the gripper's jaw friction.

The scenario reads the gripper's ``contact_friction`` (its parameter service, node
``gripper_node``).  A frictionless gripper (the cell's default) is shown at the section's
``demo_friction`` instead, and the report says so.  It asks ``/plan_orientation`` for the part's
plan at mu = 0 and at that mu (Rao 1993, Sec. 3.5: guaranteed below c_1, Theorem 19; refused
above c_2).  Both plans are executed ``trials`` times from random orientations in a simulated
gripper at that mu, in this process, with the parameters of ``params_file``.  The report gives
each plan's case and success rate.  ``out/friction_<part>.png`` shows both plans side by side,
with the friction orientations shaded.  The scenario passes when the plan under friction is
guaranteed and reaches its predicted orientation in every trial.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (call_service, CallTimeout,
                                                    ParameterUnavailable, service_client)
from orienter_nodes.orchestrator.scenarios import (gripper_friction, ScenarioContext,
                                                  ScenarioResult)
from orienter_nodes.sim import GripperConfig, GripperSim
from orienter_nodes.sim.trials import final_errors, plan_finals

DESCRIPTION = ('one part planned at mu = 0 and at the gripper\'s contact_friction, both plans '
               'run in the simulated gripper at that friction')
DEFAULTS = {'part': 'rectangle_2to1', 'gripper_node': '/gripper', 'demo_friction': 0.24,
            'trials': 20, 'params_file': 'config/gripper.yaml',
            'orientation_tolerance': math.radians(1.0)}


def run(ctx: ScenarioContext) -> ScenarioResult:
    from orienter_interfaces.srv import PlanOrientation

    cfg = {**DEFAULTS, **(ctx.config.sections.get('friction') or {})}
    name = cfg['part']
    outline = ctx.config.parts[name]
    try:
        mu = gripper_friction(ctx, cfg['gripper_node'])
    except (ParameterUnavailable, CallTimeout) as exc:
        why = f"cannot read the gripper's contact_friction: {exc}"
        return ScenarioResult('friction', False, [f'FAILED: {why}'], why)
    source = f"the contact_friction of {cfg['gripper_node']}"
    if mu == 0.0:
        mu, source = float(cfg['demo_friction']), (f"{cfg['gripper_node']} is frictionless; "
                                                    'the section\'s demo_friction')
    client = service_client(ctx.node, PlanOrientation, '/plan_orientation')
    answers = [call_service(ctx.node, client, PlanOrientation.Request(
        part=part_msg(name, outline), friction_coefficient=f), timeout=30.0) for f in (0.0, mu)]
    lines = [f'{name} at mu = {mu:g} (friction angle {math.degrees(math.atan(mu)):.2f}°, '
             f'{source})']
    if not all(a.success for a in answers):
        lines += [f'  /plan_orientation refused: {a.message}' for a in answers if not a.success]
        return ScenarioResult('friction', False, lines, 'a plan was refused')
    config = GripperConfig.from_params_file(Path(cfg['params_file']))
    sim = GripperSim(dataclasses.replace(config, contact_friction=mu))
    starts = ctx.rng.uniform(0.0, 2 * math.pi, int(cfg['trials']))
    rates = []
    labels = ('frictionless plan', 'plan under friction')
    promises = ('planned for mu = 0', f'planned for mu = {mu:g}, {answers[1].friction_case}')
    for label, promise, answer in zip(labels, promises, answers):
        finals = plan_finals(sim, outline, answer.gripper_angles, starts)
        good = final_errors(finals, answer.final_orientations, answer.period)
        rates.append(float((good <= cfg['orientation_tolerance']).mean()))
        lines.append(f'  {label:<20} {answer.plan_length} squeezes ({promise}): '
                     f'{rates[-1]:.0%} of '
                     f'{len(starts)} simulated trials at mu = {mu:g} reached the predicted '
                     'orientation')
    lines.append(f'  {answers[1].message}')
    if ctx.plots:
        lines.append(f'  plot: {_plot(ctx, name, outline, mu, answers[1].friction_case, rates)}')
    ok = answers[1].friction_case == 'guaranteed' and rates[1] == 1.0
    summary = (f'{name} at mu = {mu:g}: the plan under friction oriented {rates[1]:.0%}, the '
               f'frictionless plan {rates[0]:.0%} of {len(starts)} simulated trials')
    return ScenarioResult('friction', ok, lines, summary)


def _plot(ctx: ScenarioContext, name: str, outline, mu: float, case: str,
          rates: list) -> Path:
    """out/friction_<name>.png from the core's plans, the same the service answered."""
    from orienter_nodes.geometry.gp_part import GPPart
    from orienter_nodes.geometry.hull import convex_hull
    from orienter_nodes.planning.part_plan import plan_part_with_friction
    from orienter_nodes.planning.step_ramp import squeeze_function
    from orienter_nodes.planning.wedging import wedging_orientations
    from orienter_nodes.viz.friction_plots import plot_friction_plans
    xs, ys = outline[:, 0].tolist(), outline[:, 1].tolist()
    plans = [plan_part_with_friction(xs, ys, friction=f)[0].plan for f in (0.0, mu)]
    fn = squeeze_function(GPPart.from_bulges(outline))[0]
    zones = wedging_orientations(convex_hull(outline), math.atan(mu))
    return plot_friction_plans(ctx.out_dir / f'friction_{name}.png', name, fn, plans[0],
                               plans[1], mu, zones, case, tuple(rates))
