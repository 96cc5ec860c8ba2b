"""``orienter topic hz <topic> [type]``: the rate of a topic, as ``ros2 topic hz``.

Once a second it prints the average rate over the last ``--window`` messages and the min, max
and standard deviation of the intervals between them, measured on this machine's monotonic
clock at arrival. ``--duration`` ends it (default: Ctrl-C).
"""

from __future__ import annotations

import collections
import statistics
import time

from orienter_nodes.cli.graph import discover_topic_type, hidden_node, interrupted, not_found
from orienter_nodes.cli.message_yaml import import_type
from orienter_nodes.cli.topic_qos import add_qos_arguments, subscription_qos

HELP = 'print the publishing rate of a topic'
DESCRIPTION = __doc__.split('\n\n')[1]
REPORT_PERIOD = 1.0   # s between two printed rates, as ros2cli


def add_arguments(parser) -> None:
    parser.add_argument('topic_name', help='e.g. /jaw_width')
    parser.add_argument('message_type', nargs='?', help='default: discovered from the graph')
    parser.add_argument('-w', '--window', type=int, default=10000,
                        help='messages the statistics are taken over (default 10000)')
    add_qos_arguments(parser, 'subscribe')
    parser.add_argument('--duration', type=float, default=None,
                        help='stop after this many seconds (default: run until Ctrl-C)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='s to wait for the topic to appear (default 10)')


def rate_line(arrivals) -> str | None:
    """ros2cli's report of arrival times (s): ``average rate: R\\n\\tmin: ..s max: ..s std dev:
    ..s window: N``; None with fewer than two arrivals."""
    deltas = [b - a for a, b in zip(arrivals, list(arrivals)[1:])]
    if not deltas or sum(deltas) <= 0:
        return None
    mean = sum(deltas) / len(deltas)
    return (f'average rate: {1.0 / mean:.3f}\n\tmin: {min(deltas):.3f}s max: '
            f'{max(deltas):.3f}s std dev: {statistics.pstdev(deltas):.5f}s window: '
            f'{len(arrivals)}')


def main(args) -> int:
    import rclpy
    with hidden_node('hz') as node:
        type_name = args.message_type or discover_topic_type(node, args.topic_name,
                                                             args.timeout)
        if type_name is None:
            return not_found(f"topic '{args.topic_name}' not found within {args.timeout:g} s")
        arrivals = collections.deque(maxlen=max(2, args.window))
        node.create_subscription(import_type(type_name, 'msg'), args.topic_name,
                                 lambda _msg: arrivals.append(time.monotonic()),
                                 subscription_qos(node, args.topic_name, args))
        start = last_report = time.monotonic()
        try:
            while args.duration is None or time.monotonic() - start < args.duration:
                rclpy.spin_once(node, timeout_sec=0.05)
                if time.monotonic() - last_report >= REPORT_PERIOD:
                    last_report = time.monotonic()
                    line = rate_line(arrivals)
                    if line:
                        print(line, flush=True)
        except interrupted():
            pass
    return 0
