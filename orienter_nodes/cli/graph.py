"""What every CLI verb needs of the ROS graph: a hidden node and bounded waits for discovery.

Discovery has no end signal, so each wait here is bounded: by the caller's timeout, or for the
list verbs by ``--wait`` and a stable graph.
"""

from __future__ import annotations

import contextlib
import time

STABLE_GRAPH_S = 0.5   # list verbs: the graph must stop growing for this long


@contextlib.contextmanager
def hidden_node(name: str):
    """An rclpy context and a node whose name starts with ``_`` (hidden from the graph's lists);
    both are shut down on leaving."""
    import rclpy
    rclpy.init(args=None)
    node = rclpy.create_node(f'_orienter_cli_{name}_{int(time.time() * 1000) % 100000}')
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def discover_topic_type(node, topic: str, timeout: float) -> str | None:
    """The first type the graph lists for ``topic``, or None if it does not appear in time."""
    import rclpy
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for name, types in node.get_topic_names_and_types():
            if name == topic and types:
                return types[0]
        rclpy.spin_once(node, timeout_sec=0.05)
    return None


def settled_graph(node, kind: str, wait: float) -> list[tuple[str, list[str]]]:
    """The (name, types) of every ``kind`` ('service' or 'topic') discovered after ``wait`` s.

    Spins for ``wait`` seconds, then on while the graph still grows (a loaded machine can take
    longer than usual), at most three times as long.
    """
    import rclpy

    def graph():
        return (node.get_service_names_and_types() if kind == 'service'
                else node.get_topic_names_and_types())

    start = time.monotonic()
    seen, last_change = 0, start
    while True:
        rclpy.spin_once(node, timeout_sec=0.05)
        now = time.monotonic()
        count = len(graph())
        if count != seen:
            seen, last_change = count, now
        if now - start >= wait and now - last_change >= STABLE_GRAPH_S:
            break
        if now - start >= 3 * wait:
            break
    return graph()


def add_list_arguments(parser, kind: str) -> None:
    """The options of ``orienter service list`` / ``orienter topic list``."""
    parser.add_argument('-t', '--show-types', action='store_true', help=f'show {kind} types')
    parser.add_argument('--wait', type=float, default=2.0,
                        help='least discovery time in s (default 2)')


def list_graph(kind: str, args) -> int:
    """Print the discovered services or topics, sorted, with their types if asked."""
    with hidden_node('list') as node:
        for name, types in sorted(settled_graph(node, kind, args.wait)):
            print(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return 0
