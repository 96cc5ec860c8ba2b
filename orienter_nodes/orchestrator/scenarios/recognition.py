"""Scenario ``recognition``: identify a part drawn at random from the default set, on-line.

Each trial draws a part from ``config.parts`` and an orientation uniformly in [0, 2 pi), places
the part (centroid at the gripper centre) through ``/gripper/place_part``, and sends the whole
default set as candidates to ``/recognize_part``: the recognizer plans a recognition tree and runs
it with the simulated gripper, reading the jaw widths (Rao 1993, Sec. 2.2.4).  The report gives, per
trial, the identity, the orientation, the number of grasps and whether both match the truth.

The truth is the part drawn and its orientation after the last grasp, taken from the gripper's
ground-truth pose (the action result's ``final_pose``).  Orientations are compared modulo the
part's symmetry period (a square at 0 and at pi/2 is the same square), with the
``orientation_tolerance`` of the ``recognition:`` section of cell.yaml (the physics settles
within about 1e-3 rad of the analytic stable orientation).
"""

from __future__ import annotations

import math

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, run_action,
                                                   service_client)
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult

DESCRIPTION = ('a random default part at a random orientation, identified on-line from its jaw '
               'widths through /recognize_part')
DEFAULTS = {'trials': 5, 'sensor_tolerance': 1e-4, 'planner': 'suboptimal',
            'orientation_tolerance': 0.01, 'place_service': '/gripper/place_part',
            'timeout': 120.0}


def orientation_error(recognised: float, true_psi: float, gripper_angle: float,
                      period: float) -> float:
    """|recognised - (psi - beta)| modulo ``period``, in [0, period / 2] (rad)."""
    return abs(float(wrap_signed(true_psi - gripper_angle - recognised, period)))


def judge(result, name: str, tolerance: float) -> tuple[bool, str]:
    """Did the recognizer name the true part, at its true orientation?  (ok, explanation)."""
    if not result.success:
        return False, f'failed: {result.message}'
    if not result.identified:
        return False, 'not identified: ' + ', '.join(dict.fromkeys(result.candidate_parts))
    if result.part != name:
        return False, f'WRONG part (truth {name})'
    if not result.orientation_known:
        return False, f'orientation not unique ({len(result.candidate_orientations)} left)'
    err = orientation_error(result.orientation, result.final_pose.theta,
                            result.gripper_angles[-1], result.period)
    if err > tolerance:
        return False, f'WRONG orientation (off by {math.degrees(err):.2f} deg)'
    return True, f'match (orientation off by {math.degrees(err):.3f} deg)'


def run(ctx: ScenarioContext) -> ScenarioResult:
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.action import RecognizePart
    from orienter_interfaces.srv import PlacePart

    cfg = {**DEFAULTS, **(ctx.config.sections.get('recognition') or {})}
    parts = ctx.config.parts
    names = list(parts)
    place = service_client(ctx.node, PlacePart, cfg['place_service'])
    action = action_client(ctx.node, RecognizePart, '/recognize_part')
    candidates = [part_msg(n, parts[n]) for n in names]
    lines = [f"{'trial':>5} {'truth':<20} {'placed':>7}  {'identified':<20} {'orient.':>8} "
             f"{'period':>7} {'grasps':>6}  widths (mm)  check"]
    good = 0
    trials = int(cfg['trials'])
    for trial in range(trials):
        name = names[int(ctx.rng.integers(len(names)))]
        psi = float(ctx.rng.uniform(0.0, 2 * math.pi))
        x, y, theta = centred_pose(parts[name], psi)
        placed = call_service(ctx.node, place, PlacePart.Request(
            part=part_msg(name, parts[name]), pose=Pose2D(x=x, y=y, theta=theta)))
        if not placed.success:
            lines.append(f'{trial:>5} {name:<20} place_part refused: {placed.message}')
            continue
        goal = RecognizePart.Goal(parts=candidates, planner=str(cfg['planner']),
                                  sensor_tolerance=float(cfg['sensor_tolerance']))
        accepted, result = run_action(ctx.node, action, goal, timeout=float(cfg['timeout']))
        if not accepted:
            lines.append(f'{trial:>5} {name:<20} /recognize_part rejected the goal')
            continue
        ok, check = judge(result, name, float(cfg['orientation_tolerance']))
        good += ok
        widths = ', '.join(f'{w * 1000:.3f}' for w in result.widths)
        ident = result.part if result.identified else '{' + ', '.join(
            dict.fromkeys(result.candidate_parts)) + '}'
        orient = f'{math.degrees(result.orientation):7.2f}°' if result.orientation_known else \
            '      ?'
        lines.append(f'{trial:>5} {name:<20} {math.degrees(psi):6.1f}°  {ident:<20} {orient} '
                     f'{math.degrees(result.period):6.1f}° {result.grasps:>6}  {widths}  {check}')
        ctx.log(f'trial {trial}: {name} -> {ident}, {result.grasps} grasp(s): {check}')
    lines.append('orientation: relative to the gripper at the last grasp, modulo the period')
    ok = good == trials
    return ScenarioResult('recognition', ok, lines,
                          f'{good}/{trials} parts identified with the right orientation')
