"""Node ``belt``: the cell's belt, which brings random parts and carries them between stations.

Services ``belt/next_part`` (``NextPart``: draw the next part from the mix, at a random pose at
the sensing spot) and ``belt/transfer`` (``TransferPart``: carry a part to a station, keeping its
orientation, and place it between that station's open jaws through
``<station>/gripper/place_part``).  Topics ``belt/arrivals`` and ``belt/handovers``
(``BeltEvent``, ``qos.BELT_EVENTS``).  The arrivals, the mix and the hand-over geometry are the
ROS-free ``orienter_nodes.cell.belt`` (Rao 1993, Fig. 3.2, belt B); station k's centre is at
(``station_pitch`` * (k + 1), 0) m, the sensing spot at the origin.
"""

from __future__ import annotations

import threading

from orienter_interfaces.msg import BeltEvent
from orienter_interfaces.srv import NextPart, PlacePart, TransferPart
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from orienter_nodes.cell.belt import Belt, handover, in_line, SENSING_SPOT
from orienter_nodes.cell.catalogue import load_parts, select
from orienter_nodes.errors import InputError
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import (declare_parameters, fail, guarded, Param,
                                         wait_future)
from orienter_nodes.nodes.conversions import belt_event_msg, part_msg, pose2d_msg, pose_tuple
from orienter_nodes.nodes.executable import main_of

MAX_PARTS_TRACKED = 10_000
"""Parts whose outline the belt keeps for hand-overs (the oldest are forgotten first)."""

PARAMS = (
    Param('parts_file', 'config/cell.yaml', 'YAML file whose parts: map holds the outlines.'),
    Param('mix', ['rectangle_2to1', 'triangle_345', 'l_shape', 'isosceles_trapezoid'],
          'Names of the parts the belt brings.'),
    Param('mix_weights', [1.0], 'Relative frequency of each part of the mix (one value: all '
          'equal).'),
    Param('arrival_rate', 1.0, 'Mean arrivals per second of simulated time (Poisson).',
          1e-6, 1e6),
    Param('position_spread', 0.003, 'Largest offset (m) of a part from the sensing spot, in x '
          'and in y.', 0.0, 0.05),
    Param('stations', ['/station_0', '/station_1'], 'Namespace of each station (its gripper '
          'serves <namespace>/gripper/place_part).'),
    Param('station_pitch', 0.2, 'Distance (m) between the stations along x.', 0.0, 10.0),
    Param('place_timeout', 10.0, 'Seconds to wait for a station to take a part.', 0.1, 600.0),
    Param('seed', 0, 'Seed of the arrivals (part, pose, time).', 0, 2**31 - 1),
)


class BeltNode(Node):
    """Serves the belt; the arrivals and hand-over poses come from ``cell.belt``."""

    def __init__(self, **kwargs) -> None:
        super().__init__('belt', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        mix = select(load_parts(p['parts_file']), p['mix'])
        weights = list(p['mix_weights']) * (len(mix) if len(p['mix_weights']) == 1 else 1)
        self.layout = in_line(len(p['stations']), p['station_pitch'])
        self.belt = Belt(mix, weights, arrival_rate=p['arrival_rate'], layout=self.layout,
                         position_spread=p['position_spread'], seed=p['seed'])
        self.parts: dict = {}
        self.lock = threading.Lock()
        group = ReentrantCallbackGroup()
        self.places = [self.create_client(PlacePart, f'{ns}/gripper/place_part',
                                          qos_profile=qos.SERVICE_QOS, callback_group=group)
                       for ns in p['stations']]
        self.arrivals = self.create_publisher(BeltEvent, 'belt/arrivals', qos.BELT_EVENTS)
        self.handovers = self.create_publisher(BeltEvent, 'belt/handovers', qos.BELT_EVENTS)
        self.create_service(NextPart, 'belt/next_part', self._on_next, callback_group=group,
                            qos_profile=qos.SERVICE_QOS)
        self.create_service(TransferPart, 'belt/transfer', self._on_transfer,
                            callback_group=group, qos_profile=qos.SERVICE_QOS)
        self.get_logger().info(f"belt ready: {len(mix)} part(s) in the mix, "
                               f"{p['arrival_rate']:g} arrivals/s, {len(self.places)} station(s)")

    @guarded(fail)
    def _on_next(self, request, response):
        with self.lock:
            arrival = self.belt.draw()
            self.parts[arrival.part_id] = arrival
            while len(self.parts) > MAX_PARTS_TRACKED:
                del self.parts[next(iter(self.parts))]
        response.arrival = belt_event_msg(BeltEvent.ARRIVAL, arrival, SENSING_SPOT,
                                          arrival.pose, self.get_clock().now().to_msg())
        self.arrivals.publish(response.arrival)
        response.success = True
        response.message = f'part {arrival.part_id}: {arrival.name} at t = {arrival.time:.2f} s'
        return response

    @guarded(fail)
    def _on_transfer(self, request, response):
        arrival = self.parts.get(request.part_id)
        if arrival is None:
            raise InputError(f'the belt carries no part {request.part_id} (call '
                             'belt/next_part first)')
        to = request.to_station
        if not 0 <= to < len(self.places):
            raise InputError(f'no station {to}: the belt serves {len(self.places)} station(s)')
        pose = handover(pose_tuple(request.pose), request.from_station, to, self.layout)
        client, timeout = self.places[to], self.params['place_timeout']
        if not client.wait_for_service(timeout_sec=timeout):
            raise InputError(f"station {to}'s {client.srv_name} is not available")
        placed = wait_future(client.call_async(PlacePart.Request(
            part=part_msg(arrival.name, arrival.outline), pose=pose2d_msg(pose))), timeout,
            f'station {to} taking part {arrival.part_id}')
        if not placed.success:
            raise InputError(f'station {to} refused part {arrival.part_id}: {placed.message}')
        self.handovers.publish(belt_event_msg(BeltEvent.HANDOVER, arrival, to, pose,
                                              self.get_clock().now().to_msg()))
        response.success, response.pose = True, pose2d_msg(pose)
        response.message = f'part {arrival.part_id} at station {to}'
        return response


def main(args=None) -> int:
    """Entry point of the ``belt`` executable."""
    return main_of('belt', BeltNode, args, lambda: MultiThreadedExecutor(num_threads=4),
                   doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
