"""The cell controller's ``CellPorts`` over ROS: each stage of ``cell.feeder`` as a ROS call.

``draw`` -> ``belt/next_part`` (in POSE mode, once the hull sensor's readings can reach the
node); ``sense`` waits for the part's ``hull_sensor/hulls`` reading;
``recognize`` -> ``<station 0>/recognize_part``; ``plan`` -> ``plan_orientation`` with an
``angular_tolerance`` that covers every station's ``angular_accuracy`` and the stations'
largest ``contact_friction``; ``transfer`` ->
``belt/transfer``; ``execute`` -> ``<station>/gripper/execute_plan``; ``plan_mark`` and
``read_pose`` (the camera's verification) in ``nodes.cell_camera_ports``.  Every call is bounded
by a timeout and every failure becomes a ``StageFailure`` with its reason; the calls run in the
feeder's worker threads and wait on futures that the node's executor threads complete.
"""

from __future__ import annotations

from collections import OrderedDict
import functools
import threading
import time

from orienter_interfaces.action import ExecutePlan, RecognizePart
from orienter_interfaces.msg import SensedHull
from orienter_interfaces.srv import NextPart, PlanOrientation, TransferPart
from rclpy.action import ActionClient

from orienter_nodes.cell.feeder import Execution, Plan, POSE, StageFailure
from orienter_nodes.cell.flow import Reason
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.cell_camera_ports import CameraPorts
from orienter_nodes.nodes.common import wait_future
from orienter_nodes.nodes.conversions import (arrival_from_msg, part_msg, polygon_to_array,
                                              pose2d_msg, pose_tuple)

MAX_PENDING_HULLS = 1000
"""Hull readings kept for parts the controller has not asked about yet (oldest dropped)."""


class RosPorts(CameraPorts):
    """Clients of the belt, hull sensor, planner, recognizer, station grippers and camera."""

    def __init__(self, node, params: dict, catalogue: dict, group) -> None:
        self.node, self.p, self.catalogue, self.group = node, params, catalogue, group

        def action(action_type, name: str):
            return ActionClient(node, action_type, name, callback_group=group, **qos.ACTION_QOS)

        client = self.client
        self.next_part = client(NextPart, params['next_part_service'])
        self.transfer_client = client(TransferPart, params['transfer_service'])
        self.planner = client(PlanOrientation, params['planner_service'])
        self._camera_clients()
        self.grippers = [action(ExecutePlan, f'{ns}/gripper/execute_plan')
                         for ns in params['stations']]
        self.recognizer = action(RecognizePart, f"{params['stations'][0]}/recognize_part")
        self.hulls: OrderedDict[int, SensedHull] = OrderedDict()
        self.hulls_changed = threading.Condition()
        self.hull_readings = node.create_subscription(
            SensedHull, params['hulls_topic'], self._on_hull, qos.SENSED_HULLS,
            callback_group=group)
        self.sensor_matched = params['mode'] != POSE     # only POSE senses hulls

    def client(self, srv_type, name: str):
        """A service client of the controller's node, on the ports' callback group."""
        return self.node.create_client(srv_type, name, qos_profile=qos.SERVICE_QOS,
                                       callback_group=self.group)

    def _on_hull(self, msg: SensedHull) -> None:
        with self.hulls_changed:
            self.hulls[msg.part_id] = msg
            while len(self.hulls) > MAX_PENDING_HULLS:
                self.hulls.popitem(last=False)
            self.hulls_changed.notify_all()

    # ------------------------------------------------------------------ calls
    def _call(self, client, request, what: str, reason: Reason):
        timeout = self.p['call_timeout']
        if not client.wait_for_service(timeout_sec=self.p['server_timeout']):
            raise StageFailure(reason, f'{client.srv_name} is not available ({what})')
        return wait_future(client.call_async(request), timeout, what,
                           functools.partial(StageFailure, Reason.TIMEOUT), ' (call_timeout)')

    def _goal(self, client, goal, what: str):
        timeout = self.p['call_timeout']
        if not client.wait_for_server(timeout_sec=self.p['server_timeout']):
            raise StageFailure(Reason.STATION_FAILURE, f'{client._action_name} is not available')
        error = functools.partial(StageFailure, Reason.TIMEOUT)
        handle = wait_future(client.send_goal_async(goal), timeout, f'{what} (goal)', error)
        if not handle.accepted:
            raise StageFailure(Reason.STATION_FAILURE, f'{client._action_name} rejected {what}')
        return wait_future(handle.get_result_async(), timeout, what, error,
                           ' (call_timeout)').result

    # ------------------------------------------------------------------ the ports
    def _wait_for_sensor(self) -> None:
        """Before the first part a hull is sensed for: up to ``server_timeout`` for the hull
        sensor's publisher to match this node's subscription.  A reading is a volatile message:
        one published before discovery has matched the two is not delivered, and the part would
        time out at sensing.  If none appears the part goes on and ``sense`` says what is
        missing."""
        deadline = time.monotonic() + self.p['server_timeout']
        while not self.hull_readings.get_publisher_count() and time.monotonic() < deadline:
            time.sleep(0.05)
        self.sensor_matched = self.hull_readings.get_publisher_count() > 0

    def draw(self):
        if not self.sensor_matched:
            self._wait_for_sensor()
        answer = self._call(self.next_part, NextPart.Request(), 'next part', Reason.BELT_FAILURE)
        if not answer.success:
            raise StageFailure(Reason.BELT_FAILURE, answer.message)
        return arrival_from_msg(answer.arrival, self.p['max_outline_points'])

    def sense(self, arrival):
        with self.hulls_changed:
            if not self.hulls_changed.wait_for(lambda: arrival.part_id in self.hulls,
                                               self.p['sense_timeout']):
                raise StageFailure(Reason.TIMEOUT, f'no hull reading of part {arrival.part_id} '
                                   f"within {self.p['sense_timeout']:g} s (sense_timeout)")
            msg = self.hulls.pop(arrival.part_id)
        if not msg.success:
            raise StageFailure(Reason.SENSING_FAILED, msg.message)
        return polygon_to_array(msg.shape.outline, 'measured hull',
                                self.p['max_outline_points'])

    def recognize(self, arrival, station: int):
        goal = RecognizePart.Goal(
            parts=[part_msg(n, o) for n, o in self.catalogue.items()],
            sensor_tolerance=self.p['sensor_tolerance'], planner=self.p['recognition_planner'])
        result = self._goal(self.recognizer, goal, f'recognizing part {arrival.part_id}')
        if not result.success:
            raise StageFailure(Reason.UNRECOGNIZED, result.message)
        if not result.identified:
            raise StageFailure(Reason.INDISTINGUISHABLE, result.message)
        return result.part, pose_tuple(result.final_pose)

    def angular_tolerance(self) -> float:
        """The controller's ``angular_tolerance``, raised to every station's angle error."""
        return max([self.p['angular_tolerance']] + [
            self.station_parameter(k, 'angular_accuracy') for k in range(len(self.grippers))])

    def friction(self) -> float:
        """The largest ``contact_friction`` of the stations' grippers: a plan split over the
        stations must hold at each, and under Rao 1993, Sec. 3.5's non-deterministic model a
        plan for more friction holds for less."""
        return max(self.station_parameter(k, 'contact_friction')
                   for k in range(len(self.grippers)))

    def plan(self, outline):
        answer = self._call(self.planner, PlanOrientation.Request(
            part=part_msg('part', outline), angular_tolerance=self.angular_tolerance(),
            friction_coefficient=self.friction()), 'planning', Reason.UNPLANNABLE)
        if not answer.success:
            raise StageFailure(Reason.UNPLANNABLE, answer.message)
        return Plan(outline, tuple(answer.gripper_angles), tuple(answer.final_orientations),
                    float(answer.period), float(answer.final_width))

    def transfer(self, part_id: int, from_station: int, to_station: int, pose):
        answer = self._call(self.transfer_client, TransferPart.Request(
            part_id=part_id, from_station=from_station, to_station=to_station,
            pose=pose2d_msg(pose)), f'carrying part {part_id} to station {to_station}',
            Reason.BELT_FAILURE)
        if not answer.success:
            raise StageFailure(Reason.STATION_FAILURE, answer.message)
        return pose_tuple(answer.pose)

    def execute(self, station: int, gripper_angles):
        result = self._goal(self.grippers[station], ExecutePlan.Goal(
            gripper_angles=list(gripper_angles), action=ExecutePlan.Goal.ACTION_SQUEEZE),
            f'the plan at station {station}')
        if not result.success:
            raise StageFailure(Reason.STATION_FAILURE, f'station {station}: {result.message}')
        return Execution(tuple(result.measured_widths), pose_tuple(result.final_pose))
