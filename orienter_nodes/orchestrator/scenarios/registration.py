"""Scenario ``registration``: one two-axis grasp from a random start; the camera reads the mark.

1. ``/plan_registration_mark`` places the mark for the configured part and two-axis grasp
   (Rao 1993, Sec. 3.6, App. B), fully on the part for the camera's printed-mark radius (the
   camera's ``mark_radius`` parameter, or ``mark_radius`` in the section), and lists the k poses
   the grasp can leave the part in;
2. ``/camera/set_mark`` tells the camera the mark and the poses;
3. the part is placed at a random orientation near the gripper centre (``place_service``, the
   gripper's ``PlacePart`` service; skipped when empty) and ``/gripper/grasp_two_axis`` grasps it
   once;
4. ``/camera/capture`` reads one fresh frame (retried until the frame shows the pose after the
   grasp); the report puts the estimated pose beside the true one.

The scenario passes when the camera names the known pose nearest to the true final pose.  Its
settings are the ``registration:`` section of cell.yaml.
"""

from __future__ import annotations

import contextlib
import math
import time

import numpy as np

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (
    call_service, CallTimeout, get_parameter, ParameterUnavailable, service_client)
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult
from orienter_nodes.planning.two_axis import jaw_normal
from orienter_nodes.vision.render import pose_points

DESCRIPTION = 'two-axis grasp from a random start; the camera reads the mark and names the pose'
DEFAULTS = {'part': 'l_shape', 'gripper_angle': 0.3, 'axis_angle': math.pi / 2,
            'gripper_centre': [0.0, 0.0], 'sensor_accuracy': 0.001, 'mark_radius': None,
            'place_service': '/gripper/place_part',
            'start_offset': 0.003, 'grasp_timeout': 60.0}
SYNC_TIMEOUT = 3.0
"""Seconds to wait until the camera's frame shows the pose the grasp reported."""
SYNC_POSITION_TOL = 5e-4
"""m: a rendered pose this close to the grasp's final pose is the post-grasp frame."""
SYNC_ANGLE_TOL = 1e-2
"""rad: same, for the orientation."""
SERVICE_WAIT = 5.0
"""Seconds to wait for a service of the cell to appear."""


class ScenarioFailed(Exception):
    """A step of the scenario could not be carried out; the message says which and why."""


def settings(ctx: ScenarioContext) -> dict:
    """The ``registration:`` section of cell.yaml over the defaults."""
    return {**DEFAULTS, **(ctx.config.sections.get('registration') or {})}


def pair_widths(outline: np.ndarray, pose, beta: float, alpha: float) -> tuple[float, float]:
    """Extent (m) of the part in ``pose`` across the first and second jaw pairs (Rao 1993,
    App. B)."""
    pts = pose_points(outline, pose)
    return tuple(float(np.ptp(pts @ jaw_normal(a))) for a in (beta, beta + alpha))


@contextlib.contextmanager
def _client(ctx, srv_type, name: str):
    """A client of service ``name`` on the scenario's node, destroyed on leaving."""
    client = service_client(ctx.node, srv_type, name)
    try:
        yield client
    finally:
        ctx.node.destroy_client(client)


def _request(ctx, client, name: str, request, timeout: float = 10.0):
    """One call of service ``name`` through ``client``; ScenarioFailed if it is not available
    within SERVICE_WAIT s or does not answer within ``timeout`` s."""
    if not client.wait_for_service(timeout_sec=SERVICE_WAIT):
        raise ScenarioFailed(f'service {name} is not available')
    try:
        return call_service(ctx.node, client, request, timeout=timeout)
    except CallTimeout as exc:
        raise ScenarioFailed(str(exc)) from None


def _succeeded(name: str, response):
    """``response`` of service ``name`` if it reports success, else ScenarioFailed."""
    if not response.success:
        raise ScenarioFailed(f'{name} refused: {response.message}')
    return response


def _call(ctx, srv_type, name: str, request, timeout: float = 10.0):
    """One successful call of service ``name`` (``_request``, ``_succeeded``)."""
    with _client(ctx, srv_type, name) as client:
        response = _request(ctx, client, name, request, timeout)
    return _succeeded(name, response)


def _camera_mark_radius(ctx, cfg) -> float:
    """The printed mark's radius (m): the section's ``mark_radius``, else the camera's."""
    if cfg.get('mark_radius') is not None:
        return float(cfg['mark_radius'])
    try:
        value = get_parameter(ctx.node, '/camera', 'mark_radius', SERVICE_WAIT)
    except (ParameterUnavailable, CallTimeout) as exc:
        raise ScenarioFailed(f'the camera did not report its mark_radius parameter: {exc}'
                             ) from None
    if not isinstance(value, float) or not math.isfinite(value):
        raise ScenarioFailed(f'the camera reported mark_radius {value!r}, not a length (m)')
    return value


def _place(ctx, cfg, name, outline, rng) -> tuple[float, float, float] | None:
    """Put the part at a random orientation near the gripper centre; None when not configured."""
    if not cfg['place_service']:
        return None
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.srv import PlacePart
    psi = float(rng.uniform(0.0, 2 * math.pi))
    offset = rng.uniform(-1.0, 1.0, 2) * float(cfg['start_offset'])
    cx, cy, _ = centred_pose(outline, psi)
    x, y = np.asarray(cfg['gripper_centre'], dtype=float) + offset + (cx, cy)
    request = PlacePart.Request(part=part_msg(name, outline),
                                pose=Pose2D(x=float(x), y=float(y), theta=psi))
    _call(ctx, PlacePart, cfg['place_service'], request)
    return (float(x), float(y), psi)


def _capture_after(ctx, truth) -> object:
    """camera/capture until the frame shows ``truth`` (the pose the grasp reported)."""
    from orienter_interfaces.srv import CapturePose
    name = '/camera/capture'
    deadline = time.monotonic() + SYNC_TIMEOUT
    with _client(ctx, CapturePose, name) as client:
        while True:
            response = _succeeded(name, _request(ctx, client, name, CapturePose.Request()))
            shown = response.rendered_pose
            if (math.hypot(shown.x - truth.x, shown.y - truth.y) <= SYNC_POSITION_TOL
                    and abs(wrap_signed(shown.theta - truth.theta)) <= SYNC_ANGLE_TOL):
                return response
            if time.monotonic() > deadline:
                raise ScenarioFailed(
                    f'the camera still shows the part at ({shown.x:.4f}, {shown.y:.4f}, '
                    f'{shown.theta:.3f}) {SYNC_TIMEOUT:g} s after the grasp reported '
                    f'({truth.x:.4f}, {truth.y:.4f}, {truth.theta:.3f}); is '
                    '/gripper/part_pose published?')
            time.sleep(0.05)


def run(ctx: ScenarioContext) -> ScenarioResult:
    """Plan the mark, grasp once, read the mark; the report compares estimate and truth."""
    cfg = settings(ctx)
    lines: list[str] = []
    try:
        return _run(ctx, cfg, lines)
    except ScenarioFailed as exc:
        lines.append(f'FAILED: {exc}')
        return ScenarioResult('registration', False, lines, str(exc))


def _run(ctx, cfg, lines) -> ScenarioResult:
    from geometry_msgs.msg import Point
    from orienter_interfaces.srv import GraspTwoAxis, PlanRegistrationMark, SetRegistrationMark

    name = cfg['part']
    if name not in ctx.config.parts:
        raise ScenarioFailed(f"part '{name}' is not in the cell's parts: "
                             + ', '.join(ctx.config.parts))
    outline = np.asarray(ctx.config.parts[name], dtype=float)
    beta, alpha = float(cfg['gripper_angle']), float(cfg['axis_angle'])
    cx, cy = (float(v) for v in cfg['gripper_centre'])
    radius = _camera_mark_radius(ctx, cfg)
    request = PlanRegistrationMark.Request(
        part=part_msg(name, outline), gripper_angle=beta, axis_angle=alpha,
        gripper_centre=Point(x=cx, y=cy, z=0.0), sensor_accuracy=float(cfg['sensor_accuracy']),
        mark_radius=radius)
    plan = _call(ctx, PlanRegistrationMark, '/plan_registration_mark', request, timeout=30.0)
    poses = np.array([(p.x, p.y, p.theta) for p in plan.poses])
    lines.append(f"part '{name}', grasp at {math.degrees(beta):.1f}° / "
                 f'{math.degrees(alpha):.1f}°: {len(poses)} possible poses; mark at '
                 f'({plan.mark.x * 1e3:.2f}, {plan.mark.y * 1e3:.2f}) mm (radius '
                 f'{radius * 1e3:.2f} mm, fully on the part), min separation '
                 f'{plan.min_separation * 1e3:.2f} mm, admissible share '
                 f'{plan.admissible_fraction * 100:.1f}%')
    _call(ctx, SetRegistrationMark, '/camera/set_mark',
          SetRegistrationMark.Request(mark=plan.mark, poses=list(plan.poses)))
    start = _place(ctx, cfg, name, outline, ctx.rng)
    lines.append('random start: ' + (f'({start[0] * 1e3:.2f}, {start[1] * 1e3:.2f}) mm, '
                                     f'{math.degrees(start[2]):.1f}°' if start
                                     else 'chosen by the gripper'))
    grasp = _call(ctx, GraspTwoAxis, '/gripper/grasp_two_axis',
                  GraspTwoAxis.Request(gripper_angle=beta, axis_angle=alpha),
                  timeout=float(cfg['grasp_timeout']))
    truth = grasp.final_pose
    capture = _capture_after(ctx, truth)
    est = capture.estimate
    # The known pose the part is in: the nearest in orientation (the poses' orientations are
    # distinct, one per step of the squeeze function, Rao 1993, App. B).
    nearest = int(np.argmin(np.abs(wrap_signed(poses[:, 2] - truth.theta))))
    predicted = pair_widths(outline, poses[nearest], beta, alpha)
    lines += [
        f"{'':<10} {'x (mm)':>9} {'y (mm)':>9} {'theta (deg)':>12}  pose index",
        f"{'true':<10} {truth.x * 1e3:>9.3f} {truth.y * 1e3:>9.3f} "
        f'{math.degrees(truth.theta) % 360:>12.2f}  {nearest} (nearest known pose)',
        f"{'estimated':<10} {est.pose.x * 1e3:>9.3f} {est.pose.y * 1e3:>9.3f} "
        f'{math.degrees(est.pose.theta) % 360:>12.2f}  {est.pose_index}',
        f'error: {math.hypot(est.pose.x - truth.x, est.pose.y - truth.y) * 1e3:.3f} mm, '
        f'{math.degrees(abs(wrap_signed(est.pose.theta - truth.theta))):.2f}°; mark residual '
        f'{est.residual * 1e3:.3f} mm, margin {est.margin * 1e3:.2f} mm',
        f'jaw widths: first pair {grasp.first_pair_width * 1e3:.3f} mm (predicted '
        f'{predicted[0] * 1e3:.3f}), second pair {grasp.second_pair_width * 1e3:.3f} mm '
        f'(predicted {predicted[1] * 1e3:.3f})']
    ok = est.pose_index == nearest
    summary = (f'camera named pose {est.pose_index} of {len(poses)}, the true one' if ok else
               f'camera named pose {est.pose_index}, the part is in pose {nearest}')
    return ScenarioResult('registration', ok, lines, summary)
