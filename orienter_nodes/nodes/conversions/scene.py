"""The viewer's scene (``viz.scene``) as ROS messages: a ``visualization_msgs/MarkerArray`` and
one ``geometry_msgs/TransformStamped`` per frame; and the joint states a gripper view reads."""

from __future__ import annotations

import math

from geometry_msgs.msg import Point, Pose, Quaternion, TransformStamped, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from orienter_nodes.nodes.conversions.sensors import JOINT_NAMES
from orienter_nodes.swarm.lattice import cartesian
from orienter_nodes.viz import scene as sc

MARKER_TYPES = {sc.LINE_STRIP: Marker.LINE_STRIP, sc.LINE_LIST: Marker.LINE_LIST,
                sc.CUBE: Marker.CUBE, sc.CYLINDER: Marker.CYLINDER, sc.ARROW: Marker.ARROW,
                sc.TEXT: Marker.TEXT_VIEW_FACING, sc.TRIANGLE_LIST: Marker.TRIANGLE_LIST}
"""Scene item kind -> ``Marker`` type."""


def yaw_quaternion(yaw: float) -> Quaternion:
    """The rotation by ``yaw`` (rad) about z."""
    return Quaternion(z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def quaternion_yaw(q) -> float:
    """The yaw (rad) of a rotation about z given as a quaternion."""
    return 2.0 * math.atan2(q.z, q.w)


def marker_msg(item: sc.SceneItem, header: Header) -> Marker:
    """One ``Marker`` (action ADD) from a scene item, in the header's frame."""
    marker = Marker(header=header, ns=item.namespace, id=item.ident,
                    type=MARKER_TYPES[item.kind], action=Marker.ADD, text=item.text)
    marker.pose = Pose(position=Point(x=item.position[0], y=item.position[1],
                                      z=item.position[2]), orientation=yaw_quaternion(item.yaw))
    marker.scale = Vector3(x=item.size[0], y=item.size[1], z=item.size[2])
    c = item.colour
    marker.color = ColorRGBA(r=c.r, g=c.g, b=c.b, a=c.a)
    marker.points = [Point(x=x, y=y, z=z) for x, y, z in item.points]
    return marker


def marker_array(scene: sc.Scene, stamp) -> MarkerArray:
    """The whole scene: a DELETEALL first (items that are gone disappear), then every item."""
    header = Header(stamp=stamp, frame_id=sc.CELL_FRAME)
    return MarkerArray(markers=[Marker(header=header, action=Marker.DELETEALL)]
                       + [marker_msg(item, header) for item in scene.items])


def transform_msgs(scene: sc.Scene, stamp) -> list[TransformStamped]:
    """Each frame of the scene as a ``TransformStamped`` (what tf2 would broadcast)."""
    out = []
    for frame in scene.frames:
        msg = TransformStamped(header=Header(stamp=stamp, frame_id=frame.parent),
                               child_frame_id=frame.child)
        msg.transform.translation = Vector3(x=float(frame.x), y=float(frame.y))
        msg.transform.rotation = yaw_quaternion(frame.yaw)
        out.append(msg)
    return out


def gripper_joints(msg) -> tuple[float, float, tuple[float, float]] | None:
    """(jaw width m, gripper angle rad, jaw pair offset (x, y) m) from a gripper's
    ``JointState``; None when it lacks the jaw joints or a position is not finite; a joint it
    does not report is at 0."""
    position = dict(zip(msg.name, msg.position))
    left, right, rotation, x, y = JOINT_NAMES
    if left not in position or right not in position or not all(
            math.isfinite(position.get(j, 0.0)) for j in JOINT_NAMES):
        return None
    return (position[left] + position[right], position.get(rotation, 0.0),
            (position.get(x, 0.0), position.get(y, 0.0)))


def lattice_centre(cell, radius: float) -> tuple[float, float]:
    """Centre (m, lattice frame) of a ``HexCell`` drawn with hexagons of circumradius
    ``radius``."""
    return cartesian((int(cell.x), int(cell.y)), radius)
