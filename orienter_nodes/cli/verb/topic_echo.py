"""``orienter topic echo <topic> [type]``: print a topic's messages, as ``ros2 topic echo``.

Each message is printed as block YAML followed by ``---`` (``--csv``: one line of values); the
type is discovered from the graph unless given, and the subscription's QoS matches every current
publisher unless ``--qos-*`` says otherwise. ``--timeout`` bounds the wait for the topic and,
with ``--once`` or ``--count``, the wait for its messages: a silent topic ends with exit status 2.
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_TIMEOUT
from orienter_nodes.cli.graph import discover_topic_type, hidden_node, interrupted, not_found
from orienter_nodes.cli.message_yaml import (
    field_value, import_type, message_to_csv, value_to_yaml)
from orienter_nodes.cli.topic_qos import add_qos_arguments, subscription_qos

HELP = 'print messages of a topic as YAML (as ros2 topic echo)'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    parser.add_argument('topic_name', help='e.g. /jaw_width')
    parser.add_argument('message_type', nargs='?', help='e.g. std_msgs/msg/Float64 '
                        '(default: discovered from the graph)')
    add_qos_arguments(parser, 'subscribe')
    parser.add_argument('--csv', action='store_true', help='print each message as CSV')
    parser.add_argument('--field', help='print only this field, e.g. position or header.stamp')
    parser.add_argument('-f', '--full-length', action='store_true',
                        help='do not truncate arrays')
    parser.add_argument('-l', '--truncate-length', type=int, default=128,
                        help='array items printed before "..." (default 128)')
    parser.add_argument('--no-arr', action='store_true', help='do not print array fields')
    parser.add_argument('--once', action='store_true', help='print one message and exit')
    parser.add_argument('--count', type=int, default=None,
                        help='exit after this many messages')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='s to wait for the topic and, with --once or --count, for each '
                        'message (default 10)')
    parser.add_argument('--timeout-total', type=float, default=None,
                        help='stop after this many seconds in all (exit 2 if too few messages)')


def main(args) -> int:
    import rclpy
    with hidden_node('echo') as node:
        try:
            return _echo(rclpy, node, args)
        except interrupted():
            return 0


def _echo(rclpy, node, args) -> int:
    type_name = args.message_type or discover_topic_type(node, args.topic_name, args.timeout)
    if type_name is None:
        return not_found(f"topic '{args.topic_name}' not found within {args.timeout:g} s; "
                         'give its type to wait for it')
    msg_type = import_type(type_name, 'msg')
    field_value(msg_type(), args.field)                 # a wrong field is refused up front
    truncate = None if args.full_length else args.truncate_length
    received = []

    def on_message(msg):
        received.append(1)
        value = field_value(msg, args.field)
        if args.csv and hasattr(value, 'get_fields_and_field_types'):
            print(message_to_csv(value, truncate, args.no_arr), flush=True)
            return
        print(value_to_yaml(value, truncate, args.no_arr), end='---\n', flush=True)

    node.create_subscription(msg_type, args.topic_name, on_message,
                             subscription_qos(node, args.topic_name, args))
    want = 1 if args.once else args.count
    start = time.monotonic()
    while rclpy.ok() and (want is None or len(received) < want):
        now = time.monotonic()
        if args.timeout_total is not None and now - start > args.timeout_total:
            break
        if want is not None and now - start > args.timeout * (len(received) + 1):
            break                                       # a silent topic: --timeout per message
        rclpy.spin_once(node, timeout_sec=0.1)
    if want is not None and len(received) < want:
        print(f"error: received {len(received)} of {want} message(s) on '{args.topic_name}' "
              f'before the timeout', file=sys.stderr)
        return EXIT_TIMEOUT
    return 0
