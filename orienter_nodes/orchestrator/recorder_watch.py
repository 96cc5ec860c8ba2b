"""Wait for the cell's recorder (``orienter bag record -a``) before the parts of a run it must hold.

The recorder subscribes to topics as it discovers them, and a message published before its
subscription has matched is not in the bag (unless latched).  ``orienter_cell --record``
therefore waits twice, each time for the recorder's own node (found by name: another
subscriber on the domain proves nothing):

* before any node starts, until the recorder subscribes to ``/rosout``: a node's first log
  lines are kept for late subscribers only 10 s (the rosout QoS's lifespan);
* once the nodes are ready and before the first scenario, until it subscribes to every topic
  it will record that has a publisher (``missing_subscriptions``).

Both waits are bounded; what is still missing then is reported, and the run goes on.
"""

from __future__ import annotations

import time
from typing import Callable

from orienter_nodes.recording.topics import select_topics

POLL_PERIOD = 0.1
"""s between two looks at the graph."""


def recorder_node(pid: int) -> str:
    """The recorder's node name: the CLI's hidden node ``_orienter_cli_<verb>_<pid>``
    (``cli.graph.hidden_node``) of verb ``bag_record``."""
    return f'_orienter_cli_bag_record_{pid}'


def missing_subscriptions(node, recorder: str, topics=None) -> list[str]:
    """The topics (default: all it records that have a publisher) that node ``recorder`` has
    no subscription on yet, as ``node`` sees the graph."""
    if topics is None:
        topics = [t for t in select_topics(node.get_topic_names_and_types(), all_topics=True)
                  if node.count_publishers(t) > 0]
    return [t for t in topics
            if not any(i.node_name == recorder for i in node.get_subscriptions_info_by_topic(t))]


def wait_for_recorder(rclpy, node, pid: int, timeout: float, topics=None,
                      log: Callable[[str], None] = print) -> list[str]:
    """Spin ``node`` until the recorder of process ``pid`` subscribes to ``topics`` (see
    ``missing_subscriptions``), at most ``timeout`` s; returns (and logs) what is still
    missing."""
    recorder = recorder_node(pid)
    deadline = time.monotonic() + timeout
    missing = missing_subscriptions(node, recorder, topics)
    while missing and time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=POLL_PERIOD)
        missing = missing_subscriptions(node, recorder, topics)
    if missing:
        log(f'  warning: after {timeout:g} s the recorder has not subscribed to '
            f"{', '.join(missing)}; what they carried until then is not in the bag")
    return missing
