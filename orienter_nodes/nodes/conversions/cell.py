"""The feeding cell's messages: belt events, part reports, feed results, poses from the wire."""

from __future__ import annotations

from geometry_msgs.msg import Pose2D
from orienter_interfaces.action import FeedParts
from orienter_interfaces.msg import BeltEvent, PartReport

from orienter_nodes.cell.belt import Arrival
from orienter_nodes.nodes.common import check_finite
from orienter_nodes.nodes.conversions.sensors import pose2d_msg
from orienter_nodes.nodes.conversions.shapes import part_msg, polygon_to_array


def pose_tuple(msg: Pose2D, what: str = 'pose') -> tuple[float, float, float]:
    """(x, y, psi) of a ``geometry_msgs/Pose2D``, every field finite."""
    return tuple(check_finite(getattr(msg, f), f'{what}.{f}') for f in ('x', 'y', 'theta'))


def belt_event_msg(event: str, arrival: Arrival, station: int, pose, stamp) -> BeltEvent:
    """A ``BeltEvent`` for ``arrival`` now at ``station`` in ``pose``."""
    msg = BeltEvent(event=event, part_id=arrival.part_id, station=int(station),
                    part=part_msg(arrival.name, arrival.outline), pose=pose2d_msg(pose),
                    arrival_time=float(arrival.time))
    msg.header.stamp = stamp
    msg.header.frame_id = 'world'
    return msg


def arrival_from_msg(msg: BeltEvent, max_points: int) -> Arrival:
    """The ``Arrival`` a ``BeltEvent`` describes (outline bounded by ``max_points``)."""
    outline = polygon_to_array(msg.part.outline, f"outline of part '{msg.part.name}'", max_points,
                               'max_outline_points')
    return Arrival(int(msg.part_id), msg.part.name, outline, pose_tuple(msg.pose),
                   float(msg.arrival_time))


def part_report_msg(report, stamp) -> PartReport:
    """The ``PartReport`` of a ``cell.feeder.PartReport``."""
    msg = PartReport(
        part_id=report.part_id, arrival_time=float(report.arrival_time),
        true_part=report.true_name, identity=report.identity,
        identity_source=report.identity_source,
        gripper_angles=[float(a) for a in report.gripper_angles],
        plan_stations=[int(k) for k in report.plan_stations], verified=bool(report.verified),
        verification=report.verification, stage_names=list(report.stage_times),
        stage_times=[float(t) for t in report.stage_times.values()],
        station_ids=[int(k) for k, _, _ in report.station_times],
        station_starts=[float(t) for _, t, _ in report.station_times],
        station_ends=[float(t) for _, _, t in report.station_times],
        outcome=report.outcome, reason=report.reason, message=report.message)
    if report.outline is not None:
        msg.outline = part_msg(report.identity or 'sensed', report.outline)
    if report.final_pose is not None:
        msg.final_pose = pose2d_msg(report.final_pose)
    msg.header.stamp = stamp
    msg.header.frame_id = 'world'
    return msg


def feed_result(totals, success: bool, message: str) -> FeedParts.Result:
    """The ``FeedParts`` result of a run's ``cell.totals.FeedTotals``."""
    stages = list(totals.stage_p50)
    return FeedParts.Result(
        success=success, message=message, fed=totals.fed, delivered=totals.delivered,
        rejected=totals.rejected, reject_reasons=list(totals.reasons),
        reject_counts=[int(n) for n in totals.reasons.values()],
        wall_time=float(totals.wall_time), parts_per_minute=float(totals.parts_per_minute),
        stage_names=stages, stage_p50=[totals.stage_p50[s] for s in stages],
        stage_p99=[totals.stage_p99[s] for s in stages])
