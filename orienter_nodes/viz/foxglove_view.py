"""The cell's scene streamed live to Foxglove, with no ROS on the viewer's side.

``FoxgloveStream`` runs a Foxglove WebSocket server (foxglove-sdk; its subprotocol
``foxglove.sdk.v1`` is the successor of ``foxglove.websocket.v1``, with the same operations and
message frames, and the Foxglove app speaks it) and logs on it the scene of ``viz.scene`` as a
``foxglove.SceneUpdate`` (topic ``/cell/scene``), its frames as ``foxglove.FrameTransforms``
(``/cell/transforms``) and any key topic as JSON.  In Foxglove: Open connection ->
Foxglove WebSocket -> ``ws://localhost:PORT``, then a 3D panel with display frame ``cell``.
"""

from __future__ import annotations

import math
import time

import foxglove
from foxglove import messages as fm
from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel

from orienter_nodes.viz import scene as sc

SCENE_TOPIC = '/cell/scene'
PRIMITIVES = ('arrows', 'cubes', 'cylinders', 'lines', 'triangles', 'texts')
TRANSFORMS_TOPIC = '/cell/transforms'


def _colour(c: sc.Colour) -> fm.Color:
    return fm.Color(r=c.r, g=c.g, b=c.b, a=c.a)


def _pose(position: sc.Point, yaw: float = 0.0) -> fm.Pose:
    return fm.Pose(position=fm.Vector3(x=position[0], y=position[1], z=position[2]),
                   orientation=fm.Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2)))


def _points(item: sc.SceneItem) -> list[fm.Point3]:
    return [fm.Point3(x=x, y=y, z=z) for x, y, z in item.points]


def _add(entity: dict[str, list], item: sc.SceneItem) -> None:
    """Append ``item`` to the primitive list of its kind (the ``SceneEntity`` field)."""
    colour = _colour(item.colour)
    if item.kind in (sc.LINE_STRIP, sc.LINE_LIST):
        kind = fm.LinePrimitiveLineType.LineStrip if item.kind == sc.LINE_STRIP \
            else fm.LinePrimitiveLineType.LineList
        entity['lines'].append(fm.LinePrimitive(type=kind, pose=_pose((0.0, 0.0, 0.0)),
                                             thickness=item.size[0], points=_points(item),
                                             color=colour))
    elif item.kind == sc.CUBE:
        entity['cubes'].append(fm.CubePrimitive(pose=_pose(item.position, item.yaw),
                                             size=fm.Vector3(x=item.size[0], y=item.size[1],
                                                             z=item.size[2]), color=colour))
    elif item.kind == sc.CYLINDER:
        entity['cylinders'].append(fm.CylinderPrimitive(
            pose=_pose(item.position, item.yaw), bottom_scale=1.0, top_scale=1.0,
            size=fm.Vector3(x=item.size[0], y=item.size[1], z=item.size[2]), color=colour))
    elif item.kind == sc.TEXT:
        entity['texts'].append(fm.TextPrimitive(pose=_pose(item.position), billboard=True,
                                             font_size=item.size[2], color=colour,
                                             text=item.text))
    elif item.kind == sc.ARROW:
        (x0, y0, z0), (x1, y1, _) = item.points
        length = math.hypot(x1 - x0, y1 - y0)
        entity['arrows'].append(fm.ArrowPrimitive(
            pose=_pose((x0, y0, z0), math.atan2(y1 - y0, x1 - x0)),
            shaft_length=0.7 * length, shaft_diameter=item.size[0], head_length=0.3 * length,
            head_diameter=item.size[1], color=colour))
    elif item.kind == sc.TRIANGLE_LIST:
        entity['triangles'].append(fm.TriangleListPrimitive(pose=_pose((0.0, 0.0, 0.0)),
                                                         points=_points(item), color=colour))


def scene_update(scene: sc.Scene, stamp_ns: int) -> fm.SceneUpdate:
    """The scene as one ``SceneUpdate``: one entity per namespace, in ``CELL_FRAME``; every
    entity replaces the one of the same id, and the namespaces now empty are deleted."""
    timestamp = fm.Timestamp(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
    primitives: dict[str, dict[str, list]] = {}
    for item in scene.items:
        _add(primitives.setdefault(item.namespace, {kind: [] for kind in PRIMITIVES}), item)
    entities = [fm.SceneEntity(timestamp=timestamp, frame_id=sc.CELL_FRAME, id=ns, **lists)
                for ns, lists in primitives.items()]
    deletions = [fm.SceneEntityDeletion(timestamp=timestamp, id=ns,
                                        type=fm.SceneEntityDeletionType.MatchingId)
                 for ns in NAMESPACES if ns not in primitives]
    return fm.SceneUpdate(deletions=deletions, entities=entities)


def frame_transforms(scene: sc.Scene, stamp_ns: int) -> fm.FrameTransforms:
    """The scene's frames as ``FrameTransforms``."""
    timestamp = fm.Timestamp(stamp_ns // 1_000_000_000, stamp_ns % 1_000_000_000)
    return fm.FrameTransforms(transforms=[
        fm.FrameTransform(timestamp=timestamp, parent_frame_id=f.parent, child_frame_id=f.child,
                          translation=fm.Vector3(x=f.x, y=f.y, z=0.0),
                          rotation=fm.Quaternion(z=math.sin(f.yaw / 2), w=math.cos(f.yaw / 2)))
        for f in scene.frames])


NAMESPACES = ('part', 'jaws', 'jaw_width', 'gripper_angle', 'camera_field', 'camera_mark',
              'belt', 'stations', 'station_names', 'belt_part', 'part_report', 'hex_modules',
              'hex_goal', 'hex_caption')
"""Every namespace ``viz.scene`` draws (an entity that disappears is deleted by name)."""


class FoxgloveStream:
    """A Foxglove WebSocket server on ``host``:``port`` (0: any free port, see ``port``) with
    its own SDK context, so two streams in one process never share a channel."""

    def __init__(self, host: str = '127.0.0.1', port: int = 8765,
                 name: str = 'orienter cell') -> None:
        self.context = foxglove.Context()
        self.server = foxglove.start_server(name=name, host=host, port=port,
                                            context=self.context)
        self.scene_channel = SceneUpdateChannel(SCENE_TOPIC, context=self.context)
        self.transforms_channel = FrameTransformsChannel(TRANSFORMS_TOPIC, context=self.context)
        self.channels: dict[str, foxglove.Channel] = {}

    @property
    def port(self) -> int:
        """The port the server listens on."""
        return self.server.port

    def send_scene(self, scene: sc.Scene, stamp_ns: int | None = None) -> None:
        """Log the scene and its frames now."""
        stamp = time.time_ns() if stamp_ns is None else stamp_ns
        self.scene_channel.log(scene_update(scene, stamp), log_time=stamp)
        self.transforms_channel.log(frame_transforms(scene, stamp), log_time=stamp)

    def send(self, topic: str, message: dict) -> None:
        """Log a key topic's message as JSON on a channel of the same name."""
        if topic not in self.channels:
            self.channels[topic] = foxglove.Channel(topic, context=self.context)
        self.channels[topic].log(message)

    def close(self) -> None:
        """Stop the server."""
        self.server.stop()
