"""``orienter service list``: the services of the ROS graph, as ``ros2 service list``."""

from orienter_nodes.cli.graph import add_list_arguments, list_graph

HELP = 'list the services in the ROS graph'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_list_arguments(parser, 'service')


def main(args) -> int:
    return list_graph('service', args)
