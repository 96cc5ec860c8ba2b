"""The whole cell in one process, without ROS: ``CellPorts`` on the core's own models.

The belt (``belt.Belt``), the hull sensor (``hull_sensing.HullSensor``), the orienting planner
(``planning.part_plan.plan_part_with_friction``, Rao 1993, Sec. 3.1.1, planning for the grippers'
``contact_friction`` by Sec. 3.5 as the cell controller does) and one simulated gripper per
station (``sim.GripperSim``) stand in for the nodes, so the feeder's flow, its accounting and
its delivered rate can be tested and benchmarked without a ROS graph.  Recognition walks a
recognition tree of the catalogue on station 0's simulated gripper, one squeeze per grasp, as
the recognizer node does (Rao 1993, Sec. 2.2.4).  A catalogue part is verified as the camera
node does it (Rao 1993, Sec. 3.6): the mark is placed for the two-axis grasp's poses
(``planning.two_axis``, ``planning.registration``), the station's simulated gripper grasps the
part once, and the mark is found in a rendered frame (``vision``).  ``sim_time`` adds up each
station's simulated seconds, for throughput in simulated time.  Every station's gripper turns
its jaws with the gripper's real angle error (``GripperConfig.angle_error``; by default its
stated ``angular_accuracy``), recognition's grasps and the verifying grasp included.  With
``real_time`` each station's work takes as long on the wall clock as in simulated time.
"""

from __future__ import annotations

from dataclasses import replace
import time

import numpy as np

from orienter_nodes.cell.belt import Arrival, Belt, BeltLayout, handover
from orienter_nodes.cell.feeder import Execution, Plan, StageFailure
from orienter_nodes.cell.flow import Reason
from orienter_nodes.cell.hull_sensing import HullSensor
from orienter_nodes.cell.verification import CameraReading, MarkPlan
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_float
from orienter_nodes.planning.part_plan import plan_part_with_friction
from orienter_nodes.planning.recognition import OnlineRecognizer, plan_recognition
from orienter_nodes.planning.registration import place_registration_mark
from orienter_nodes.planning.two_axis import two_axis_poses
from orienter_nodes.sim import GripperConfig, GripperSim
from orienter_nodes.vision.pose_id import identify_from_image
from orienter_nodes.vision.render import CameraModel, render_part, RenderSettings

MARK_CAMERA = RenderSettings(mark_radius=0.0015, noise_sigma=3.0, blur_sigma=1.0)
"""The verifying camera's frames (``config/cell_camera.yaml``)."""


class SimulatedPorts:
    """In-process stand-ins for the belt, sensor, planner and gripper stations."""

    def __init__(self, belt: Belt, sensor: HullSensor, stations: int, *,
                 gripper: GripperConfig = GripperConfig(), angular_tolerance: float = 0.03,
                 length_tolerance: float = 2e-4, symmetry_tolerance: float = 0.01,
                 catalogue: dict | None = None, sensor_tolerance: float = 1e-4,
                 angle_error: float | None = None, seed: int = 0,
                 camera: RenderSettings = MARK_CAMERA, sensor_accuracy: float = 0.001,
                 max_residual: float = 0.001, real_time: bool = False) -> None:
        self.belt = belt
        self.sensor = sensor
        self.layout: BeltLayout = belt.layout
        self.angle_error = gripper.angular_accuracy if angle_error is None else angle_error
        self.grippers = [GripperSim(replace(gripper, angle_error=self.angle_error,
                                            seed=gripper.seed + k),
                                    centre=self.layout.centre(k)) for k in range(stations)]
        self.parts: dict[int, Arrival] = {}
        self.angular_tolerance = angular_tolerance
        self.length_tolerance = length_tolerance
        self.symmetry_tolerance = symmetry_tolerance
        self.rng = np.random.default_rng(seed)
        self.sim_time = [0.0] * stations
        self.recognition = plan_recognition(catalogue, tolerance=sensor_tolerance) \
            if catalogue else None
        self.gripper_angle = 0.0
        self.camera = camera
        self.sensor_accuracy = sensor_accuracy
        self.max_residual = max_residual
        self.real_time = real_time

    def draw(self) -> Arrival:
        arrival = self.belt.draw()
        self.parts[arrival.part_id] = arrival
        return arrival

    def sense(self, arrival: Arrival) -> np.ndarray:
        try:
            return self.sensor.measure(arrival.outline, arrival.pose, self.rng)
        except InputError as exc:
            raise StageFailure(Reason.SENSING_FAILED, str(exc)) from None

    def recognize(self, arrival: Arrival, station: int):
        if self.recognition is None:
            raise StageFailure(Reason.UNRECOGNIZED, 'no catalogue to recognize parts from')
        run = OnlineRecognizer(self.recognition.tree)
        while not run.finished:
            self.gripper_angle = wrap_float(self.gripper_angle + run.next_rotation)
            done = self.execute(station, [self.gripper_angle])
            try:
                run.observe(done.widths[0])
            except InputError as exc:
                raise StageFailure(Reason.UNRECOGNIZED, str(exc)) from None
        ident = run.result()
        if not ident.identified:
            raise StageFailure(Reason.INDISTINGUISHABLE,
                               'indistinguishable: ' + ', '.join(ident.parts))
        return ident.part, done.final_pose

    def friction(self) -> float:
        """The largest ``contact_friction`` of the stations' grippers, which the plans are made
        for, as the cell controller does (``nodes.cell_ports``)."""
        return max(g.config.contact_friction for g in self.grippers)

    def plan(self, outline: np.ndarray) -> Plan:
        pts = np.asarray(outline, dtype=float)
        try:
            answer, _ = plan_part_with_friction(
                pts[:, 0], pts[:, 1], friction=self.friction(),
                angle_tolerance=self.angular_tolerance, symmetry_tol=self.symmetry_tolerance,
                length_tol=self.length_tolerance)
        except InputError as exc:
            raise StageFailure(Reason.UNPLANNABLE, str(exc)) from None
        plan = answer.plan
        return Plan(pts, tuple(plan.gripper_angles), tuple(plan.final_orientations),
                    float(plan.period), float(plan.final_width))

    def transfer(self, part_id: int, from_station: int, to_station: int, pose):
        pose = handover(pose, from_station, to_station, self.layout)
        placed = self.grippers[to_station].place_part(self.parts[part_id].outline, pose)
        return (placed.x, placed.y, placed.psi)

    def execute(self, station: int, gripper_angles) -> Execution:
        gripper, start = self.grippers[station], time.monotonic()
        done = gripper.execute_plan(list(gripper_angles))
        self._spend(station, done.sim_time, start)
        if not done.settled:
            raise StageFailure(Reason.STATION_FAILURE, done.summary(
                gripper.config.max_squeeze_time))
        pose = done.final_pose
        return Execution(tuple(done.widths), (pose.x, pose.y, pose.psi))


    def _spend(self, station: int, sim_seconds: float, start: float) -> None:
        """Book a station's simulated seconds; in real time, wait until the wall clock since
        ``start`` has caught up with them (the cell at physical speed, for watching)."""
        self.sim_time[station] += sim_seconds
        if self.real_time:
            time.sleep(max(0.0, sim_seconds - (time.monotonic() - start)))

    def plan_mark(self, name: str, outline, gripper_angle: float, axis_angle: float,
                  station: int) -> MarkPlan:
        try:
            grasp = two_axis_poses(outline, gripper_angle, axis_angle,
                                   centre=self.layout.centre(station),
                                   length_tol=self.length_tolerance)
            placed = place_registration_mark(outline, grasp.pose_array(),
                                             sensor_accuracy=self.sensor_accuracy,
                                             inset=self.camera.mark_radius)
        except InputError as exc:
            raise StageFailure(Reason.VERIFICATION_MISMATCH,
                               f"no registration mark for '{name}': {exc}") from None
        return MarkPlan(placed.point, grasp.pose_array(), float(gripper_angle),
                        float(axis_angle), float(placed.min_separation))

    def read_pose(self, part_id: int, station: int, mark: MarkPlan) -> CameraReading:
        gripper, start = self.grippers[station], time.monotonic()
        done = gripper.grasp_two_axis(mark.gripper_angle, mark.axis_angle)
        self._spend(station, done.sim_time, start)
        if not done.settled:
            raise StageFailure(Reason.STATION_FAILURE, done.summary(
                gripper.config.max_squeeze_time))
        truth = (done.pose.x, done.pose.y, done.pose.psi)
        camera = CameraModel(640, 480, 0.1, self.layout.centre(station))
        try:
            image = render_part(self.parts[part_id].outline, truth, mark.mark, camera=camera,
                                settings=self.camera, rng=self.rng)
            _, ident = identify_from_image(image, camera, mark.poses, mark.mark,
                                           self.camera.mark_threshold,
                                           max_residual=self.max_residual,
                                           blur_sigma=self.camera.blur_sigma)
        except InputError as exc:
            raise StageFailure(Reason.VERIFICATION_MISMATCH, f'camera: {exc}') from None
        return CameraReading(ident.index, ident.pose, ident.distance, ident.margin, truth)
