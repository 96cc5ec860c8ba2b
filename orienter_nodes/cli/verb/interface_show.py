"""``orienter interface show <type>``: a type's definition with its nested types expanded, as
``ros2 interface show``; ``-`` reads the type from standard input (``orienter topic type
/jaw_width | orienter interface show -``)."""

import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.interfaces import definition_lines, interface_files

HELP = 'print the definition of a message, service or action type'
DESCRIPTION = None


def add_arguments(parser) -> None:
    parser.add_argument('type', help="e.g. orienter_interfaces/srv/PlanOrientation ('-': stdin)")
    comments = parser.add_mutually_exclusive_group()
    comments.add_argument('--all-comments', action='store_true',
                          help='show the comments of nested definitions too')
    comments.add_argument('--no-comments', action='store_true',
                          help='show no comments or blank lines')


def main(args) -> int:
    type_name = sys.stdin.readline().strip() if args.type == '-' else args.type
    try:
        lines = definition_lines(type_name, not args.no_comments, args.all_comments,
                                 interface_files())
    except LookupError as exc:
        print(f'error: {exc.args[0]}', file=sys.stderr)
        return EXIT_BAD_INPUT
    print('\n'.join(lines))
    return 0
