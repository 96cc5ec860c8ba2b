"""Integration: the camera node in its own process, over DDS.

The test process plays the simulator: it publishes the part's outline on /gripper/part_shape and
its ground-truth pose on /gripper/part_pose, the final poses of two-axis grasps from random starts
computed by the App. B core.  The camera must name the right pose in >= 99% of 200 frames with the
default noise (config/camera.yaml), and refuse what it cannot answer with a reason.
"""

import math
import pathlib
import time

import numpy as np
import pytest
import yaml

from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.registration import place_registration_mark
from orienter_nodes.planning.two_axis import grasp_two_axis, two_axis_poses

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.ros

CAMERA = NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                  ready_services=('/camera/set_mark', '/camera/capture'))
# Polygon points travel as float32; the simulator's part is exactly what the camera receives.
PART = np.asarray(random_convex_polygon(9, np.random.default_rng(12), radius=0.03),
                  dtype=np.float32).astype(float)
BETA, ALPHA = 0.3, math.pi / 2
TRIALS = 200
SYNC_TIMEOUT = 5.0        # s until the camera has the pose just published
CONFIG = yaml.safe_load((REPO_ROOT / 'config' / 'camera.yaml').read_text())['camera'][
    'ros__parameters']
PIXEL = CONFIG['field_of_view'] / CONFIG['width']      # m
MAX_RESIDUAL = CONFIG['max_residual']                  # m


@pytest.fixture(scope='module')
def camera(ros_node, start_nodes):
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.msg import PartShape
    from orienter_interfaces.srv import CapturePose, SetRegistrationMark
    from orienter_nodes.nodes import qos
    cell = start_nodes(CAMERA)

    class Sim:
        shape_pub = ros_node.create_publisher(PartShape, '/gripper/part_shape', qos.PART_SHAPE)
        pose_pub = ros_node.create_publisher(Pose2D, '/gripper/part_pose', 10)
        capture_client = ros_node.create_client(CapturePose, '/camera/capture')
        mark_client = ros_node.create_client(SetRegistrationMark, '/camera/set_mark')

        def capture(self):
            return call_service(ros_node, self.capture_client, CapturePose.Request())

        def set_mark(self, mark, poses):
            from geometry_msgs.msg import Point
            request = SetRegistrationMark.Request(
                mark=Point(x=float(mark[0]), y=float(mark[1])),
                poses=[Pose2D(x=float(x), y=float(y), theta=float(t)) for x, y, t in poses])
            return call_service(ros_node, self.mark_client, request)

        def publish_pose(self, pose):
            self.pose_pub.publish(Pose2D(x=float(pose[0]), y=float(pose[1]),
                                         theta=float(pose[2])))

        def capture_until(self, predicate):
            """Capture until ``predicate(response)``: the node has seen what was published."""
            deadline = time.monotonic() + SYNC_TIMEOUT
            while True:
                response = self.capture()
                if predicate(response) or time.monotonic() > deadline:
                    return response
                time.sleep(0.01)

        def capture_pose(self, pose):
            """Publish ``pose`` and capture the first frame rendered from it."""
            self.publish_pose(pose)
            return self.capture_until(lambda r: (r.rendered_pose.x, r.rendered_pose.y,
                                                 r.rendered_pose.theta) == tuple(pose))

    sim = Sim()
    sim.cell = cell
    return sim


@pytest.fixture(scope='module')
def grasp():
    """The two-axis grasp's poses and the optimal mark for them (Rao 1993, App. B, Sec. 3.6)."""
    g = two_axis_poses(PART, BETA, ALPHA)
    return g, place_registration_mark(PART, g.pose_array(), inset=CONFIG['mark_radius'])


def test_refusals_with_reasons_in_the_order_a_cell_comes_up(camera, grasp, ros_node):
    from orienter_nodes.nodes.conversions import part_msg
    g, placement = grasp
    response = camera.capture()
    assert not response.success and 'no outline' in response.message
    camera.shape_pub.publish(part_msg('rod', [(0.0, 0.0), (0.01, 0.0)]))   # ignored: 2 points
    time.sleep(0.3)
    assert 'no outline' in camera.capture().message
    camera.shape_pub.publish(part_msg('part', PART))
    response = camera.capture_until(lambda r: 'no outline' not in r.message)
    assert not response.success and 'no pose' in response.message, response.message
    poses = g.pose_array()
    camera.publish_pose(poses[0])
    response = camera.capture_until(lambda r: 'no pose' not in r.message)
    assert not response.success and 'no mark set' in response.message, response.message
    for mark, bad_poses, reason in [((float('nan'), 0.0), poses, 'mark.x'),
                                    (placement.point, [], 'no poses'),
                                    (placement.point, [(0.0, 0.0, 0.0)] * 65, '64'),
                                    (placement.point, [(0.0, float('inf'), 0.0)], 'poses[0]')]:
        response = camera.set_mark(mark, bad_poses)
        assert not response.success and reason in response.message, response.message
    assert camera.set_mark(placement.point, poses).success
    # The part outside the field of view: no mark in the image.
    response = camera.capture_pose((1.0, 0.0, 0.0))
    assert not response.success and 'no mark in the image' in response.message
    # The mark far from every expected image: no known pose within max_residual.
    response = camera.capture_pose(poses[0] + (0.01, 0.0, 0.0))
    assert not response.success and 'nearest expected' in response.message, response.message
    response = camera.capture_pose(poses[0])
    assert response.success, response.message
    assert response.estimate.pose_index == 0
    camera.cell.check()


def test_frames_are_published_as_image_mark_and_estimate(camera, grasp, ros_node):
    import rclpy
    from geometry_msgs.msg import PointStamped
    from orienter_interfaces.msg import PoseEstimate
    from sensor_msgs.msg import Image
    g, placement = grasp
    assert camera.set_mark(placement.point, g.pose_array()).success
    got = {'image': [], 'mark': [], 'estimate': []}
    subs = [ros_node.create_subscription(Image, '/camera/image', got['image'].append, 5),
            ros_node.create_subscription(PointStamped, '/camera/mark', got['mark'].append, 5),
            ros_node.create_subscription(PoseEstimate, '/camera/pose_estimate',
                                         got['estimate'].append, 5)]
    truth = g.pose_array()[1]
    assert camera.capture_pose(truth).success
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and not all(len(v) >= 3 for v in got.values()):
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    for sub in subs:
        ros_node.destroy_subscription(sub)
    image, mark, estimate = got['image'][-1], got['mark'][-1], got['estimate'][-1]
    assert (image.encoding, image.width, image.height, image.step) == ('mono8', 640, 480, 640)
    pixels = np.frombuffer(bytes(image.data), dtype=np.uint8).reshape(480, 640)
    expected = placement.mark_images[1]
    u, v = int(expected[0] / PIXEL + 320), int(240 - expected[1] / PIXEL)
    assert pixels[v, u] > 195 > np.median(pixels)                # the mark is bright there
    assert mark.header.frame_id == 'world' == estimate.header.frame_id
    # The printed mark lies fully on the part, and the centroid is sub-pixel accurate.
    assert math.dist((mark.point.x, mark.point.y), expected) < 0.25 * PIXEL
    assert math.dist((mark.point.x, mark.point.y), expected) < MAX_RESIDUAL
    assert estimate.residual == pytest.approx(math.dist((mark.point.x, mark.point.y), expected))
    assert estimate.pose_index == 1 and estimate.pose_count == len(g.poses)
    assert (estimate.pose.x, estimate.pose.y, estimate.pose.theta) == tuple(truth)
    assert estimate.margin >= placement.min_separation - 2 * estimate.residual


def test_pose_identified_in_99_percent_of_200_random_grasps(camera, grasp):
    g, placement = grasp
    assert camera.set_mark(placement.point, g.pose_array()).success
    rng = np.random.default_rng(2026)
    starts = rng.uniform(0.0, 2 * math.pi, TRIALS)
    finals = grasp_two_axis(PART, starts, BETA, ALPHA)
    right, residuals = 0, []
    for final in finals:
        response = camera.capture_pose(final)
        assert response.success, response.message
        shown = response.rendered_pose
        assert (shown.x, shown.y, shown.theta) == tuple(final)
        truth = g.index_of(final[2])
        est = response.estimate
        right += est.pose_index == truth
        residuals.append(est.residual)
    assert right >= 0.99 * TRIALS
    assert len(set(g.index_of(f[2]) for f in finals)) == len(g.poses)  # every pose was seen
    assert max(residuals) < MAX_RESIDUAL < 0.5 * placement.min_separation
    assert max(residuals) < 0.25 * PIXEL
    camera.cell.check()
