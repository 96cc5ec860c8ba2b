"""``orienter topic type <topic>``: a topic's type, as ``ros2 topic type``."""

from orienter_nodes.cli.graph import add_name_arguments, print_type

HELP = 'print the type of a topic'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_name_arguments(parser, 'topic')


def main(args) -> int:
    return print_type('topic', args)
