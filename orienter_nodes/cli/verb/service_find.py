"""``orienter service find <type>``: the services of one type, as ``ros2 service find``."""

from orienter_nodes.cli.graph import add_find_arguments, find_by_type

HELP = 'list the services of a given type'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_find_arguments(parser, 'service')


def main(args) -> int:
    return find_by_type('service', args)
