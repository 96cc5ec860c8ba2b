"""Notice that the server behind a pending service call or action goal is gone.

A server that exits cleanly leaves the ROS graph at once, but one killed without a goodbye
(``kill -9``, a crash) stays in the graph until its DDS participant's lease expires (20 s with
Fast DDS's defaults), during which ``service_is_ready()`` still says yes. The cell runs on one
host (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``), so ``ServerWatch`` also probes the server's
process (``nodes.process_probe``) through the GUID of the server's request reader.

The probe is used only for a server on this host (same host id as this process's own endpoint)
whose process was seen alive when the watch first met it (so a server in another pid namespace is
left to the graph). With any rmw and host, ``service_is_ready()`` turning false (the server left
the graph) is a verdict too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable
import weakref

from orienter_nodes.nodes.process_probe import endpoint_pids, fast_dds_host, process_alive

UNKNOWN_NODE = '_NODE_NAME_UNKNOWN_'
"""rmw's node name of an endpoint whose participant's node list has not arrived yet."""


@dataclass(frozen=True)
class ServerEndpoint:
    """One server of the watched service: its node and the candidate pids of its process."""

    node: str                    # fully qualified node name
    pids: frozenset[int]         # live processes matching the GUID's pid bits when met


def request_topic(service_name: str) -> str:
    """The DDS topic of a service's requests (rmw_fastrtps and rmw_cyclonedds mangling)."""
    return f'rq{service_name}Request'


def _qualified(namespace: str, name: str) -> str:
    return f"{namespace.rstrip('/')}/{name}"


class ServerWatch:
    """Says whether the server(s) of one service are gone (``gone()`` returns the reason).

    ``what`` names the interface in the reason ("service '/plan_orientation'"), ``topic`` is the
    DDS topic of its requests and ``is_ready`` the client's own availability check, a bound
    method (``Client.service_is_ready``, ``ActionClient.server_is_ready``) held weakly, so that a
    watch kept beside its client does not keep the client alive. Build it with
    ``for_service`` or ``for_action`` before the call is sent (it must see the server's process
    alive once) and keep it for the client's later calls; ``refresh()`` takes in servers that
    appeared since.
    """

    def __init__(self, node, what: str, topic: str, is_ready: Callable[[], bool]) -> None:
        self.node = node
        self.what = what
        self.topic = topic
        self._is_ready = weakref.WeakMethod(is_ready)
        me = _qualified(node.get_namespace(), node.get_name())
        own = [bytes(info.endpoint_gid)
               for info in node.get_publishers_info_by_topic(topic, no_mangle=True)
               if _qualified(info.node_namespace, info.node_name) == me]
        self._host = fast_dds_host(own[0]) if own else None
        self._known: dict[bytes, ServerEndpoint] = {}
        self.servers: tuple[ServerEndpoint, ...] = ()
        self.refresh()

    @classmethod
    def for_service(cls, node, client) -> 'ServerWatch':
        name = client.service_name
        return cls(node, f"service '{name}'", request_topic(name), client.service_is_ready)

    @classmethod
    def for_action(cls, node, client, action_name: str) -> 'ServerWatch':
        name = node.resolve_topic_name(action_name)
        return cls(node, f"action '{name}'", request_topic(f'{name}/_action/send_goal'),
                   client.server_is_ready)

    def refresh(self) -> None:
        """Read the servers from the graph; a server met for the first time has its process
        looked up now, one met before keeps the processes seen then."""
        known = {}
        for info in self.node.get_subscriptions_info_by_topic(self.topic, no_mangle=True):
            gid = bytes(info.endpoint_gid)
            seen = self._known.get(gid)
            name = _qualified(info.node_namespace, info.node_name)
            if seen is not None and info.node_name == UNKNOWN_NODE:
                name = seen.node            # a name the graph has not (re)learnt yet
            known[gid] = ServerEndpoint(name, seen.pids if seen else self._pids_of(gid))
        self._known = known
        self.servers = tuple(known.values())

    def _pids_of(self, gid: bytes) -> frozenset[int]:
        return endpoint_pids(gid, self._host)

    def server_names(self) -> str:
        return ', '.join(sorted({f"'{s.node}'" for s in self.servers})) or '(none seen)'

    def gone(self) -> str | None:
        """Why the server is gone, or None while it may still answer."""
        is_ready = self._is_ready()
        if is_ready is not None and not is_ready():
            return f'{self.what}: its server node {self.server_names()} left the ROS graph'
        if self.servers and all(s.pids and not any(process_alive(p) for p in s.pids)
                                for s in self.servers):
            pids = ', '.join(str(p) for s in self.servers for p in sorted(s.pids))
            return (f'{self.what}: the process of its server node {self.server_names()} '
                    f'(pid {pids}) has exited')
        return None
