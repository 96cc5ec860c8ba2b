"""Supervised node processes and their clients, shared by the integration tests over DDS.

Not a test module: ``test_fuzz_nodes``, ``test_hostile_reproducers`` and the ``planner`` and
``gripper`` fixtures of ``conftest.py`` import it (pytest puts ``test/`` on the path).

* ``Supervised`` starts node processes (``NodeSpec``) and sends them bounded requests: a crash or
  a hang fails the request with the processes' last log lines and restarts them, so the next
  request meets a fresh node.
* ``PLANNER``, ``GRIPPER``, ``CAMERA``, ``RECOGNIZER``: the cell's nodes as the tests start them
  (the cell's parameter files; the gripper as fast as possible).
* ``Gripper``: the gripper node's services, action, pose topic and workspace bounds.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from orienter_nodes.orchestrator.ros_client import (
    action_client, confirm_servers, service_client)
from orienter_nodes.orchestrator.server_watch import ServerWatch
from orienter_nodes.orchestrator.supervisor import NodeSpec, wait_until_ready
import strategies as fuzz
from support import PartPoseReader, spin_for  # noqa: F401 - spin_for: for the modules using these

SERVICE_TIMEOUT = 30.0    # s: a node that has not answered by then counts as hung
ACTION_TIMEOUT = 120.0    # s: a whole plan, recognition or reconfiguration
READY_TIMEOUT = 60.0      # s: a (re)started node's interfaces are visible

PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation', '/plan_registration_mark',
                                   '/plan_recognition'))
GRIPPER = NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                   ros_args=('-p', 'real_time:=false'),
                   ready_services=('/gripper/place_part', '/gripper/grasp_two_axis'),
                   ready_actions=('/gripper/execute_plan',), ready_topics=('/jaw_width',))
CAMERA = NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                  ready_services=('/camera/set_mark', '/camera/capture'))
RECOGNIZER = NodeSpec('recognizer', 'orienter_nodes.nodes.recognizer_node',
                      'config/recognizer.yaml', ready_actions=('/recognize_part',))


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


def planner_services(ros_node, start):
    """``planner(service, request)``: one of the planner node's plan services, answered by a
    supervised planner process."""
    from orienter_interfaces.srv import (
        CheckCatalogue, PlanOrientation, PlanRecognition, PlanRegistrationMark)
    nodes = Supervised(ros_node, start, PLANNER)
    clients = {name: service_client(ros_node, kind, f'/{name}') for name, kind in (
        ('plan_orientation', PlanOrientation), ('plan_recognition', PlanRecognition),
        ('plan_registration_mark', PlanRegistrationMark), ('check_catalogue', CheckCatalogue))}
    return lambda service, request: nodes.call(clients[service], request)


class Gripper:
    """Client of the gripper node: its services, its action, its ground-truth pose topic and
    the bounds of its workspace."""

    def __init__(self, ros_node, start) -> None:
        from orienter_interfaces.action import ExecutePlan
        from orienter_interfaces.srv import GraspTwoAxis, PlacePart
        self.nodes = Supervised(ros_node, start, GRIPPER)
        self.node = ros_node
        self.poses = PartPoseReader(ros_node)
        self.place_client = service_client(ros_node, PlacePart, '/gripper/place_part')
        self.grasp_client = service_client(ros_node, GraspTwoAxis, '/gripper/grasp_two_axis')
        self.action = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
        p = fuzz.node_parameters(ros_node, '/gripper', ('jaw_length', 'open_margin',
                                                        'max_part_size'))
        self.opening = p['jaw_length'] - 2 * p['open_margin']      # widest the jaws open, m
        self.reach = p['jaw_length'] / 2 + p['max_part_size']      # farthest a part pose, m

    def part_pose(self, timeout: float = 5.0):
        """The current /gripper/part_pose (``support.PartPoseReader.current``; the gripper
        publishes it at once after every change and at publish_rate)."""
        return self.poses.current(timeout)

    def place(self, part, pose):
        from orienter_interfaces.srv import PlacePart
        return self.place_request(PlacePart.Request(part=part, pose=pose))

    def place_request(self, request):
        return self.nodes.call(self.place_client, request)

    def grasp(self, request):
        return self.nodes.call(self.grasp_client, request)

    def execute(self, goal):
        return self.nodes.goal(self.action, goal)

    def check_plan_result(self, goal, result, outline: np.ndarray) -> None:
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
