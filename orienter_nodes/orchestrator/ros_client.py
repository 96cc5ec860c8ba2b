"""The orchestrator's own ROS client: bounded service calls and action goals.

``call_service`` and ``run_action`` never wait longer than their timeout, and while they wait they
watch the server (``server_watch.ServerWatch``): a server that dies mid-call fails the call within
about a second with ``ServerGone`` naming the server, instead of after the whole timeout.
``service_client`` and ``action_client`` create clients with the cell's service QoS, deep enough
that a busy service cannot drop their responses (``nodes.qos``).

The first call of a client waits for a round trip to the server's node (``confirm_round_trip``):
the graph tells a client that a server is there as soon as the client has matched the server's
endpoints, but the server may not yet have matched the client's response reader. rmw_fastrtps
then waits 100 ms for that match and drops the response ("failed to send response (timeout):
client will not receive response"), so the first call after a server (re)started is lost on a
busy machine.
"""

from __future__ import annotations

import time
import weakref

import rclpy

from orienter_nodes.nodes.discovery import domain_hint
from orienter_nodes.nodes.qos import ACTION_QOS, SERVICE_QOS
from orienter_nodes.orchestrator.server_watch import ServerWatch, UNKNOWN_NODE

WATCH_PERIOD = 0.25
"""s between looks at the server while a call waits; a call answered sooner costs nothing."""

HANDSHAKE_TIMEOUT = 10.0
"""s at most that the first call of a client waits for ``confirm_round_trip``."""

_WATCHES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""One ``ServerWatch`` per client, built at its first call (a graph query) and kept."""


class CallTimeout(TimeoutError):
    """A service or action did not answer in time."""


class ServerGone(CallTimeout):
    """The server of a pending call or goal is gone: no answer will come."""


def service_client(node, srv_type, name: str):
    """A client of service ``name`` with ``SERVICE_QOS`` (no response lost under load)."""
    return node.create_client(srv_type, name, qos_profile=SERVICE_QOS)


def action_client(node, action_type, name: str, **kwargs):
    """A client of action ``name`` whose three services use ``SERVICE_QOS``."""
    from rclpy.action import ActionClient
    return ActionClient(node, action_type, name, **ACTION_QOS, **kwargs)


def confirm_round_trip(node, server_node: str, timeout: float) -> bool:
    """True once a call to ``server_node``'s ``get_parameters`` service has been answered.

    Fast DDS announces a participant's endpoints to a new peer in the order they were created,
    and the peer takes them in that order. The probe's client is created now, after every client
    ``node`` already has, so its answer shows that the server has matched all of those clients'
    response readers and will not drop their responses. Each try waits at most a second (the
    probe's own response can be the one dropped); False when ``timeout`` s pass, or when the node
    has no parameter services, in which case the caller goes on unconfirmed.
    """
    from rcl_interfaces.srv import GetParameters
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        probe = node.create_client(GetParameters, f"{server_node.rstrip('/')}/get_parameters",
                                   qos_profile=SERVICE_QOS)
        try:
            if not probe.wait_for_service(timeout_sec=min(1.0, timeout)):
                return False
            future = probe.call_async(GetParameters.Request())
            rclpy.spin_until_future_complete(node, future, timeout_sec=1.0)
            if future.done():
                return True
            probe.remove_pending_request(future)
        finally:
            node.destroy_client(probe)
    return False


def confirm_servers(node, watch: ServerWatch, timeout: float = HANDSHAKE_TIMEOUT) -> bool:
    """``confirm_round_trip`` with each server node of ``watch``; True when all answered.

    Just after a server appears the graph may know its endpoints before its node's name
    (``UNKNOWN_NODE``); the watch is read again, while ``node`` spins, until every server has a
    name or ``timeout`` s have passed.
    """
    deadline = time.monotonic() + timeout
    while not watch.servers or any(UNKNOWN_NODE in s.node for s in watch.servers):
        if time.monotonic() >= deadline:
            break
        rclpy.spin_once(node, timeout_sec=0.05)
        watch.refresh()
    names = sorted({s.node for s in watch.servers if UNKNOWN_NODE not in s.node})
    answered = [confirm_round_trip(node, server, max(1.0, deadline - time.monotonic()))
                for server in names]
    return bool(names) and all(answered)


def client_watch(node, client, build) -> ServerWatch:
    """The ``ServerWatch`` of ``client``, built by ``build()`` the first time, when a round trip
    to each of its server nodes is also confirmed (``confirm_round_trip``)."""
    watch = _WATCHES.get(client)
    if watch is None:
        watch = _WATCHES[client] = build()
        confirm_servers(node, watch)
    return watch


def wait_for_future(node, future, timeout: float, watch: ServerWatch | None = None) -> bool:
    """Spin ``node`` until ``future`` is done (True) or ``timeout`` s have passed (False).

    While it waits it looks at ``watch`` every ``WATCH_PERIOD`` s (servers that appeared since
    the last call are taken in at the first look) and raises ``ServerGone`` as soon as the server
    is gone.
    """
    deadline = time.monotonic() + timeout
    refreshed = False
    while not future.done():
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return False
        rclpy.spin_until_future_complete(node, future, timeout_sec=min(WATCH_PERIOD, remaining))
        if future.done() or watch is None:
            continue
        if not refreshed:
            watch.refresh()
            refreshed = True
        reason = watch.gone()
        if reason:
            raise ServerGone(reason)
    return True


def call_service(node, client, request, timeout: float = 10.0):
    """Call a service and wait at most ``timeout`` s for its response (never forever).

    Raises ``CallTimeout`` when there is no answer in time and ``ServerGone`` as soon as the
    server dies; either way the request is forgotten, so a late answer is dropped.
    """
    if not client.wait_for_service(timeout_sec=timeout):
        raise CallTimeout(f"service '{client.srv_name}' is not available; "
                          f"{domain_hint(node.context.get_domain_id())}")
    watch = client_watch(node, client, lambda: ServerWatch.for_service(node, client))
    future = client.call_async(request)
    try:
        done = wait_for_future(node, future, timeout, watch)
    finally:
        if not future.done():
            client.remove_pending_request(future)
    if not done:
        raise CallTimeout(f"service '{client.srv_name}' did not answer within {timeout:g} s")
    return future.result()


def run_action(node, client, goal, timeout: float = 60.0, on_feedback=None):
    """Send an action goal, wait for its result; returns (accepted, result or None).

    ``timeout`` bounds the goal request and, separately, the wait for the result;
    ``ServerGone`` is raised as soon as the action server dies in either. A goal whose result
    does not come in time is cancelled before ``CallTimeout`` is raised, so that the server
    does not go on working for a caller that has stopped waiting (and refusing the next goal).
    """
    name = client._action_name
    if not client.wait_for_server(timeout_sec=timeout):
        raise CallTimeout(f"action server '{name}' is not available; "
                          f"{domain_hint(node.context.get_domain_id())}")
    watch = client_watch(node, client, lambda: ServerWatch.for_action(node, client, name))
    send = client.send_goal_async(goal, feedback_callback=on_feedback)
    if not wait_for_future(node, send, timeout, watch):
        raise CallTimeout(f"action server '{name}' did not answer the goal request")
    handle = send.result()
    if not handle.accepted:
        return False, None
    result_future = handle.get_result_async()
    if not wait_for_future(node, result_future, timeout, watch):
        handle.cancel_goal_async()          # the request goes out now; its answer is not awaited
        raise CallTimeout(f"action '{name}' did not finish within {timeout:g} s; the goal was "
                          'cancelled')
    return True, result_future.result().result


class ParameterUnavailable(LookupError):
    """A node's parameter could not be read: the node is not there or has no such parameter."""


def get_parameter(node, node_name: str, name: str, timeout: float = 5.0):
    """The value of parameter ``name`` of the node ``node_name`` (fully qualified, e.g.
    ``/gripper``), read through its ``get_parameters`` service with ``call_service``.

    Raises ``ParameterUnavailable`` when the node does not appear within ``timeout`` s or does
    not have the parameter, ``CallTimeout`` when it does not answer in time.
    """
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python
    service = f"{node_name.rstrip('/')}/get_parameters"
    client = service_client(node, GetParameters, service)
    try:
        if not client.wait_for_service(timeout_sec=timeout):
            raise ParameterUnavailable(f'node {node_name} is not available (no service {service} '
                                       f'within {timeout:g} s), so its {name} is unknown')
        response = call_service(node, client, GetParameters.Request(names=[name]), timeout)
    finally:
        node.destroy_client(client)
    value = parameter_value_to_python(response.values[0]) if len(response.values) == 1 else None
    if value is None:
        raise ParameterUnavailable(f'node {node_name} has no parameter {name}')
    return value
