"""Node ``cell_controller``: feeds parts through the cell, one report per part.

Action ``cell/feed`` (``FeedParts``: a number of parts or a duration; feedback per part; result
with the totals and stage latencies) and topic ``cell/part_reports`` (``PartReport``,
``qos.PART_REPORTS``).  Each part goes through the ROS-free state machine of
``orienter_nodes.cell`` (Rao 1993, Fig. 3.2): sense its hull (``mode: pose``) or recognize it at
the first station (``mode: shape_pose``, Rao 1993, Ch. 2), plan (cached per part type), execute
station by station, verify (a catalogue part by a two-axis grasp, the camera and its
registration mark, Rao 1993, Sec. 3.6; an unknown part by the belt's ground truth);
``nodes.cell_ports`` makes each stage's ROS calls.  One goal at a
time; a goal is cancelable (the parts in the cell finish or are rejected as canceled).
"""

from __future__ import annotations

import threading

from orienter_interfaces.action import FeedParts
from orienter_interfaces.msg import PartReport
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from orienter_nodes.cell.catalogue import load_parts, select
from orienter_nodes.cell.feeder import (Feeder, FeedSettings, MODES, POSE, SHAPE_POSE,
                                        StageFailure)
from orienter_nodes.cell.totals import feed_totals, progress_line
from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.cell_ports import RosPorts
from orienter_nodes.nodes.common import declare_parameters, Param, settle_goal
from orienter_nodes.nodes.conversions import feed_result, part_report_msg
from orienter_nodes.nodes.executable import main_of

PARAMS = (
    Param('mode', POSE, f"Which cell: {' or '.join(MODES)} (unknown parts: sense the hull; a "
          'known catalogue: recognize with the instrumented gripper).'),
    Param('stations', ['/station_0', '/station_1'], 'Namespace of each gripper station, in '
          'belt order.'),
    Param('parts_file', 'config/cell.yaml', 'YAML file whose parts: map holds the catalogue.'),
    Param('catalogue', ['rectangle_2to1', 'triangle_345', 'l_shape', 'isosceles_trapezoid'],
          'Known parts (SHAPE+POSE mode), names in parts_file.'),
    Param('next_part_service', 'belt/next_part', 'NextPart service of the belt.'),
    Param('transfer_service', 'belt/transfer', 'TransferPart service of the belt.'),
    Param('hulls_topic', 'hull_sensor/hulls', 'SensedHull topic of the hull sensor.'),
    Param('planner_service', 'plan_orientation', 'PlanOrientation service.'),
    Param('angular_tolerance', 0.03, 'Least gripper-angle error (rad) each plan step must '
          "absorb; raised to every station's angular_accuracy.", 0.0, 0.5),
    Param('sensor_tolerance', 0.0001, 'Jaw-width tolerance (m) of recognition plans.',
          1e-7, 0.01),
    Param('recognition_planner', 'suboptimal', 'Recognition planner: suboptimal or optimal.'),
    Param('pose_tolerance', 0.001, 'Outline distance (m) of a verified final pose (POSE).',
          1e-6, 0.1),
    Param('orientation_tolerance', 0.01, "Camera's pose vs the plan's (rad; SHAPE+POSE).",
          1e-6, 1.0),
    Param('axis_angle', 1.5707963267948966, 'Second pair of the verifying two-axis grasp vs '
          'its first (rad).', 0.01, 3.13),
    Param('registration_service', 'plan_registration_mark', 'PlanRegistrationMark service.'),
    Param('camera_set_mark_service', 'camera/set_mark', 'SetRegistrationMark service of the '
          'camera over the last station.'),
    Param('camera_capture_service', 'camera/capture', 'CapturePose service of that camera.'),
    Param('mark_radius', 0.0015, 'Printed mark radius (m): the camera\'s mark_radius.',
          1e-5, 0.05),
    Param('mark_sensor_accuracy', 0.001, 'Camera accuracy (m) the mark is placed for.',
          0.0, 0.05),
    Param('width_tolerance', 0.001, 'Last jaw width vs the plan\'s final width (m).', 1e-6, 0.1),
    Param('shape_quantum', 0.0005, 'Edge lengths (m) of one cached POSE-mode shape.', 1e-6, 0.1),
    Param('part_timeout', 120.0, 'Seconds from arrival to verification.', 0.1, 3600.0),
    Param('station_timeout', 60.0, 'Seconds a part may wait for a free station.', 0.1, 3600.0),
    Param('refeeds', 1, 'Times a part its station failed is fed into it again (whole plan).',
          0, 10),
    Param('call_timeout', 30.0, 'Seconds one service call or action goal may take.', 0.1, 600.0),
    Param('server_timeout', 5.0, 'Seconds to wait for a server to appear.', 0.1, 600.0),
    Param('sense_timeout', 10.0, 'Seconds to wait for a part\'s hull reading.', 0.1, 600.0),
    Param('max_outline_points', 1000, 'Most points of an outline from the belt or sensor.',
          3, 100_000),
    Param('max_parts', 10_000, 'Most parts one goal may ask for.', 1, 10_000_000),
    Param('max_duration', 3600.0, 'Longest duration (s) one goal may ask for.', 1.0, 86400.0),
)


class CellControllerNode(Node):
    """Serves ``cell/feed``; the flow of every part is ``cell.feeder``."""

    def __init__(self, **kwargs) -> None:
        super().__init__('cell_controller', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        catalogue = select(load_parts(p['parts_file']), p['catalogue'])
        self.settings = FeedSettings(
            mode=p['mode'], stations=len(p['stations']), catalogue=catalogue,
            pose_tolerance=p['pose_tolerance'], width_tolerance=p['width_tolerance'],
            part_timeout=p['part_timeout'], station_timeout=p['station_timeout'],
            shape_quantum=p['shape_quantum'], refeeds=p['refeeds'],
            orientation_tolerance=p['orientation_tolerance'], axis_angle=p['axis_angle'])
        group = ReentrantCallbackGroup()
        self.ports = RosPorts(self, p, catalogue, group)
        self.feeder = Feeder(self.ports, self.settings)
        self.busy = threading.Lock()
        self.reports = self.create_publisher(PartReport, 'cell/part_reports', qos.PART_REPORTS)
        self.server = ActionServer(
            self, FeedParts, 'cell/feed', execute_callback=self._execute,
            goal_callback=self._on_goal, cancel_callback=lambda _: CancelResponse.ACCEPT,
            callback_group=group, **qos.ACTION_QOS)
        self.get_logger().info(f"cell_controller ready ({p['mode']} mode, "
                               f'{len(p["stations"])} station(s)): cell/feed')

    def _on_goal(self, goal) -> GoalResponse:
        problem = self._check(goal)
        if problem:
            self.get_logger().warning(f'rejected a feed goal: {problem}')
            return GoalResponse.REJECT
        return GoalResponse.ACCEPT

    def _check(self, goal) -> str:
        p = self.params
        if self.busy.locked():
            return 'a feed is already running'
        if goal.parts == 0 and not goal.duration > 0:
            return 'give a number of parts or a positive duration'
        if goal.parts > p['max_parts']:
            return f"{goal.parts} parts asked, at most max_parts={p['max_parts']}"
        if not goal.duration <= p['max_duration']:
            return f"duration {goal.duration} s, at most max_duration={p['max_duration']:g} s"
        return ''

    def _execute(self, goal_handle):
        goal, counts = goal_handle.request, {'done': 0, 'delivered': 0}
        lock = threading.Lock()

        def on_report(report) -> None:
            msg = part_report_msg(report, self.get_clock().now().to_msg())
            with lock:
                counts['done'] += 1
                counts['delivered'] += report.outcome == PartReport.DELIVERED
                done, delivered = counts['done'], counts['delivered']
            self.reports.publish(msg)
            goal_handle.publish_feedback(FeedParts.Feedback(
                report=msg, done=done, delivered=delivered, rejected=done - delivered))
            self.get_logger().info(progress_line(done, delivered, goal.parts, report))

        with self.busy:
            self._warn_of_friction()
            start = self.get_clock().now()
            try:
                reports = self.feeder.run(goal.parts, goal.duration, on_report,
                                          cancel=lambda: goal_handle.is_cancel_requested)
                ok, message = True, ''
            except InputError as exc:
                reports, ok, message = [], False, str(exc)
            wall = (self.get_clock().now() - start).nanoseconds * 1e-9
        totals = feed_totals(reports, wall)
        message = message or totals.summary()
        (self.get_logger().info if ok else self.get_logger().error)(f'feed: {message}')
        settle_goal(goal_handle, ok and not goal_handle.is_cancel_requested, self, 'cell/feed',
                    message)
        return feed_result(totals, ok, message)

    def _warn_of_friction(self) -> None:
        """SHAPE+POSE recognizes and verifies as Rao 1993, Ch. 2 and Sec. 3.6 do, for
        frictionless jaws; say so when the stations' jaws have friction (the orienting plans
        are made for it)."""
        if self.params['mode'] != SHAPE_POSE:
            return
        try:
            mu = self.ports.friction()
        except StageFailure:
            return
        if mu > 0.0:
            self.get_logger().warning(
                f'the stations\' jaws have friction (contact_friction up to {mu:g}): plans are '
                'made for it, but recognition and the verifying two-axis grasp assume '
                'frictionless jaws, so some parts may be rejected as unrecognized or '
                'verification_mismatch')


def main(args=None) -> int:
    """Entry point of the ``cell_controller`` executable."""
    return main_of('cell_controller', CellControllerNode, args,
                   lambda: MultiThreadedExecutor(num_threads=6), doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
