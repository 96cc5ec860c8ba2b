"""``orienter bag record [-o DIR] [-a | TOPIC ...]``: record topics to a rosbag2 bag (MCAP).

As ``ros2 bag record -s mcap``: the bag is a directory with ``<DIR>.mcap`` and ``metadata.yaml``,
every type's definition embedded, so ``ros2 bag info/play`` and Foxglove open it.  Topics are
subscribed as they appear; Ctrl-C (SIGINT) or SIGTERM ends the recording and closes the bag.
"""

from __future__ import annotations

import signal
import sys
import time

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.bag_ros import Recorder
from orienter_nodes.cli.graph import hidden_node
from orienter_nodes.errors import InputError
from orienter_nodes.recording.bag import BagWriter

HELP = 'record topics to a rosbag2 bag in MCAP storage (as ros2 bag record)'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    parser.add_argument('topics', nargs='*', metavar='TOPIC', help='topics to record')
    parser.add_argument('-a', '--all', action='store_true',
                        help='record every topic (hidden ones excepted), also those that '
                        'appear later')
    parser.add_argument('-o', '--output', default=None,
                        help="the bag directory to create (default: rosbag2_<date>_<time>)")
    parser.add_argument('-x', '--exclude', nargs='+', default=[], metavar='TOPIC',
                        help='topics not to record with -a')
    parser.add_argument('--duration', type=float, default=None,
                        help='stop after this many seconds (default: until Ctrl-C)')


_STOPS: list[int] = []


def _stop(signum, frame):
    """The first SIGINT or SIGTERM ends the recording; later ones are ignored, so that they
    cannot interrupt the closing of the bag.  A recorder whose orchestrator dies gets a burst
    of SIGTERMs (the parent-death signal, once per thread of the orchestrator)."""
    if not _STOPS:
        _STOPS.append(signum)
        raise KeyboardInterrupt


def main(args) -> int:
    from rclpy.executors import ExternalShutdownException
    if not args.all and not args.topics:
        print('error: name the topics to record, or give -a', file=sys.stderr)
        return EXIT_BAD_INPUT
    output = args.output or time.strftime('rosbag2_%Y_%m_%d-%H_%M_%S')
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, _stop)
    try:
        bag = BagWriter(output)
    except InputError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    deadline = None if args.duration is None else time.monotonic() + args.duration
    with bag, hidden_node('bag_record') as node:
        recorder = Recorder(node, bag, args.topics, args.all, args.exclude,
                            log=lambda m: print(m, flush=True))
        print(f"Recording to '{output}' (MCAP)...", flush=True)
        try:
            recorder.run(lambda: deadline is None or time.monotonic() < deadline)
        except InputError as exc:
            print(f'error: {exc}', file=sys.stderr)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
    print(f"Recorded {sum(bag.counts.values())} message(s) on {len(bag.counts)} topic(s) "
          f"to '{output}'", flush=True)
    return 0
