"""Node ``camera``: a synthetic overhead camera that reads the registration mark.

Each frame is rendered from the simulator's ground truth (the placed part's outline and its
current pose) by ``vision.render.render_part``; the mark is found by ``vision.blob.find_mark``
(sub-pixel centroid) and assigned to the nearest of the k known poses by
``vision.pose_id.identify_pose`` (Rao 1993, Sec. 3.6, App. B).  The node only converts messages.

Interfaces: the rows of node ``camera`` in the README's "Interfaces" table (it subscribes to the
gripper's ``/gripper/part_shape`` and ``/gripper/part_pose``, publishes and serves under
``camera/``; QoS from ``nodes.qos``).  It publishes one frame, mark and estimate at ``rate`` Hz
while a part is present and once per ``camera/capture``; an estimate only when a known pose is
within ``max_residual``.
"""

from __future__ import annotations

import math

from geometry_msgs.msg import Point, PointStamped, Pose2D
from orienter_interfaces.msg import PartShape, PoseEstimate
from orienter_interfaces.srv import CapturePose, SetRegistrationMark
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import Image
from std_msgs.msg import Header

from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import (
    check_finite, declare_parameters, fail, guarded, health_of, Param)
from orienter_nodes.nodes.executable import spin_node
from orienter_nodes.nodes.conversions import (
    drawn_outline, image_msg, pose2d_msg, pose_estimate_msg, poses_from_msgs)
from orienter_nodes.vision.blob import find_mark
from orienter_nodes.vision.pose_id import identify_pose
from orienter_nodes.vision.render import CameraModel, render_part, RenderSettings

PARAMS = (
    Param('width', 640, 'Image width, pixels.', 8, 4096),
    Param('height', 480, 'Image height, pixels.', 8, 4096),
    Param('field_of_view', 0.32, 'Width of the imaged world strip, m (square pixels).',
          1e-4, 100.0),
    Param('centre_x', 0.0, 'World x of the image centre, m.'),
    Param('centre_y', 0.0, 'World y of the image centre, m.'),
    Param('pixel_noise', 3.0, 'Additive Gaussian pixel noise, grey levels (sigma).',
          0.0, 100.0),
    Param('blur', 1.0, 'Gaussian blur sigma, pixels (0 = none).', 0.0, 20.0),
    Param('supersampling', 4, 'Sample lines per pixel row when rendering.', 1, 16),
    Param('mark_radius', 0.002, 'Radius of the painted registration mark, m.', 1e-6, 1.0),
    Param('background_level', 40.0, 'Grey level of the table.', 0.0, 255.0),
    Param('part_level', 140.0, 'Grey level of the part.', 0.0, 255.0),
    Param('mark_level', 250.0, 'Grey level of the mark.', 0.0, 255.0),
    Param('rate', 30.0, 'Frames per second published while a part is present (0 = only on '
          'capture).', 0.0, 1000.0),
    Param('seed', 0, 'Seed of the pixel-noise generator (deterministic frames).', 0, 2**31 - 1),
    Param('max_residual', 0.0005, 'Largest distance (m) between the observed mark and the '
          'nearest expected mark image for an estimate.', 0.0, 10.0),
    Param('max_poses', 64, 'Largest number of known poses camera/set_mark accepts.', 1, 4096),
    Param('max_outline_points', 1000, 'Largest part outline (points) accepted.', 3, 100_000),
    Param('publish_image', True, 'Publish every frame on camera/image.'),
    Param('frame_id', 'world', 'frame_id of the published headers (the world frame).'),
)


class CameraNode(Node):
    """Renders, detects and identifies; all vision happens in ``orienter_nodes.vision``."""

    def __init__(self, **kwargs) -> None:
        super().__init__('camera', **kwargs)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self.camera = CameraModel(p['width'], p['height'], p['field_of_view'],
                                  (p['centre_x'], p['centre_y']))
        self.settings = RenderSettings(
            background=p['background_level'], part_level=p['part_level'],
            mark_level=p['mark_level'], mark_radius=p['mark_radius'],
            noise_sigma=p['pixel_noise'], blur_sigma=p['blur'],
            supersampling=p['supersampling'])
        self.rng = np.random.default_rng(p['seed'])
        self.outline: np.ndarray | None = None
        self.part_name = ''
        self.pose: tuple[float, float, float] | None = None
        self.mark: tuple[float, float] | None = None
        self.poses: np.ndarray | None = None
        self.create_subscription(PartShape, '/gripper/part_shape', self._on_shape, qos.PART_SHAPE)
        self.create_subscription(Pose2D, '/gripper/part_pose', self._on_pose, qos.PART_POSE)
        self.image_pub = self.create_publisher(Image, 'camera/image', qos.CAMERA_OUTPUT)
        self.mark_pub = self.create_publisher(PointStamped, 'camera/mark', qos.CAMERA_OUTPUT)
        self.estimate_pub = self.create_publisher(PoseEstimate, 'camera/pose_estimate',
                                                  qos.CAMERA_OUTPUT)
        self.image_pub = health_of(self).watch(None, self.image_pub)   # frames only with a part
        self.set_mark_srv = self.create_service(SetRegistrationMark, 'camera/set_mark',
                                                self._on_set_mark, qos_profile=qos.SERVICE_QOS)
        self.capture_srv = self.create_service(CapturePose, 'camera/capture', self._on_capture,
                                               qos_profile=qos.SERVICE_QOS)
        if p['rate'] > 0:
            self.timer = self.create_timer(1.0 / p['rate'], self._on_timer)
        self.get_logger().info(
            f"camera ready: {p['width']}x{p['height']} px over {p['field_of_view']:g} m, "
            f"noise {p['pixel_noise']:g}, blur {p['blur']:g} px, {p['rate']:g} Hz")

    # ---- inputs ---------------------------------------------------------------------------

    def _on_shape(self, msg: PartShape) -> None:
        try:
            pts = drawn_outline(msg, f"outline of part '{msg.name}'",
                                self.params['max_outline_points'])
            if len(pts) < 3 or not np.all(np.isfinite(pts)):
                raise InputError(f"the outline of part '{msg.name}' needs at least 3 finite "
                                 f'points; got {len(pts)}')
        except InputError as exc:
            self.get_logger().warning(f'ignoring part shape: {exc}')
            return
        self.outline, self.part_name = pts, msg.name
        self.get_logger().info(f"part '{msg.name}' with {len(pts)} outline points")

    def _on_pose(self, msg: Pose2D) -> None:
        pose = (msg.x, msg.y, msg.theta)
        if not all(math.isfinite(q) for q in pose):
            self.get_logger().warning(f'ignoring non-finite part pose {pose}')
            return
        self.pose = pose

    @guarded(fail)
    def _on_set_mark(self, request, response):
        mark = (check_finite(request.mark.x, 'mark.x'), check_finite(request.mark.y, 'mark.y'))
        poses = poses_from_msgs(request.poses, self.params['max_poses'], 'max_poses')
        if len(poses) == 0:
            raise InputError('no poses given; the camera needs the k >= 1 known poses to tell '
                             'apart')
        self.mark, self.poses = mark, poses
        response.success = True
        response.message = (f'looking for the mark at ({mark[0]:.6g}, {mark[1]:.6g}) m among '
                            f'{len(poses)} poses')
        self.get_logger().info(response.message)
        return response

    # ---- frames ---------------------------------------------------------------------------

    def frame(self) -> PoseEstimate:
        """Render, publish and identify one frame; return the estimate (InputError says why
        there is none)."""
        if self.outline is None:
            raise InputError('no part: no outline received on /gripper/part_shape yet')
        if self.pose is None:
            raise InputError('no part: no pose received on /gripper/part_pose yet')
        if self.mark is None or self.poses is None:
            raise InputError('no mark set: call camera/set_mark with the mark and the poses')
        pose = self.pose
        image = render_part(self.outline, pose, self.mark, camera=self.camera,
                            settings=self.settings, rng=self.rng)
        stamp, frame_id = self.get_clock().now().to_msg(), self.params['frame_id']
        if self.params['publish_image']:
            self.image_pub.publish(image_msg(image, stamp, frame_id))
        blob = find_mark(image, self.settings.mark_threshold,
                         blur_sigma=self.settings.blur_sigma)
        world = self.camera.image_to_world([[blob.u, blob.v]])[0]
        mark = Point(x=float(world[0]), y=float(world[1]), z=0.0)
        self.mark_pub.publish(PointStamped(header=Header(stamp=stamp, frame_id=frame_id),
                                           point=mark))
        ident = identify_pose(world, self.poses, self.mark,
                              max_residual=self.params['max_residual'])
        estimate = pose_estimate_msg(ident, blob, mark, len(self.poses), stamp, frame_id)
        self.estimate_pub.publish(estimate)
        return estimate

    def _on_timer(self) -> None:
        if self.outline is None or self.pose is None or self.mark is None:
            return
        try:
            self.frame()
        except InputError as exc:
            self.get_logger().warning(f'frame without estimate: {exc}',
                                      throttle_duration_sec=5.0)

    @guarded(fail)
    def _on_capture(self, request, response):
        if self.pose is not None:        # also on a refusal: which pose the frame showed
            response.rendered_pose = pose2d_msg(self.pose)
        estimate = self.frame()
        response.success = True
        response.estimate = estimate
        response.message = (f'pose {estimate.pose_index} of {estimate.pose_count}: residual '
                            f'{estimate.residual:.3g} m, margin {estimate.margin:.3g} m')
        return response


def main(args=None) -> int:
    """Entry point of the ``camera`` executable."""
    return spin_node(CameraNode, args, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
