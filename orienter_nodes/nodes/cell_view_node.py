"""Node ``cell_view``: the cell's scene for RViz and Foxglove, from what the cell publishes.

Subscribes each gripper's ``joint_states`` (jaw width, gripper angle), ``part_shape`` and
``part_pose``, each camera's ``<camera>/mark``, the belt's ``belt/arrivals`` and
``belt/handovers``, ``cell/part_reports`` and the swarm's ``hex/assignment``, ``hex/round`` and
each module's ``hex/module_<id>/sensing``; at ``publish_rate`` it publishes the scene
(``viz.scene``, frame ``cell``) as a ``visualization_msgs/MarkerArray`` on ``cell/markers``, its
frames as ``geometry_msgs/TransformStamped`` on ``cell/transforms`` and, with ``foxglove_port``,
to Foxglove (``viz.foxglove_view``).  A node of its own, as ``robot_state_publisher`` is: the
working nodes pay nothing for the view.
"""

from __future__ import annotations

import contextlib
import threading

from geometry_msgs.msg import PointStamped, Pose2D, TransformStamped
from orienter_interfaces.msg import (BeltEvent, ModuleSensing, PartReport, PartShape,
                                     SwarmAssignment, SwarmRound)
from rclpy.node import Node
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from orienter_nodes.cell.belt import in_line
from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.cell_view_params import PARAMS
from orienter_nodes.nodes.common import declare_parameters
from orienter_nodes.nodes.diagnostics import health_of
from orienter_nodes.nodes.conversions import (
    arrival_from_msg, drawn_outline, gripper_joints, lattice_centre, marker_array, pose_tuple,
    transform_msgs)
from orienter_nodes.nodes.executable import main_of
from orienter_nodes.viz import scene as sc
from orienter_nodes.viz.foxglove_view import FoxgloveStream

class CellViewNode(Node):
    """Keeps the scene's state from the cell's topics and publishes it as markers."""

    def __init__(self, **kwargs) -> None:
        super().__init__('cell_view', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        names = list(p['grippers'])
        self.lock = threading.Lock()
        self.grippers = sc.gripper_views(names, p['gripper_centres_x'], p['gripper_centres_y'],
                                         p['jaw_length'], p['jaw_thickness'])
        self.cameras = sc.camera_views(p['cameras'], p['camera_centres_x'],
                                       p['camera_centres_y'], p['camera_fields_of_view'],
                                       p['camera_aspects'])
        layout = in_line(len(p['belt_stations']), p['station_pitch'])
        self.belt = sc.BeltView(layout.sensing_spot, layout.stations,
                                [s.strip('/') for s in p['belt_stations']])
        self.lattice = sc.LatticeView((p['lattice_origin_x'], p['lattice_origin_y']),
                                      p['hex_radius'])
        self.run, self.module_subs = None, []
        for view, ns in zip(self.grippers, names):
            self._gripper_topics(view, ns.rstrip('/'))
        for view, ns in zip(self.cameras, p['cameras']):
            self.create_subscription(PointStamped, f"{ns.rstrip('/')}/mark",
                                     lambda msg, view=view: self._on_mark(view, msg),
                                     qos.CAMERA_OUTPUT)
        for topic in ('belt/arrivals', 'belt/handovers'):
            self.create_subscription(BeltEvent, topic, self._on_belt, qos.BELT_EVENTS)
        self.create_subscription(PartReport, 'cell/part_reports', self._on_report,
                                 qos.PART_REPORTS)
        self.create_subscription(SwarmAssignment, 'hex/assignment', self._on_assignment,
                                 qos.SWARM_ASSIGNMENT)
        self.create_subscription(SwarmRound, 'hex/round', self._on_round, qos.SWARM_TICK)
        self.markers = health_of(self).watch(p['publish_rate'], self.create_publisher(
            MarkerArray, 'cell/markers', qos.SCENE))        # /diagnostics: rate vs target
        self.transforms = self.create_publisher(TransformStamped, 'cell/transforms',
                                                qos.SCENE_TRANSFORMS)
        self.foxglove = FoxgloveStream(p['foxglove_host'], p['foxglove_port']) \
            if p['foxglove_port'] else None
        self.create_timer(1.0 / p['publish_rate'], self._publish)
        where = f', Foxglove on ws://{p["foxglove_host"]}:{self.foxglove.port}' \
            if self.foxglove else ''
        self.get_logger().info(f'cell_view ready: cell/markers, {len(names)} gripper(s){where}')

    def destroy_node(self) -> None:
        if getattr(self, 'foxglove', None) is not None:
            self.foxglove.close()
        super().destroy_node()

    def _gripper_topics(self, view: sc.GripperView, ns: str) -> None:
        def joints(msg):
            reading = gripper_joints(msg)
            if reading is not None:
                with self.lock:
                    view.width, view.angle, view.offset = reading

        def shape(msg):
            try:
                outline = drawn_outline(msg, 'part outline', self.params['max_outline_points'])
            except InputError as exc:
                self.get_logger().warning(f'{ns}/part_shape not drawn: {exc}')
                return
            with self.lock:
                view.outline = outline

        def pose(msg):
            with self.lock, contextlib.suppress(InputError):    # a non-finite pose is skipped
                view.pose = pose_tuple(msg)

        self.create_subscription(JointState, f'{ns}/joint_states', joints, qos.JAW_WIDTH)
        self.create_subscription(PartShape, f'{ns}/part_shape', shape, qos.PART_SHAPE)
        self.create_subscription(Pose2D, f'{ns}/part_pose', pose, qos.PART_POSE)

    def _on_mark(self, view: sc.CameraView, msg: PointStamped) -> None:
        view.mark = (msg.point.x, msg.point.y)              # one assignment: atomic

    def _on_belt(self, msg: BeltEvent) -> None:
        if msg.event != BeltEvent.ARRIVAL:
            with self.lock:
                if self.belt.arrival is not None and self.belt.arrival[0] == msg.part_id:
                    self.belt.arrival = None        # it left the sensing spot
            return
        try:
            arrival = arrival_from_msg(msg, self.params['max_outline_points'])
        except InputError as exc:
            self.get_logger().warning(f'belt part {msg.part_id} not drawn: {exc}')
            return
        with self.lock:
            self.belt.arrival = (msg.part_id, arrival.outline, arrival.pose)

    def _on_report(self, msg: PartReport) -> None:
        self.belt.last_report = (f'part {msg.part_id} ({msg.true_part}): {msg.outcome}'
                                 + (f', {msg.reason}' if msg.reason else ''))

    def _on_assignment(self, msg: SwarmAssignment) -> None:
        for sub in self.module_subs:
            self.destroy_subscription(sub)
        n = min(msg.n, self.params['max_modules'])
        radius = self.params['hex_radius']
        with self.lock:
            self.run = msg.run
            self.lattice.modules = {}
            self.lattice.goal = [lattice_centre(c, radius) for c in msg.goal[:n]]   # bounded
            self.lattice.caption = f'swarm run {msg.run}: {msg.n} modules, {msg.heuristic}'
        self.module_subs = [self.create_subscription(
            ModuleSensing, f'hex/module_{k}/sensing',
            lambda m, k=k: self._on_sensing(k, m), qos.SWARM_SENSING) for k in range(n)]

    def _on_sensing(self, module: int, msg: ModuleSensing) -> None:
        with self.lock:
            if msg.run == self.run:
                self.lattice.modules[module] = lattice_centre(msg.cell, self.params['hex_radius'])

    def _on_round(self, msg: SwarmRound) -> None:
        if msg.run == self.run:
            self.lattice.caption = (f'swarm run {msg.run}: {msg.n} modules, round {msg.round}, '
                                    f'{msg.moves} moves')

    def _publish(self) -> None:
        with self.lock:
            lattice = self.lattice if self.lattice.modules or self.lattice.goal else None
            scene = sc.build_scene(self.grippers, self.cameras, self.belt, lattice)
        stamp = self.get_clock().now()
        self.markers.publish(marker_array(scene, stamp.to_msg()))
        for msg in transform_msgs(scene, stamp.to_msg()):
            self.transforms.publish(msg)
        if self.foxglove is not None:
            self.foxglove.send_scene(scene, stamp.nanoseconds)
            for topic, values in sc.key_topics(self.grippers, self.belt, self.lattice).items():
                self.foxglove.send(topic, values)


def main(args=None) -> int:
    """Entry point of the ``cell_view`` executable."""
    return main_of('cell_view', CellViewNode, args, None, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
