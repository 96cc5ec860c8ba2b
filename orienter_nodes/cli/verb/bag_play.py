"""``orienter bag play DIR [--rate R] [--topics ...]``: republish a bag with its recorded timing.

As ``ros2 bag play``: each topic is published with the QoS its publishers offered while
recording, message after message at the recorded intervals divided by ``--rate``.
"""

from __future__ import annotations

import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.bag_ros import play
from orienter_nodes.cli.graph import hidden_node
from orienter_nodes.errors import InputError
from orienter_nodes.recording.playback import check_rate

HELP = 'republish a bag with its recorded timing (as ros2 bag play)'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    parser.add_argument('bag_path', help='the bag directory (holding metadata.yaml)')
    parser.add_argument('-r', '--rate', type=float, default=1.0,
                        help='playback speed factor (default 1: as recorded)')
    parser.add_argument('--topics', nargs='+', default=[], metavar='TOPIC',
                        help='replay only these topics')
    parser.add_argument('--wait-for-subscribers', type=float, default=None, metavar='SECONDS',
                        help='first wait, at most this long, until every topic has a subscriber')


def main(args) -> int:
    import rclpy
    from rclpy.executors import ExternalShutdownException
    try:
        check_rate(args.rate)
        with hidden_node('bag_play') as node:
            count = play(node, args.bag_path, args.rate, args.topics, args.wait_for_subscribers,
                         keep_going=rclpy.ok, log=lambda m: print(m, file=sys.stderr))
    except InputError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    except (KeyboardInterrupt, ExternalShutdownException):     # Ctrl-C, SIGTERM
        return 0
    print(f'Played {count} message(s) from {args.bag_path}', flush=True)
    return 0
