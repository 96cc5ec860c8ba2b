"""``orienter topic pub <topic> <type> [values]``: publish a message, as ``ros2 topic pub``.

Publishes at ``--rate`` Hz until Ctrl-C, or ``--once`` / ``--times N`` and then exits; with
those it first waits (at most ``--timeout`` s) for a subscriber, and a reliable publisher waits
(as long again at most) until its subscribers have acknowledged every message before it exits,
so no message is lost to a subscriber whose side of discovery is still under way.
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.graph import hidden_node, interrupted
from orienter_nodes.cli.message_yaml import add_message_arguments, filled, import_type
from orienter_nodes.cli.topic_qos import add_qos_arguments, publisher_qos

HELP = 'publish a message on a topic (as ros2 topic pub)'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    add_message_arguments(parser, 'topic', ('/cmd', 'std_msgs/msg/Float64', '{data: 0.02}'))
    parser.add_argument('-r', '--rate', type=float, default=1.0,
                        help='publishing rate in Hz (default 1)')
    parser.add_argument('-p', '--print', type=int, default=1,
                        help='only print every N-th message (0: none; default 1)')
    times = parser.add_mutually_exclusive_group()
    times.add_argument('-1', '--once', action='store_true', help='publish one message and exit')
    times.add_argument('-t', '--times', type=int, default=0,
                       help='publish this many messages and exit (default 0: forever)')
    parser.add_argument('-w', '--wait-matching-subscriptions', type=int, default=None,
                        help='subscribers to wait for first (default 1 with --once/--times)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='s at most to wait for the subscribers (default 10)')
    parser.add_argument('--keep-alive', type=float, default=0.1,
                        help='s to stay up after the last message (default 0.1)')
    add_qos_arguments(parser, 'publish')


def main(args) -> int:
    if args.rate <= 0:
        print('error: --rate must be greater than zero', file=sys.stderr)
        return EXIT_BAD_INPUT
    import rclpy
    msg_type = import_type(args.message_type, 'msg')
    msg = filled(msg_type(), args, 'values')
    count = 1 if args.once else args.times
    wait_for = args.wait_matching_subscriptions
    wait_for = (1 if count else 0) if wait_for is None else wait_for
    with hidden_node('pub') as node:
        publisher = node.create_publisher(msg_type, args.topic_name, publisher_qos(args))
        deadline = time.monotonic() + args.timeout
        while publisher.get_subscription_count() < wait_for and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        print('publisher: beginning loop')
        sent = 0
        try:
            while count == 0 or sent < count:
                publisher.publish(msg)
                sent += 1
                if args.print and sent % args.print == 0:
                    print(f'publishing #{sent}: {msg!r}\n', flush=True)
                if count == 0 or sent < count:
                    time.sleep(1.0 / args.rate)
            _wait_for_acknowledgements(publisher, args.timeout)
            time.sleep(args.keep_alive)
        except interrupted():
            pass
    return 0


def _wait_for_acknowledgements(publisher, timeout: float) -> None:
    """A reliable publisher's samples acknowledged by every matched subscription (at most
    ``timeout`` s): the writer that discovered a reader first would otherwise exit before the
    reader had matched it and asked for them again."""
    from rclpy.duration import Duration
    from rclpy.qos import ReliabilityPolicy
    if publisher.qos_profile.reliability == ReliabilityPolicy.RELIABLE:
        publisher.wait_for_all_acked(Duration(seconds=timeout))
