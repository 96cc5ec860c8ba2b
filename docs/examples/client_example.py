#!/usr/bin/env python3
"""A client of the cell in plain rclpy: plan a part, place it, run the plan with feedback, watch
the jaws.

It places a 30 x 15 mm rectangle in the simulated gripper, asks ``/plan_orientation`` for a
sensorless plan, executes it through the ``/gripper/execute_plan`` action printing the feedback,
and meanwhile counts the ``/jaw_width`` and ``/gripper/joint_states`` messages it receives. It
uses only rclpy and the message packages, no helper of the project, so it reads as what a client
written elsewhere must do (``docs/client.md``):

* the cell's service QoS (RELIABLE, KEEP_LAST 1000) on every service and action client;
* wait for each server, with a bound;
* one round trip to the server node (its ``get_parameters``) before the first call, so that a
  server that has just started does not drop the answer;
* every wait bounded by a timeout.

Run it against a running cell (``orienter_cell --keep-running --scenario none``) on the same
``ROS_DOMAIN_ID`` and ``ROS_AUTOMATIC_DISCOVERY_RANGE``. Exit code 0 when the part ended in the
predicted orientation.
"""

import math
import sys

from geometry_msgs.msg import Point32, Pose2D
from orienter_interfaces.action import ExecutePlan
from orienter_interfaces.msg import PartShape
from orienter_interfaces.srv import PlacePart, PlanOrientation
from rcl_interfaces.srv import GetParameters
import rclpy
from rclpy.action import ActionClient
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                         reliability=ReliabilityPolicy.RELIABLE)
TIMEOUT = 30.0      # s, for every wait


def wait(node, future, what):
    rclpy.spin_until_future_complete(node, future, timeout_sec=TIMEOUT)
    if not future.done():
        sys.exit(f'{what}: no answer within {TIMEOUT:g} s')
    return future.result()


def round_trip(node, server_node):
    """One answered call to the server node's parameter service (retried: the first answer of
    a new server may be the one dropped)."""
    for _ in range(10):
        probe = node.create_client(GetParameters, f'{server_node}/get_parameters',
                                   qos_profile=SERVICE_QOS)
        probe.wait_for_service(timeout_sec=TIMEOUT)
        future = probe.call_async(GetParameters.Request())
        rclpy.spin_until_future_complete(node, future, timeout_sec=1.0)
        node.destroy_client(probe)
        if future.done():
            return
    sys.exit(f'{server_node} does not answer')


def main() -> int:
    rclpy.init()
    node = rclpy.create_node('client_example')
    counts = {'/jaw_width': 0, '/gripper/joint_states': 0}
    node.create_subscription(Float64, '/jaw_width',
                             lambda m: counts.__setitem__('/jaw_width', counts['/jaw_width'] + 1),
                             10)
    node.create_subscription(
        JointState, '/gripper/joint_states',
        lambda m: counts.__setitem__('/gripper/joint_states', counts['/gripper/joint_states'] + 1),
        10)
    planner = node.create_client(PlanOrientation, '/plan_orientation', qos_profile=SERVICE_QOS)
    place = node.create_client(PlacePart, '/gripper/place_part', qos_profile=SERVICE_QOS)
    execute = ActionClient(node, ExecutePlan, '/gripper/execute_plan',
                           goal_service_qos_profile=SERVICE_QOS,
                           result_service_qos_profile=SERVICE_QOS,
                           cancel_service_qos_profile=SERVICE_QOS)
    if not (planner.wait_for_service(timeout_sec=TIMEOUT)
            and place.wait_for_service(timeout_sec=TIMEOUT)
            and execute.wait_for_server(timeout_sec=TIMEOUT)):
        sys.exit('the cell is not running on this ROS_DOMAIN_ID')
    round_trip(node, '/planner')
    round_trip(node, '/gripper')

    # The part, in metres, in its own frame (the origin at a corner).
    part = PartShape(name='rectangle')
    part.outline.points = [Point32(x=x, y=y) for x, y in
                           [(0.0, 0.0), (0.03, 0.0), (0.03, 0.015), (0.0, 0.015)]]
    plan = wait(node, planner.call_async(PlanOrientation.Request(
        part=part, angular_tolerance=math.radians(1.0))), '/plan_orientation')
    if not plan.success:
        sys.exit(f'plan refused: {plan.message}')
    print(f'plan: {plan.message}')

    # Placed with its frame's origin at (-15 mm, -7.5 mm), turned by 0.4 rad about that origin:
    # the jaws reach a part whose every point lies within the gripper's max_part_size.
    placed = wait(node, place.call_async(PlacePart.Request(
        part=part, pose=Pose2D(x=-0.015, y=-0.0075, theta=0.4))), '/gripper/place_part')
    if not placed.success:
        sys.exit(f'place refused: {placed.message}')

    def on_feedback(message):
        fb = message.feedback
        print(f'  step {fb.step_index}: jaw width {fb.jaw_width * 1000:.2f} mm')

    sent = wait(node, execute.send_goal_async(
        ExecutePlan.Goal(gripper_angles=list(plan.gripper_angles)),
        feedback_callback=on_feedback), 'execute_plan goal')
    if not sent.accepted:
        sys.exit('execute_plan goal rejected')
    result = wait(node, sent.get_result_async(), 'execute_plan result').result
    if not result.success:
        sys.exit(f'execute_plan failed: {result.message}')

    # The final orientation relative to the last gripper angle, modulo the plan's period.
    phi = math.remainder(result.final_pose.theta - plan.gripper_angles[-1], plan.period)
    error = min(abs(math.remainder(phi - f, plan.period)) for f in plan.final_orientations)
    print(f'final orientation {math.degrees(phi):.2f} deg (off the prediction by '
          f'{math.degrees(error):.3f} deg), last width {result.measured_widths[-1] * 1000:.3f} mm')
    print(f"received {counts['/jaw_width']} /jaw_width and {counts['/gripper/joint_states']} "
          '/gripper/joint_states messages')
    node.destroy_node()
    rclpy.shutdown()
    return 0 if error < math.radians(1.0) and min(counts.values()) > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
