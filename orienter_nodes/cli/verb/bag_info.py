"""``orienter bag info DIR``: what a rosbag2 bag holds, printed as ``ros2 bag info`` prints it."""

from __future__ import annotations

import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.errors import InputError
from orienter_nodes.recording.bag import format_info, read_info

HELP = 'print what a bag holds (as ros2 bag info)'
DESCRIPTION = 'Files, size, storage, duration, start and end, and each topic with its type and ' \
    'message count, as ros2 bag info prints them.'


def add_arguments(parser) -> None:
    parser.add_argument('bag_path', help='the bag directory (holding metadata.yaml)')
    parser.add_argument('-t', '--topic-name', action='store_true',
                        help='print only the topic names')


def main(args) -> int:
    try:
        info = read_info(args.bag_path)
    except InputError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.topic_name:
        for topic in sorted(t.name for t in info.topics):
            print(topic)
    else:
        print(format_info(info), end='')
    return 0
