"""Whether the process behind a DDS endpoint on this host is still alive.

A process killed without a goodbye (``kill -9``, a crash) stays in the ROS graph until its DDS
participant's lease expires: 20 s with Fast DDS's defaults. On one host the process itself can
be asked sooner: Fast DDS writes the low 16 bits of the process id into the GUID prefix of every
endpoint (bytes 4-5, little endian, after the vendor id 0x010f and a 2-byte host id), and the
graph gives the GUID of every endpoint (``TopicEndpointInfo.endpoint_gid``). Once no process on
this host with those low bits is alive any more (gone, or a zombie), the endpoint's process is
dead. A reused pid can only make the probe say "alive", so it only ever speeds up a verdict the
graph reaches later. Used by ``orchestrator.server_watch`` (a server behind a pending call) and
by ``hex_world_node`` (the host process of silent module nodes).
"""

from __future__ import annotations

import os

FAST_DDS_VENDOR = bytes((0x01, 0x0F))
PID_MASK = 0xFFFF


def process_alive(pid: int) -> bool:
    """True while ``pid`` exists and is not a zombie (a killed child nobody reaped yet)."""
    try:
        with open(f'/proc/{pid}/stat', 'rb') as stat:
            return stat.read().rsplit(b')', 1)[1].split()[0] != b'Z'
    except (OSError, IndexError):
        return False


def pids_matching(low_bits: int) -> frozenset[int]:
    """Live processes of this host whose pid has these low 16 bits."""
    try:
        entries = os.listdir('/proc')
    except OSError:
        return frozenset()
    return frozenset(int(e) for e in entries if e.isdigit() and int(e) & PID_MASK == low_bits
                     and process_alive(int(e)))


def fast_dds_pid_bits(gid, host: bytes | None) -> int | None:
    """The low 16 bits of the pid in a Fast DDS endpoint GUID on ``host``; else None."""
    gid = bytes(gid)
    if host is None or len(gid) < 6 or gid[:2] != FAST_DDS_VENDOR or gid[2:4] != host:
        return None
    return int.from_bytes(gid[4:6], 'little')


def fast_dds_host(gid) -> bytes | None:
    """The 2-byte host id of a Fast DDS endpoint GUID (None for another DDS vendor)."""
    gid = bytes(gid)
    return gid[2:4] if len(gid) >= 4 and gid[:2] == FAST_DDS_VENDOR else None


def endpoint_pids(gid, host: bytes | None) -> frozenset[int]:
    """The live processes that may own endpoint ``gid``, if it is a Fast DDS one on ``host``."""
    bits = fast_dds_pid_bits(gid, host)
    return pids_matching(bits) if bits is not None else frozenset()


class PublisherProcesses:
    """The processes of the nodes publishing on ``topic``, learnt from the graph by ``learn``.

    ``gone(names)`` says which of those nodes are known to be dead: every process that may own
    their publishers has exited (the probe above, this host only), or the node has left the
    graph (any host; slower after a kill). A node not learnt is never called dead.
    """

    def __init__(self, node, topic: str) -> None:
        self.node, self.topic = node, node.resolve_topic_name(topic)
        self.pids: dict[str, frozenset[int]] = {}

    def learn(self) -> None:
        """Read the publishers of the topic and the processes they live in, now."""
        me = self.node.get_name()
        own = [info.endpoint_gid for info in
               self.node.get_subscriptions_info_by_topic(self.topic)
               + self.node.get_publishers_info_by_topic(self.topic) if info.node_name == me]
        host = fast_dds_host(own[0]) if own else None
        pids: dict[str, frozenset[int]] = {}
        for info in self.node.get_publishers_info_by_topic(self.topic):
            found = endpoint_pids(info.endpoint_gid, host)
            pids[info.node_name] = pids.get(info.node_name, frozenset()) | found
        self.pids = pids

    def gone(self, names) -> list[str]:
        """The nodes among ``names`` known to be dead (see the class docstring)."""
        names = [name for name in names if name in self.pids]
        if not names:
            return []
        in_graph = set(self.node.get_node_names())
        return [name for name in names if name not in in_graph or (
            self.pids[name] and not any(process_alive(p) for p in self.pids[name]))]
