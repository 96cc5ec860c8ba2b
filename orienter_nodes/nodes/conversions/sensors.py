"""What the simulated sensors publish: jaw joint states, part poses, camera frames, estimates."""

from __future__ import annotations

import array

from geometry_msgs.msg import Point, Pose2D
import numpy as np
from orienter_interfaces.msg import PoseEstimate
from sensor_msgs.msg import Image, JointState
from std_msgs.msg import Header

#: The gripper's joints ("Simulated gripper" in the README): two prismatic jaw joints, each at
#: half the jaw width (m); the revolute joint that turns the gripper to its angle beta (rad);
#: two prismatic joints, the point midway between the jaw faces relative to the gripper's home
#: centre along world x and y (m: the pair floats along its axis, a push-grasp moves it).
JOINT_NAMES = ('left_jaw_joint', 'right_jaw_joint', 'gripper_rotation_joint', 'gripper_x_joint',
               'gripper_y_joint')


def pose2d_msg(pose) -> Pose2D:
    """``geometry_msgs/Pose2D`` from a (x, y, psi) pose (m, m, rad)."""
    return Pose2D(x=float(pose[0]), y=float(pose[1]), theta=float(pose[2]))


def joint_state_msg(width: float, stamp, jaw_frame=(0.0, 0.0, 0.0)) -> JointState:
    """``sensor_msgs/JointState`` of the jaws ``width`` (m) apart in the jaw frame
    (beta rad, x m, y m) of ``LiveGripper.jaw_frame``."""
    half = float(width) / 2
    return JointState(header=Header(stamp=stamp), name=list(JOINT_NAMES),
                      position=[half, half, *(float(v) for v in jaw_frame)])


def image_msg(image: np.ndarray, stamp, frame_id: str) -> Image:
    """``sensor_msgs/Image`` (mono8) from an 8-bit (rows, columns) array."""
    msg = Image(header=Header(stamp=stamp, frame_id=frame_id), height=image.shape[0],
                width=image.shape[1], encoding='mono8', is_bigendian=0, step=image.shape[1])
    msg.data = array.array('B', image.tobytes())
    return msg


def pose_estimate_msg(ident, blob, mark: Point, pose_count: int, stamp,
                      frame_id: str) -> PoseEstimate:
    """``PoseEstimate`` from ``vision.pose_id.identify_pose``'s answer and the mark's blob."""
    return PoseEstimate(
        header=Header(stamp=stamp, frame_id=frame_id), pose=pose2d_msg(ident.pose),
        pose_index=ident.index, margin=float(ident.margin), residual=float(ident.distance),
        mark=mark, pose_count=pose_count, mark_pixels=blob.pixels,
        mark_contrast=float(blob.contrast))
