"""Node ``hull_sensor``: reads the convex hull of every part arriving on the belt.

Subscribes ``belt/arrivals`` (``BeltEvent``), renders the part from above with pixel noise and
blur, extracts the extreme points of its convex hull from the image alone and publishes them on
``hull_sensor/hulls`` (``SensedHull``: a ``PartShape`` in the world frame, m), or
``success: false`` with the reason.  It never reports the part's orientation (Rao 1993,
Sec. 3.1, Fig. 3.2, sensor S).  The rendering and the extraction are the ROS-free
``orienter_nodes.cell.hull_sensing`` over ``orienter_nodes.vision.render``.
"""

from __future__ import annotations


import numpy as np
from orienter_interfaces.msg import BeltEvent, SensedHull
from rclpy.node import Node

from orienter_nodes.cell.hull_sensing import HullSensor
from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, Param
from orienter_nodes.nodes.conversions import arrival_from_msg, part_msg
from orienter_nodes.nodes.executable import main_of
from orienter_nodes.vision.render import CameraModel, RenderSettings

PARAMS = (
    Param('width', 640, 'Image width, pixels.', 8, 4096),
    Param('height', 480, 'Image height, pixels.', 8, 4096),
    Param('field_of_view', 0.1, 'Width of the imaged strip, m.', 1e-4, 100.0),
    Param('centre_x', 0.0, 'World x of the image centre (the sensing spot), m.'),
    Param('centre_y', 0.0, 'World y of the image centre, m.'),
    Param('pixel_noise', 3.0, 'Gaussian pixel noise, grey levels (sigma).', 0.0, 100.0),
    Param('blur', 0.7, 'Gaussian blur, pixels (sigma).', 0.0, 20.0),
    Param('supersampling', 4, 'Sample lines per pixel row.', 1, 16),
    Param('simplify_tolerance', 0.6, 'Hull vertices this close (pixels) to their neighbours\' '
          'chord are dropped.', 0.0, 20.0),
    Param('corner_length', 6.0, 'Hull edges shorter than this (pixels) are a rounded corner.',
          0.0, 100.0),
    Param('max_vertices', 64, 'Most vertices of a measured hull.', 3, 1024),
    Param('max_outline_points', 1000, 'Most outline points of an arriving part.', 3, 100_000),
    Param('seed', 0, 'Seed of the pixel noise.', 0, 2**31 - 1),
)


class HullSensorNode(Node):
    """Publishes one ``SensedHull`` per arrival."""

    def __init__(self, **kwargs) -> None:
        super().__init__('hull_sensor', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        self.sensor = HullSensor(
            CameraModel(p['width'], p['height'], p['field_of_view'],
                        (p['centre_x'], p['centre_y'])),
            RenderSettings(noise_sigma=p['pixel_noise'], blur_sigma=p['blur'],
                           supersampling=p['supersampling']),
            p['simplify_tolerance'], p['corner_length'], p['max_vertices'])
        self.rng = np.random.default_rng(p['seed'])
        self.pub = self.create_publisher(SensedHull, 'hull_sensor/hulls', qos.SENSED_HULLS)
        self.create_subscription(BeltEvent, 'belt/arrivals', self._on_arrival, qos.BELT_EVENTS)
        self.get_logger().info(f'hull_sensor ready: {p["width"]} x {p["height"]} px over '
                               f'{p["field_of_view"]:g} m, noise {p["pixel_noise"]:g}')

    def _on_arrival(self, msg: BeltEvent) -> None:
        out = SensedHull(part_id=msg.part_id, pixel_size=self.sensor.camera.pixel_size)
        out.header.stamp = self.get_clock().now().to_msg()
        out.header.frame_id = 'world'
        try:
            arrival = arrival_from_msg(msg, self.params['max_outline_points'])
            hull = self.sensor.measure(arrival.outline, arrival.pose, self.rng)
            out.shape = part_msg('', hull)
            out.success = True
            out.message = f'{len(hull)} extreme points'
        except InputError as exc:
            out.success, out.message = False, str(exc)
            self.get_logger().warning(f'part {msg.part_id}: {exc}')
        except Exception as exc:  # noqa: B902 - a node must never die on one part
            out.success, out.message = False, f'internal error: {type(exc).__name__}: {exc}'
            self.get_logger().error(f'part {msg.part_id}: {out.message}')
        self.pub.publish(out)


def main(args=None) -> int:
    """Entry point of the ``hull_sensor`` executable."""
    return main_of('hull_sensor', HullSensorNode, args, None, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
