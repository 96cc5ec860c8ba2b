"""``orienter topic echo <topic> [type]``: print a topic's messages, as ``ros2 topic echo``.

Each message is printed as block YAML followed by ``---``; the type is discovered from the graph
unless given, and the subscription's QoS matches every current publisher.
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_TIMEOUT
from orienter_nodes.cli.graph import discover_topic_type, hidden_node
from orienter_nodes.cli.message_yaml import import_type, message_to_yaml

HELP = 'print messages of a topic as YAML (as ros2 topic echo)'
DESCRIPTION = 'Print each message as YAML followed by ---, like ros2 topic echo.'


def add_arguments(parser) -> None:
    parser.add_argument('topic_name', help='e.g. /jaw_width')
    parser.add_argument('message_type', nargs='?', help='e.g. std_msgs/msg/Float64 '
                        '(default: discovered from the graph)')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--count', type=int, default=None,
                        help='exit after this many messages')
    parser.add_argument('--field', help='print only this field, e.g. data')
    parser.add_argument('-f', '--full-length', action='store_true',
                        help='do not truncate arrays')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds to wait for the topic to appear (default 10)')
    parser.add_argument('--timeout-total', type=float, default=None,
                        help='stop after this many seconds in all (exit 2 if too few messages)')


def matching_qos(node, topic: str):
    """QoS that receives from every current publisher (what ``ros2 topic echo`` does)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    infos = node.get_publishers_info_by_topic(topic)
    qos = QoSProfile(depth=10)
    if infos and all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos):
        qos.reliability = ReliabilityPolicy.RELIABLE
    else:
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                     for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def main(args) -> int:
    import rclpy
    with hidden_node('echo') as node:
        try:
            return _echo(rclpy, node, args)
        except KeyboardInterrupt:
            return 0


def _echo(rclpy, node, args) -> int:
    type_name = args.message_type or discover_topic_type(node, args.topic_name, args.timeout)
    if type_name is None:
        print(f"error: topic '{args.topic_name}' not found within {args.timeout} s; "
              'give its type to wait for it', file=sys.stderr)
        return EXIT_TIMEOUT
    msg_type = import_type(type_name, 'msg')
    received = []

    def on_message(msg):
        received.append(1)
        if args.field:
            value = msg
            for part in args.field.split('.'):
                value = getattr(value, part)
            print(value)
        else:
            print(message_to_yaml(msg, None if args.full_length else 128), end='')
        print('---', flush=True)

    node.create_subscription(msg_type, args.topic_name, on_message,
                             matching_qos(node, args.topic_name))
    deadline = None if args.timeout_total is None else time.monotonic() + args.timeout_total
    want = 1 if args.once else args.count
    while rclpy.ok() and (want is None or len(received) < want):
        if deadline is not None and time.monotonic() > deadline:
            break
        rclpy.spin_once(node, timeout_sec=0.1)
    if want is not None and len(received) < want:
        print(f'error: received {len(received)} of {want} message(s) before the timeout',
              file=sys.stderr)
        return EXIT_TIMEOUT
    return 0
