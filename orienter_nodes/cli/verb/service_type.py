"""``orienter service type <service>``: a service's type, as ``ros2 service type``."""

from orienter_nodes.cli.graph import add_name_arguments, print_type

HELP = 'print the type of a service'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_name_arguments(parser, 'service')


def main(args) -> int:
    return print_type('service', args)
