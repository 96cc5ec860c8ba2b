"""``orienter topic list``: the topics of the ROS graph, as ``ros2 topic list``."""

from orienter_nodes.cli.graph import add_list_arguments, list_graph

HELP = 'list the topics in the ROS graph'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_list_arguments(parser, 'topic')


def main(args) -> int:
    return list_graph('topic', args)
