"""Conversions of the nodes' messages and the small node helpers, without a ROS graph."""

import math

import numpy as np
import pytest
from geometry_msgs.msg import Point
from orienter_interfaces.action import RecognizePart
from orienter_interfaces.srv import CheckAdmissible
from visualization_msgs.msg import Marker

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.common import settle_goal
from orienter_nodes.nodes.conversions import (
    check_failure, fill_recognition_result, gripper_joints, image_msg, joint_state_msg,
    JOINT_NAMES, marker_array, pose2d_msg, pose_estimate_msg, quaternion_yaw, transform_msgs)
from orienter_nodes.planning.recognition import confirm_reading, Identification
from orienter_nodes.planning.recognition.tree import Candidate
from orienter_nodes.vision.blob import Blob
from orienter_nodes.vision.pose_id import PoseIdentification
from orienter_nodes.viz import scene as sc


def test_jaw_joint_states_put_each_jaw_at_half_the_width():
    msg = joint_state_msg(0.0123, stamp=None, jaw_frame=(0.7, 0.001, -0.002))
    assert list(msg.name) == list(JOINT_NAMES)
    assert list(msg.position) == [pytest.approx(0.00615)] * 2 + [0.7, 0.001, -0.002]


def test_a_gripper_view_reads_width_angle_and_offset_from_the_joint_states():
    msg = joint_state_msg(0.02, stamp=None, jaw_frame=(0.7, 0.001, -0.002))
    assert gripper_joints(msg) == (pytest.approx(0.02), 0.7, (0.001, -0.002))
    msg.position = [0.01, 0.01, float('nan'), 0.0, 0.0]
    assert gripper_joints(msg) is None
    msg.name, msg.position = ['left_jaw_joint', 'right_jaw_joint'], [0.01, 0.015]
    assert gripper_joints(msg) == (pytest.approx(0.025), 0.0, (0.0, 0.0))     # an older gripper
    msg.name = ['elbow']
    assert gripper_joints(msg) is None


def test_markers_carry_the_scene_in_the_cell_frame():
    view = sc.GripperView('gripper', (0.1, 0.0), width=0.02, angle=2.5,
                          outline=np.array([(0.0, 0.0), (0.02, 0.0), (0.0, 0.02)]),
                          pose=(0.1, 0.0, 1.0))
    scene = sc.build_scene([view])
    msg = marker_array(scene, None)
    assert msg.markers[0].action == Marker.DELETEALL
    assert [(m.ns, m.id) for m in msg.markers[1:]] == [(i.namespace, i.ident) for i in scene.items]
    assert {m.header.frame_id for m in msg.markers} == {'cell'}
    jaws = [m for m in msg.markers if m.ns == 'jaws']
    assert [m.type for m in jaws] == [Marker.CUBE] * 2
    assert quaternion_yaw(jaws[0].pose.orientation) == pytest.approx(2.5)
    outline = next(m for m in msg.markers if m.ns == 'part')
    assert outline.type == Marker.LINE_STRIP and len(outline.points) == 4
    frames = {t.child_frame_id: t for t in transform_msgs(scene, None)}
    assert quaternion_yaw(frames['gripper'].transform.rotation) == pytest.approx(2.5)
    assert frames['gripper/part'].transform.translation.x == 0.1


def test_pose2d_and_the_camera_frame_round_trip():
    pose = pose2d_msg(np.array([0.1, -0.2, 3.0]))
    assert (pose.x, pose.y, pose.theta) == (0.1, -0.2, 3.0)
    image = np.arange(12, dtype=np.uint8).reshape(3, 4)
    msg = image_msg(image, None, 'world')
    assert (msg.height, msg.width, msg.step, msg.encoding) == (3, 4, 4, 'mono8')
    assert bytes(msg.data) == image.tobytes() and msg.header.frame_id == 'world'


def test_a_pose_estimate_carries_the_identification_and_the_blob():
    ident = PoseIdentification(index=2, pose=(0.01, 0.02, 1.5), distance=1e-5, margin=3e-3,
                               mark=(0.0, 0.0))
    msg = pose_estimate_msg(ident, Blob(1.0, 2.0, 30, 90.5), Point(x=0.1), 6, None, 'world')
    assert (msg.pose.theta, msg.pose_index, msg.pose_count, msg.mark_pixels) == (1.5, 2, 6, 30)
    assert (msg.residual, msg.margin, msg.mark.x) == (1e-5, 3e-3, 0.1)


def test_a_refused_check_names_its_case():
    refused = check_failure(CheckAdmissible.Response(), 'goal is empty')
    assert (refused.success, refused.admissible, refused.refusal_case) == \
        (False, False, 'invalid_request')
    assert check_failure(CheckAdmissible.Response(), 'internal error: x').refusal_case == \
        'internal_error'
    assert check_failure(CheckAdmissible.Response(), 'x', 'no_substrate').refusal_case == \
        'no_substrate'


def _identification(*candidates):
    return Identification(candidates=tuple(candidates), widths=(0.02, 0.03),
                          rotations=(0.0, math.pi / 2), leaf=3)


def test_an_identified_part_fills_the_result_in_the_gripper_and_world_frames():
    ident = _identification(Candidate('house', 0.5, math.pi))
    result = fill_recognition_result(RecognizePart.Result(), ident, '', None, 3.0)
    assert result.success and result.identified and result.part == 'house'
    assert result.orientation_known and result.orientation == 0.5 and result.grasps == 2
    assert result.world_orientation == pytest.approx(3.5 - math.pi)
    assert result.message == "identified 'house' at 28.65 deg to the gripper (mod 180.0 deg)"


def test_indistinguishable_parts_are_listed_with_the_reason():
    ident = _identification(Candidate('a', 0.1, math.pi), Candidate('b', 0.2, math.pi))
    result = fill_recognition_result(RecognizePart.Result(), ident, 'true twins', None, 0.0)
    assert result.success and not result.identified and not result.orientation_known
    assert list(result.candidate_parts) == ['a', 'b']
    assert result.message == 'indistinguishable: a, b (true twins)'


def test_the_width_stream_confirms_a_reading_within_its_tolerance():
    assert confirm_reading(0.02, [0.05, 0.020004], 1e-5, required=True)
    assert not confirm_reading(0.02, [0.05, 0.0201], 1e-5, required=False)
    with pytest.raises(InputError, match='closest 0.0201 m'):
        confirm_reading(0.02, [0.05, 0.0201], 1e-5, required=True, stream='jaw_width')
    with pytest.raises(InputError, match='no jaw_width sample arrived'):
        confirm_reading(0.02, [], 1e-5, required=False, stream='jaw_width')


class _GoalHandle:
    def __init__(self, cancel_requested: bool) -> None:
        self.is_cancel_requested = cancel_requested
        self.state = None

    def succeed(self):
        self.state = 'succeeded'

    def canceled(self):
        self.state = 'canceled'

    def abort(self):
        self.state = 'aborted'


@pytest.mark.parametrize('succeeded, cancel_requested, state', [
    (True, False, 'succeeded'), (True, True, 'succeeded'),
    (False, True, 'canceled'), (False, False, 'aborted')])
def test_an_action_goal_ends_in_the_state_its_outcome_and_cancel_give(
        succeeded, cancel_requested, state):
    handle = _GoalHandle(cancel_requested)
    settle_goal(handle, succeeded)
    assert handle.state == state
