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

Budget: ``ORIENTER_FUZZ_EXAMPLES`` examples in all (default 300, a few minutes), shared between
the tests by the weights in ``SHARES``; ``make fuzz`` runs 5000.  Examples are derandomized
(the conftest's ``ci`` profile): a run is repeatable, and a failure is shrunk and printed.
"""

from __future__ import annotations

import math
import os
import time

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest

from orienter_nodes.orchestrator.server_watch import ServerWatch
from orienter_nodes.orchestrator.supervisor import NodeSpec
import strategies as fuzz

pytestmark = pytest.mark.ros

FUZZ_EXAMPLES = int(os.environ.get('ORIENTER_FUZZ_EXAMPLES', '300'))
#: Share of the budget of each fuzz test (they add up to 1).
SHARES = {
    'plan_orientation': 0.12, 'plan_recognition': 0.08, 'plan_registration_mark': 0.10,
    'camera': 0.10, 'place_part': 0.12, 'execute_plan': 0.10, 'grasp_two_axis': 0.08,
    'recognize_part': 0.08, 'check_admissible': 0.12, 'reconfigure': 0.10,
}
SERVICE_TIMEOUT = 30.0    # s: a node that has not answered by then counts as hung
ACTION_TIMEOUT = 120.0    # s: a whole plan, recognition or reconfiguration
READY_TIMEOUT = 60.0      # s: a (re)started node's interfaces are visible
SWARM_MODULES = 12        # module nodes hosted for Reconfigure (goals of n <= 12 can run)


def budget(test: str):
    """Hypothesis settings of one fuzz test: its share of the budget, no deadline (DDS)."""
    return settings(max_examples=max(1, round(FUZZ_EXAMPLES * SHARES[test])), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.large_base_example])


def spin_for(node, seconds: float) -> None:
    """Let ``node`` receive messages for ``seconds`` s."""
    import rclpy
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.02)


def same_angle(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi) <= tol


class Supervised:
    """Node processes behind a test's clients, and the bounded requests sent to them.

    A request waits for its answer only while every process lives: a crash, or no answer
    within the timeout (a hang), fails the request with the processes' last log lines, and
    the processes are started afresh (same specs) before the failure is raised.
    """

    def __init__(self, ros_node, start, *specs: NodeSpec) -> None:
        self.node, self.specs = ros_node, specs
        self.cell = start(*specs, timeout=READY_TIMEOUT)
        self.confirmed: set[int] = set()    # clients whose servers answered a round trip

    def confirm(self, client, watch) -> None:
        """Before a client's first request to the processes of this start: a round trip to its
        server nodes (``ros_client.confirm_round_trip``), so the answer is not dropped."""
        from orienter_nodes.orchestrator.ros_client import confirm_servers
        if id(client) not in self.confirmed:
            confirm_servers(self.node, watch(), READY_TIMEOUT)
            self.confirmed.add(id(client))

    def dead(self) -> str:
        """'' while every process runs, else which died, how, and its last log lines."""
        for name, proc in self.cell.processes.items():
            code = proc.returncode()
            if code is not None:
                return (f"node process '{name}' died with exit code {code}:\n"
                        + '\n'.join(proc.last_lines(30)))
        return ''

    def assert_alive(self) -> None:
        dead = self.dead()
        if dead:
            self.restart()
            raise AssertionError(dead)

    def restart(self) -> None:
        """Stop every process of the cell (SIGINT, then harder) and start it again."""
        from orienter_nodes.orchestrator.supervisor import wait_until_ready
        for spec in self.specs:
            if spec.name in self.cell.processes:
                self.cell.stop(spec.name)
        self.cell.died.clear()
        self.confirmed.clear()
        for spec in self.specs:
            self.cell.start(spec)
        wait_until_ready(self.node, self.cell, self.specs, READY_TIMEOUT, progress=lambda m: None)

    def wait(self, future, timeout: float, what: str):
        """The result of ``future``, spinning this test's node until it is done."""
        import rclpy
        deadline = time.monotonic() + timeout
        while not future.done():
            self.assert_alive()
            if time.monotonic() > deadline:
                lines = '\n'.join(line for proc in self.cell.processes.values()
                                  for line in proc.last_lines(15))
                self.restart()
                raise AssertionError(f'{what}: no answer within {timeout:g} s; the node hung '
                                     f'(restarted). Last log lines:\n{lines}')
            rclpy.spin_once(self.node, timeout_sec=0.05)
        self.assert_alive()
        return future.result()

    def call(self, client, request, timeout: float = SERVICE_TIMEOUT):
        """A service call answered by a node that stays alive."""
        if not client.wait_for_service(timeout_sec=10.0):
            self.assert_alive()
            raise AssertionError(f"service '{client.srv_name}' is not available")
        self.confirm(client, lambda: ServerWatch.for_service(self.node, client))
        return self.wait(client.call_async(request), timeout, f"service '{client.srv_name}'")

    def run(self, client, goal, timeout: float = ACTION_TIMEOUT):
        """An action goal: (accepted, result or None), answered by a node that stays alive."""
        name = client._action_name
        if not client.wait_for_server(timeout_sec=10.0):
            self.assert_alive()
            raise AssertionError(f"action '{name}' is not available")
        self.confirm(client, lambda: ServerWatch.for_action(self.node, client, name))
        handle = self.wait(client.send_goal_async(goal), 10.0, f"goal request of '{name}'")
        if not handle.accepted:
            return False, None
        return True, self.wait(handle.get_result_async(), timeout, f"result of '{name}'").result

    def goal(self, client, goal, timeout: float = ACTION_TIMEOUT):
        """The result of a goal the idle server must accept."""
        accepted, result = self.run(client, goal, timeout)
        assert accepted, f"'{client._action_name}' rejected a goal while idle"
        return result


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
PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation', '/plan_registration_mark',
                                   '/plan_recognition'))


@pytest.fixture(scope='module')
def planner(ros_node, start_nodes):
    """``planner(service, request)``: one of the planner node's three services."""
    from orienter_interfaces.srv import PlanOrientation, PlanRecognition, PlanRegistrationMark
    nodes = Supervised(ros_node, start_nodes, PLANNER)
    clients = {name: ros_node.create_client(kind, f'/{name}') for name, kind in (
        ('plan_orientation', PlanOrientation), ('plan_recognition', PlanRecognition),
        ('plan_registration_mark', PlanRegistrationMark))}
    return lambda service, request: nodes.call(clients[service], request)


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
    response = planner('plan_orientation', request)
    if response.success:
        fuzz.check_orientation_plan(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)
    assert_planner_serves(planner)


@budget('plan_recognition')
@given(request=fuzz.plan_recognition_requests())
def test_plan_recognition_answers_or_refuses_every_request(planner, request):
    from orienter_interfaces.srv import PlanRecognition
    response = planner('plan_recognition', request)
    if response.success:
        fuzz.check_recognition_plan(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)
    good = PlanRecognition.Request(parts=[fuzz.part_shape('square', fuzz.SQUARE),
                                          fuzz.part_shape('rect', fuzz.RECT)],
                                   sensor_tolerance=1e-4)
    answer = planner('plan_recognition', good)
    assert answer.success, answer.message
    fuzz.check_recognition_plan(good, answer)
    assert not answer.groups


@budget('plan_registration_mark')
@given(request=fuzz.plan_registration_mark_requests())
def test_plan_registration_mark_answers_or_refuses_every_request(planner, request):
    from orienter_interfaces.srv import PlanRegistrationMark
    response = planner('plan_registration_mark', request)
    if response.success:
        fuzz.check_registration_mark(request, response)
    else:
        fuzz.assert_clean_refusal(response.message, request)
    good = PlanRegistrationMark.Request(part=fuzz.part_shape('l_shape', fuzz.L_SHAPE),
                                        gripper_angle=0.3, axis_angle=math.pi / 2)
    answer = planner('plan_registration_mark', good)
    assert answer.success, answer.message
    fuzz.check_registration_mark(good, answer)
    assert len(answer.poses) >= 2 and answer.min_separation > 0


# ================================================================================== gripper
GRIPPER = NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                   ros_args=('-p', 'real_time:=false'),
                   ready_services=('/gripper/place_part', '/gripper/grasp_two_axis'),
                   ready_actions=('/gripper/execute_plan',), ready_topics=('/jaw_width',))


class Gripper:
    """Client of the gripper node: its services, its action, its ground-truth pose topic and
    the bounds of its workspace."""

    def __init__(self, ros_node, start) -> None:
        from geometry_msgs.msg import Pose2D
        from orienter_interfaces.action import ExecutePlan
        from orienter_interfaces.srv import GraspTwoAxis, PlacePart
        from rclpy.action import ActionClient
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        self.nodes = Supervised(ros_node, start, GRIPPER)
        self.node = ros_node
        self.poses_seen = []
        self.pose_sub = ros_node.create_subscription(
            Pose2D, '/gripper/part_pose', self.poses_seen.append,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.place_client = ros_node.create_client(PlacePart, '/gripper/place_part')
        self.grasp_client = ros_node.create_client(GraspTwoAxis, '/gripper/grasp_two_axis')
        self.action = ActionClient(ros_node, ExecutePlan, '/gripper/execute_plan')
        p = fuzz.node_parameters(ros_node, '/gripper', ('jaw_length', 'open_margin',
                                                        'max_part_size'))
        self.opening = p['jaw_length'] - 2 * p['open_margin']      # widest the jaws open, m
        self.reach = p['jaw_length'] / 2 + p['max_part_size']      # farthest a part pose, m

    def part_pose(self, timeout: float = 5.0):
        """The current /gripper/part_pose (the gripper publishes it at once after every change
        and at publish_rate): the newest of those arriving within 0.1 s of the first one after
        this call, or None if none arrives within ``timeout`` s."""
        import rclpy
        self.poses_seen.clear()
        deadline = time.monotonic() + timeout
        while not self.poses_seen and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.02)
        spin_for(self.node, 0.1)
        return self.poses_seen[-1] if self.poses_seen else None

    def place(self, part, pose):
        from orienter_interfaces.srv import PlacePart
        return self.place_request(PlacePart.Request(part=part, pose=pose))

    def place_request(self, request):
        return self.nodes.call(self.place_client, request)

    def grasp(self, request):
        return self.nodes.call(self.grasp_client, request)

    def execute(self, goal):
        return self.nodes.goal(self.action, goal)

    def check_plan_result(self, goal, result, outline) -> None:
        """A successful ExecutePlan result for the part ``outline`` in the gripper."""
        assert len(result.measured_widths) == len(goal.gripper_angles)
        fuzz.check_widths(result.measured_widths,
                          min(self.opening, fuzz.diameter_bound(outline) + 1e-3))
        fuzz.check_in_workspace(result.final_pose, self.reach)

    def assert_serves(self) -> None:
        """A good place and squeeze: the 20 mm square ends flat between the jaws."""
        from orienter_interfaces.action import ExecutePlan
        assert self.place(fuzz.part_shape('square', fuzz.SQUARE),
                          fuzz.pose2d(-0.01, -0.01, 0.3)).success
        result = self.execute(ExecutePlan.Goal(gripper_angles=[0.0]))
        assert result.success, result.message
        assert result.measured_widths[0] == pytest.approx(0.02, rel=5e-3)


@pytest.fixture(scope='module')
def gripper(ros_node, start_nodes):
    return Gripper(ros_node, start_nodes)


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
CAMERA = NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                  ready_services=('/camera/set_mark', '/camera/capture'))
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
        self.mark_client = ros_node.create_client(SetRegistrationMark, '/camera/set_mark')
        self.capture_client = ros_node.create_client(CapturePose, '/camera/capture')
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
RECOGNIZER = NodeSpec('recognizer', 'orienter_nodes.nodes.recognizer_node',
                      'config/recognizer.yaml', ready_actions=('/recognize_part',))


@pytest.fixture(scope='module')
def recognizer(ros_node, start_nodes, gripper):
    """``recognizer(goal)``: the result of a /recognize_part goal."""
    from orienter_interfaces.action import RecognizePart
    from rclpy.action import ActionClient
    nodes = Supervised(ros_node, start_nodes, RECOGNIZER)
    client = ActionClient(ros_node, RecognizePart, '/recognize_part')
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
        from rclpy.action import ActionClient
        self.nodes = Supervised(ros_node, start, HEX_WORLD, HEX_MODULES)
        self.check_client = ros_node.create_client(CheckAdmissible, '/hex/check_admissible')
        self.action = ActionClient(ros_node, Reconfigure, '/hex/reconfigure')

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
