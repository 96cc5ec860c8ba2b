"""``orienter action list``: the actions of the ROS graph, as ``ros2 action list``."""

from orienter_nodes.cli.graph import add_list_arguments, list_graph

HELP = 'list the actions in the ROS graph'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_list_arguments(parser, 'action')


def main(args) -> int:
    return list_graph('action', args)
