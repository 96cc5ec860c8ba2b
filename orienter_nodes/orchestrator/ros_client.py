"""The orchestrator's own ROS client: bounded service calls and action goals.

``service_client`` creates clients with the cell's service QoS, deep enough that a busy service
cannot drop their responses (``nodes.service_qos``).
"""

from __future__ import annotations

import rclpy

from orienter_nodes.nodes.service_qos import SERVICE_QOS


class CallTimeout(TimeoutError):
    """A service or action did not answer in time."""


def service_client(node, srv_type, name: str):
    """A client of service ``name`` with ``SERVICE_QOS`` (no response lost under load)."""
    return node.create_client(srv_type, name, qos_profile=SERVICE_QOS)


def call_service(node, client, request, timeout: float = 10.0):
    """Call a service and wait at most ``timeout`` s for its response (never forever)."""
    if not client.wait_for_service(timeout_sec=timeout):
        raise CallTimeout(f"service '{client.srv_name}' is not available")
    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if not future.done():
        client.remove_pending_request(future)
        raise CallTimeout(f"service '{client.srv_name}' did not answer within {timeout:g} s")
    return future.result()


def run_action(node, client, goal, timeout: float = 60.0, on_feedback=None):
    """Send an action goal, wait for its result; returns (accepted, result or None)."""
    if not client.wait_for_server(timeout_sec=timeout):
        raise CallTimeout(f"action server '{client._action_name}' is not available")
    send = client.send_goal_async(goal, feedback_callback=on_feedback)
    rclpy.spin_until_future_complete(node, send, timeout_sec=timeout)
    if not send.done():
        raise CallTimeout('the action server did not answer the goal request')
    handle = send.result()
    if not handle.accepted:
        return False, None
    result_future = handle.get_result_async()
    rclpy.spin_until_future_complete(node, result_future, timeout_sec=timeout)
    if not result_future.done():
        raise CallTimeout(f'the action did not finish within {timeout:g} s')
    return True, result_future.result().result
