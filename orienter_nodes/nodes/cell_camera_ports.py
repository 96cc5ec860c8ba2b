"""The cell controller's verification of catalogue parts over ROS (Rao 1993, Sec. 3.6).

``plan_mark`` -> ``plan_registration_mark`` for the two-axis grasp at the plan's last gripper
angle, centred on the verifying station's gripper (its ``centre_x``/``centre_y`` parameters);
``read_pose`` -> ``camera/set_mark`` (the part type's mark and poses), ``<station>/gripper/
grasp_two_axis``, then ``camera/capture`` until the frame shows the pose the grasp reported.
The stations' parameters (centre, ``angular_accuracy``) are read once through their
``get_parameters`` services.  Every failure is a ``StageFailure`` with its reason.
"""

from __future__ import annotations

import math
import time

from geometry_msgs.msg import Point
from orienter_interfaces.srv import (CapturePose, GraspTwoAxis, PlanRegistrationMark,
                                     SetRegistrationMark)
from rcl_interfaces.srv import GetParameters

from orienter_nodes.cell.feeder import StageFailure
from orienter_nodes.cell.flow import Reason
from orienter_nodes.cell.verification import CameraReading, MarkPlan
from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.nodes.conversions import part_msg, pose_msgs, pose_tuple, poses_from_msgs

STATION_PARAMETERS = ('centre_x', 'centre_y', 'angular_accuracy', 'contact_friction')
"""What the controller reads from each station's gripper node."""
FRAME_POSITION_TOL = 5e-4
"""m: a frame rendered this close to the grasp's final pose shows the part after the grasp."""
FRAME_ANGLE_TOL = 1e-2
"""rad: the same for the orientation."""
FRAME_RETRY = 0.05
"""s between two captures while the camera still shows the pose before the grasp."""


class CameraPorts:
    """Mixin of ``RosPorts``: the mark, the two-axis grasp, the camera, the stations' parameters.

    Needs ``self.node``, ``self.p`` (the controller's parameters), ``self.client(type, name)``
    and ``self._call(client, request, what, reason)``.
    """

    def _camera_clients(self) -> None:
        p = self.p
        self.marks = self.client(PlanRegistrationMark, p['registration_service'])
        self.set_mark = self.client(SetRegistrationMark, p['camera_set_mark_service'])
        self.capture = self.client(CapturePose, p['camera_capture_service'])
        self.two_axis = [self.client(GraspTwoAxis, f'{ns}/gripper/grasp_two_axis')
                         for ns in p['stations']]
        self.parameter_clients = [self.client(GetParameters, f'{ns}/gripper/get_parameters')
                                  for ns in p['stations']]
        self.station_params: dict[int, dict] = {}

    def station_parameter(self, station: int, name: str) -> float:
        """A parameter of ``STATION_PARAMETERS`` of station ``station``'s gripper (read once)."""
        if station not in self.station_params:
            answer = self._call(self.parameter_clients[station],
                                GetParameters.Request(names=list(STATION_PARAMETERS)),
                                f'the parameters of station {station}', Reason.STATION_FAILURE)
            values = [v.double_value for v in answer.values]
            if len(values) != len(STATION_PARAMETERS) or not all(map(math.isfinite, values)):
                raise StageFailure(Reason.STATION_FAILURE, f'station {station} did not report '
                                   f"{', '.join(STATION_PARAMETERS)}")
            self.station_params[station] = dict(zip(STATION_PARAMETERS, values))
        return self.station_params[station][name]

    def plan_mark(self, name, outline, gripper_angle, axis_angle, station) -> MarkPlan:
        centre = Point(x=self.station_parameter(station, 'centre_x'),
                       y=self.station_parameter(station, 'centre_y'), z=0.0)
        answer = self._call(self.marks, PlanRegistrationMark.Request(
            part=part_msg(name, outline), gripper_angle=float(gripper_angle),
            axis_angle=float(axis_angle), gripper_centre=centre,
            sensor_accuracy=self.p['mark_sensor_accuracy'], mark_radius=self.p['mark_radius']),
            f"placing the mark of '{name}'", Reason.VERIFICATION_MISMATCH)
        if not answer.success:
            raise StageFailure(Reason.VERIFICATION_MISMATCH,
                               f"no registration mark for '{name}': {answer.message}")
        poses = poses_from_msgs(answer.poses, self.p['max_outline_points'], 'max_outline_points')
        return MarkPlan((answer.mark.x, answer.mark.y), poses, float(gripper_angle),
                        float(axis_angle), float(answer.min_separation))

    def read_pose(self, part_id, station, mark: MarkPlan) -> CameraReading:
        told = self._call(self.set_mark, SetRegistrationMark.Request(
            mark=Point(x=float(mark.mark[0]), y=float(mark.mark[1]), z=0.0),
            poses=pose_msgs(mark.poses)), 'telling the camera the mark', Reason.TIMEOUT)
        if not told.success:
            raise StageFailure(Reason.VERIFICATION_MISMATCH, f'camera: {told.message}')
        grasp = self._call(self.two_axis[station], GraspTwoAxis.Request(
            gripper_angle=mark.gripper_angle, axis_angle=mark.axis_angle),
            f'the two-axis grasp of part {part_id} at station {station}', Reason.STATION_FAILURE)
        if not grasp.success:
            raise StageFailure(Reason.STATION_FAILURE, f'station {station}: {grasp.message}')
        truth = pose_tuple(grasp.final_pose)
        frame = self._frame_after(truth, part_id)
        est = frame.estimate
        return CameraReading(int(est.pose_index), pose_tuple(est.pose), float(est.residual),
                             float(est.margin), truth)

    def _frame_after(self, truth, part_id: int):
        """camera/capture until its frame shows ``truth``, within ``sense_timeout`` s."""
        deadline = time.monotonic() + self.p['sense_timeout']
        while True:
            frame = self._call(self.capture, CapturePose.Request(), 'camera capture',
                               Reason.TIMEOUT)
            shown = pose_tuple(frame.rendered_pose)
            current = (math.hypot(shown[0] - truth[0], shown[1] - truth[1]) <= FRAME_POSITION_TOL
                       and abs(wrap_signed(shown[2] - truth[2])) <= FRAME_ANGLE_TOL)
            if current and not frame.success:
                raise StageFailure(Reason.VERIFICATION_MISMATCH, f'camera: {frame.message}')
            if current:
                return frame
            if time.monotonic() > deadline:
                raise StageFailure(Reason.TIMEOUT, f'the camera did not show part {part_id} '
                                   f"after its grasp within {self.p['sense_timeout']:g} s")
            time.sleep(FRAME_RETRY)
