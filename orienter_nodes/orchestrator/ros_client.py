"""The orchestrator's own ROS client: bounded service calls and action goals.

``call_service`` and ``run_action`` never wait longer than their timeout, and while they wait they
watch the server (``server_watch.ServerWatch``): a server that dies mid-call fails the call within
about a second with ``ServerGone`` naming the server, instead of after the whole timeout.
``service_client`` creates clients with the cell's service QoS, deep enough that a busy service
cannot drop their responses (``nodes.qos``).
"""

from __future__ import annotations

import time
import weakref

import rclpy

from orienter_nodes.nodes.qos import SERVICE_QOS
from orienter_nodes.orchestrator.server_watch import ServerWatch

WATCH_PERIOD = 0.25
"""s between looks at the server while a call waits; a call answered sooner costs nothing."""

_WATCHES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
"""One ``ServerWatch`` per client, built at its first call (a graph query) and kept."""


class CallTimeout(TimeoutError):
    """A service or action did not answer in time."""


class ServerGone(CallTimeout):
    """The server of a pending call or goal is gone: no answer will come."""


def service_client(node, srv_type, name: str):
    """A client of service ``name`` with ``SERVICE_QOS`` (no response lost under load)."""
    return node.create_client(srv_type, name, qos_profile=SERVICE_QOS)


def client_watch(client, build) -> ServerWatch:
    """The ``ServerWatch`` of ``client``, built by ``build()`` the first time."""
    watch = _WATCHES.get(client)
    if watch is None:
        watch = _WATCHES[client] = build()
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
        raise CallTimeout(f"service '{client.srv_name}' is not available")
    watch = client_watch(client, lambda: ServerWatch.for_service(node, client))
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
    ``ServerGone`` is raised as soon as the action server dies in either.
    """
    name = client._action_name
    if not client.wait_for_server(timeout_sec=timeout):
        raise CallTimeout(f"action server '{name}' is not available")
    watch = client_watch(client, lambda: ServerWatch.for_action(node, client, name))
    send = client.send_goal_async(goal, feedback_callback=on_feedback)
    if not wait_for_future(node, send, timeout, watch):
        raise CallTimeout(f"action server '{name}' did not answer the goal request")
    handle = send.result()
    if not handle.accepted:
        return False, None
    result_future = handle.get_result_async()
    if not wait_for_future(node, result_future, timeout, watch):
        raise CallTimeout(f"action '{name}' did not finish within {timeout:g} s")
    return True, result_future.result().result
