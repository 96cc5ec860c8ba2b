"""Hostile-input fuzzing: every node in its own process, driven over DDS by Hypothesis.

Each example sends one request (or goal) drawn by ``strategies`` to the real node, then checks:

* the node process is still alive and answered in time;
* the answer is a refusal (``success: false``) whose reason is non-empty, not an internal error
  and free of Python exception names, or a correct answer (as far as cheaply checkable: finite
  numbers, widths > 0 and within the jaws' opening and the part's diameter, poses within the
  workspace, a consistent plan or tree);
* the next good request is served correctly.

A node that crashes or hangs fails the example that did it and is restarted (``Supervised``),
so the next example meets a fresh node and a shrunk failure is one that fails on its own.

Budget: ``ORIENTER_FUZZ_EXAMPLES`` examples in all (default 300, about 90 s), shared between the
tests by the weights in ``SHARES``; ``make fuzz`` runs 5000 (13 to 15 minutes).  Examples are
derandomized (the conftest's ``ci`` profile): a run is repeatable, and a failure is shrunk and
printed.
"""

from __future__ import annotations

import math
import os
import time

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest

from node_clients import CAMERA, RECOGNIZER, Supervised
from orienter_nodes.orchestrator.ros_client import action_client, service_client
from orienter_nodes.orchestrator.supervisor import NodeSpec
import strategies as fuzz

pytestmark = pytest.mark.ros

FUZZ_EXAMPLES = int(os.environ.get('ORIENTER_FUZZ_EXAMPLES', '300'))
#: Share of the budget of each fuzz test (they add up to 1).
SHARES = {
    'plan_orientation': 0.10, 'plan_recognition': 0.08, 'plan_registration_mark': 0.08,
    'check_catalogue': 0.04,
    'camera': 0.10, 'place_part': 0.12, 'execute_plan': 0.10, 'grasp_two_axis': 0.08,
    'recognize_part': 0.08, 'check_admissible': 0.12, 'reconfigure': 0.10,
}
SWARM_MODULES = 12        # module nodes hosted for Reconfigure (goals of n <= 12 can run)


def budget(test: str):
    """Hypothesis settings of one fuzz test: its share of the budget, no deadline (DDS)."""
    return settings(max_examples=max(1, round(FUZZ_EXAMPLES * SHARES[test])), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.large_base_example])


def same_angle(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi) <= tol


def place_centred(gripper, name: str, psi: float):
    """Place catalogue part ``name`` at orientation ``psi``, its vertex mean on the centre."""
    outline = np.asarray(fuzz.CATALOGUE[name])
    c, s = math.cos(psi), math.sin(psi)
    mx, my = outline.mean(axis=0)
    response = gripper.place(fuzz.part_shape(name, outline),
                             fuzz.pose2d(-(c * mx - s * my), -(s * mx + c * my), psi))
    assert response.success, response.message
    return outline


# ================================================================================== planner
def answer_or_clean_refusal(planner, service: str, request, check) -> None:
    """Call the planner's ``service``: a success must pass ``check(request, response)``, a
    refusal must be a clean one (a reason a person understands, nothing leaked)."""
    response = planner(service, request)
    if response.success:
        check(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)


def assert_planner_serves(planner) -> None:
    """A good plan_orientation request: the 20 mm square needs one squeeze (period pi / 2)."""
    from orienter_interfaces.srv import PlanOrientation
    response = planner('plan_orientation', PlanOrientation.Request(
        part=fuzz.part_shape('square', fuzz.SQUARE)))
    assert response.success, response.message
    assert response.plan_length == 1 and response.period == pytest.approx(math.pi / 2)
    assert response.final_width == pytest.approx(0.02, rel=1e-5)


@budget('plan_orientation')
@given(request=fuzz.plan_orientation_requests())
def test_plan_orientation_answers_or_refuses_every_request(planner, request):
    answer_or_clean_refusal(planner, 'plan_orientation', request, fuzz.check_orientation_plan)
    assert_planner_serves(planner)


@budget('plan_recognition')
@given(request=fuzz.plan_recognition_requests())
def test_plan_recognition_answers_or_refuses_every_request(planner, request):
    from orienter_interfaces.srv import PlanRecognition
    answer_or_clean_refusal(planner, 'plan_recognition', request, fuzz.check_recognition_plan)
    good = PlanRecognition.Request(parts=[fuzz.part_shape('square', fuzz.SQUARE),
                                          fuzz.part_shape('rect', fuzz.RECT)],
                                   sensor_tolerance=1e-4)
    answer = planner('plan_recognition', good)
    assert answer.success, answer.message
    fuzz.check_recognition_plan(good, answer)
    assert not answer.groups


@budget('check_catalogue')
@given(request=fuzz.check_catalogue_requests())
def test_check_catalogue_answers_or_refuses_every_request(planner, request):
    from orienter_interfaces.srv import CheckCatalogue
    answer_or_clean_refusal(planner, 'check_catalogue', request, fuzz.check_catalogue_answer)
    good = CheckCatalogue.Request(parts=[fuzz.part_shape('square', fuzz.SQUARE),
                                         fuzz.part_shape('rect', fuzz.RECT)])
    answer = planner('check_catalogue', good)
    assert answer.success, answer.message
    fuzz.check_catalogue_answer(good, answer)
    assert all(v.feedable for v in answer.verdicts)


@budget('plan_registration_mark')
@given(request=fuzz.plan_registration_mark_requests())
def test_plan_registration_mark_answers_or_refuses_every_request(planner, request):
    from orienter_interfaces.srv import PlanRegistrationMark
    answer_or_clean_refusal(planner, 'plan_registration_mark', request, fuzz.check_registration_mark)
    good = PlanRegistrationMark.Request(part=fuzz.part_shape('l_shape', fuzz.L_SHAPE),
                                        gripper_angle=0.3, axis_angle=math.pi / 2)
    answer = planner('plan_registration_mark', good)
    assert answer.success, answer.message
    fuzz.check_registration_mark(good, answer)
    assert len(answer.poses) >= 2 and answer.min_separation > 0


# ================================================================================== gripper
@budget('place_part')
@given(request=fuzz.place_part_requests())
def test_place_part_accepts_only_parts_the_gripper_can_squeeze(gripper, request):
    from orienter_interfaces.action import ExecutePlan
    response = gripper.place_request(request)
    if response.success:
        placed, asked = gripper.part_pose(), request.pose
        assert placed is not None, 'no /gripper/part_pose after a place'
        assert (placed.x, placed.y) == pytest.approx((asked.x, asked.y), rel=1e-9, abs=1e-12) \
            and same_angle(placed.theta, asked.theta), (placed, asked)
        goal = ExecutePlan.Goal(gripper_angles=[0.0])
        result = gripper.execute(goal)
        assert result.success, f'placed ({response.message}) but: {result.message}'
        gripper.check_plan_result(goal, result, fuzz.extent_outline(request.part))
    else:
        fuzz.assert_clean_refusal(response.message, request)
    gripper.assert_serves()


@budget('execute_plan')
@given(goal=fuzz.execute_plan_goals(), name=st.sampled_from(sorted(fuzz.CATALOGUE)),
       psi=st.floats(0, 2 * math.pi))
def test_execute_plan_answers_or_refuses_every_goal(gripper, goal, name, psi):
    outline = place_centred(gripper, name, psi)
    result = gripper.execute(goal)
    if result.success:
        gripper.check_plan_result(goal, result, outline)
    else:
        fuzz.assert_clean_refusal(result.message, goal)
    gripper.assert_serves()


@budget('grasp_two_axis')
@given(request=fuzz.grasp_two_axis_requests(), name=st.sampled_from(sorted(fuzz.CATALOGUE)),
       psi=st.floats(0, 2 * math.pi))
def test_grasp_two_axis_answers_or_refuses_every_request(gripper, request, name, psi):
    outline = place_centred(gripper, name, psi)
    response = gripper.grasp(request)
    if response.success:
        most = min(gripper.opening, fuzz.diameter_bound(outline) + 1e-3)
        fuzz.check_widths([response.first_pair_width, response.second_pair_width], most)
        fuzz.check_in_workspace(response.final_pose, gripper.reach)
    else:
        fuzz.assert_clean_refusal(response.message, request)
    gripper.assert_serves()


# ================================================================================== camera
#: The camera renders 5 frames a second of its own (config: 30), so that its timer sees the
#: fuzzed marks too without taking a core of the shared machine.
FUZZED_CAMERA = NodeSpec(CAMERA.name, CAMERA.module, CAMERA.params_file,
                         ros_args=('-p', 'rate:=5.0'), ready_services=CAMERA.ready_services)
CAMERA_POSE = (-0.015, -0.01, 0.0)           # where the good request puts the L-shape
L_MARK = (0.005, 0.02)                       # the middle of the L's upright arm, part frame


class Camera:
    """Client of the camera node; remembers the poses of the last mark it accepted."""

    def __init__(self, ros_node, start, gripper) -> None:
        from orienter_interfaces.srv import CapturePose, SetRegistrationMark
        self.nodes = Supervised(ros_node, start, FUZZED_CAMERA)
        self.gripper = gripper
        self.mark_client = service_client(ros_node, SetRegistrationMark, '/camera/set_mark')
        self.capture_client = service_client(ros_node, CapturePose, '/camera/capture')
        self.max_residual = fuzz.node_parameters(ros_node, '/camera', ('max_residual',))[
            'max_residual']
        self.poses = None

    def set_mark(self, request):
        response = self.nodes.call(self.mark_client, request)
        if response.success:
            self.poses = [(p.x, p.y, p.theta) for p in request.poses]
        return response

    def capture(self, request=None):
        from orienter_interfaces.srv import CapturePose
        return self.nodes.call(self.capture_client, request or CapturePose.Request())

    def check_estimate(self, response) -> None:
        """A successful capture names one of the known poses, within max_residual."""
        est = response.estimate
        assert self.poses is not None, 'an estimate before any mark was accepted'
        assert est.pose_count == len(self.poses) and 0 <= est.pose_index < est.pose_count
        assert (est.pose.x, est.pose.y, est.pose.theta) == self.poses[est.pose_index]
        assert fuzz.all_finite(est.residual, est.mark.x, est.mark.y)
        assert 0 <= est.residual <= self.max_residual
        assert est.margin >= 0 and (math.isfinite(est.margin) or est.pose_count == 1)

    def assert_serves(self) -> None:
        """The L-shape placed at CAMERA_POSE, its mark set for that one pose: the next frame
        rendered from that pose names it."""
        from geometry_msgs.msg import Point
        from orienter_interfaces.srv import SetRegistrationMark
        assert self.gripper.place(fuzz.part_shape('l_shape', fuzz.L_SHAPE),
                                  fuzz.pose2d(*CAMERA_POSE)).success
        response = self.set_mark(SetRegistrationMark.Request(
            mark=Point(x=L_MARK[0], y=L_MARK[1]), poses=[fuzz.pose2d(*CAMERA_POSE)]))
        assert response.success, response.message
        deadline = time.monotonic() + 5.0
        while True:
            response = self.capture()
            shown = response.rendered_pose
            if response.success and (shown.x, shown.y, shown.theta) == CAMERA_POSE or \
                    time.monotonic() > deadline:
                break
            time.sleep(0.02)
        assert response.success, response.message
        assert response.estimate.pose_index == 0
        self.check_estimate(response)


@pytest.fixture(scope='module')
def camera(ros_node, start_nodes, gripper):
    return Camera(ros_node, start_nodes, gripper)


@budget('camera')
@given(place=fuzz.place_part_requests(), mark=fuzz.set_registration_mark_requests(),
       capture=fuzz.capture_pose_requests())
def test_camera_answers_or_refuses_every_mark_and_capture(camera, place, mark, capture):
    placed = camera.gripper.place_request(place)
    if not placed.success:
        fuzz.assert_clean_refusal(placed.message, place)
    response = camera.set_mark(mark)
    if not response.success:
        fuzz.assert_clean_refusal(response.message, mark)
    time.sleep(0.3)                     # a frame of the camera's own timer (5 Hz)
    frame = camera.capture(capture)
    if frame.success:
        camera.check_estimate(frame)
    else:
        fuzz.assert_clean_refusal(frame.message)
    camera.assert_serves()


# ================================================================================== recognizer
@pytest.fixture(scope='module')
def recognizer(ros_node, start_nodes, gripper):
    """``recognizer(goal)``: the result of a /recognize_part goal."""
    from orienter_interfaces.action import RecognizePart
    nodes = Supervised(ros_node, start_nodes, RECOGNIZER)
    client = action_client(ros_node, RecognizePart, '/recognize_part')
    return lambda goal: nodes.goal(client, goal)


def check_recognition(goal, result, gripper) -> None:
    """A successful RecognizePart result: readings the gripper can give, candidates among the
    goal's parts, an orientation within its period."""
    names = {p.name for p in goal.parts}
    assert result.grasps == len(result.widths) == len(result.gripper_angles) >= 1
    fuzz.check_widths(result.widths, gripper.opening)
    assert fuzz.all_finite(result.gripper_angles)
    assert len(result.candidate_parts) == len(result.candidate_orientations) \
        == len(result.candidate_periods) >= 1
    assert set(result.candidate_parts) <= names
    assert not result.identified or result.part in names
    if result.orientation_known:
        assert 0 <= result.orientation < result.period + 1e-9
        assert 0 <= result.world_orientation < result.period + 1e-9
    fuzz.check_in_workspace(result.final_pose, gripper.reach)


@budget('recognize_part')
@given(goal=fuzz.recognize_part_goals(), name=st.sampled_from(sorted(fuzz.CATALOGUE)),
       psi=st.floats(0, 2 * math.pi))
def test_recognize_part_answers_or_refuses_every_goal(recognizer, gripper, goal, name, psi):
    from orienter_interfaces.action import RecognizePart
    place_centred(gripper, name, psi)
    result = recognizer(goal)
    if result.success:
        check_recognition(goal, result, gripper)
    else:
        fuzz.assert_clean_refusal(result.message, goal)
    place_centred(gripper, 'square', 0.4)
    good = RecognizePart.Goal(parts=[fuzz.part_shape('square', fuzz.SQUARE),
                                     fuzz.part_shape('triangle_345', fuzz.TRIANGLE_345)])
    answer = recognizer(good)
    assert answer.success and answer.identified and answer.part == 'square', answer.message
    check_recognition(good, answer, gripper)


# ================================================================================== hex_world
HEX_WORLD = NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                     ros_args=('-p', 'assignment_timeout:=2.0', '-p', 'round_timeout:=2.0'),
                     ready_services=('/hex/check_admissible',),
                     ready_actions=('/hex/reconfigure',))
HEX_MODULES = NodeSpec('hex_modules', 'orienter_nodes.nodes.hex_module_node',
                       'config/hex_module.yaml',
                       args=('--first-id', '0', '--count', str(SWARM_MODULES)))
REFUSAL_CASES = {'condition1', 'case1', 'case2', 'unmarked', 'stuck'}
INVALID_CASES = {'invalid_goal', 'invalid_request', 'placement'}


class Swarm:
    """Client of hex_world (and the process hosting its modules)."""

    def __init__(self, ros_node, start) -> None:
        from orienter_interfaces.action import Reconfigure
        from orienter_interfaces.srv import CheckAdmissible
        self.nodes = Supervised(ros_node, start, HEX_WORLD, HEX_MODULES)
        self.check_client = service_client(ros_node, CheckAdmissible, '/hex/check_admissible')
        self.action = action_client(ros_node, Reconfigure, '/hex/reconfigure')

    def check(self, request):
        return self.nodes.call(self.check_client, request)

    def reconfigure(self, goal):
        return self.nodes.goal(self.action, goal)

    def assert_serves(self) -> None:
        """The default 12-module goal is admissible with its known substrate path."""
        from orienter_interfaces.srv import CheckAdmissible
        response = self.check(CheckAdmissible.Request(goal=fuzz.cells(fuzz.DEFAULT_GOAL)))
        assert response.success and response.admissible, response.message
        path = [(c.x, c.y) for c in response.substrate_path]
        assert path == list(fuzz.DEFAULT_GOAL_PATH)


@pytest.fixture(scope='module')
def swarm(ros_node, start_nodes):
    return Swarm(ros_node, start_nodes)


@budget('check_admissible')
@given(request=fuzz.check_admissible_requests())
def test_check_admissible_answers_or_refuses_every_request(swarm, request):
    response = swarm.check(request)
    if response.success:
        assert response.message.strip()
        if response.admissible:
            assert response.refusal_case == '' and len(response.substrate_path) >= 2
        else:
            assert response.refusal_case in REFUSAL_CASES, response.refusal_case
            assert response.has_refusal_cell
    else:
        fuzz.assert_clean_refusal(response.message, request)
        assert response.refusal_case in INVALID_CASES, (response.refusal_case, response.message)
        assert not response.admissible
    swarm.assert_serves()


@budget('reconfigure')
@given(goal=fuzz.reconfigure_goals())
def test_reconfigure_reaches_or_refuses_every_goal(swarm, goal):
    result = swarm.reconfigure(goal)
    if result.success:
        final = sorted((c.x, c.y) for c in result.final_cells)
        assert final == sorted((c.x, c.y) for c in goal.goal)
        assert result.violations == 0 and len(result.accepted_moves) == result.moves
        assert 1 <= result.rounds and (goal.max_rounds == 0 or result.rounds <= goal.max_rounds)
    else:
        fuzz.assert_clean_refusal(result.message, goal)
    swarm.assert_serves()


def test_swarm_still_reconfigures_after_the_fuzz(swarm):
    from orienter_interfaces.action import Reconfigure
    result = swarm.reconfigure(Reconfigure.Goal(goal=fuzz.cells(fuzz.DEFAULT_GOAL)))
    assert result.success, result.message
    assert result.violations == 0
    assert sorted((c.x, c.y) for c in result.final_cells) == sorted(fuzz.DEFAULT_GOAL)
