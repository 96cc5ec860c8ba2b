"""``orienter node list``: the nodes of the ROS graph, as ``ros2 node list``."""

from orienter_nodes.cli.graph import add_wait_argument, list_graph

HELP = 'list the nodes in the ROS graph'
DESCRIPTION = None


def add_arguments(parser) -> None:
    parser.add_argument('-a', '--all', dest='include_hidden', action='store_true',
                        help='also list hidden nodes (the CLI\'s own)')
    parser.add_argument('-c', '--count-nodes', dest='count', action='store_true',
                        help='only print the number of nodes')
    add_wait_argument(parser)


def main(args) -> int:
    return list_graph('node', args)
