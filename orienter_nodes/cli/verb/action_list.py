"""``orienter action list``: the actions of the ROS graph, as ``ros2 action list``."""

from orienter_nodes.cli.graph import list_verb

HELP = 'list the actions in the ROS graph'
DESCRIPTION = None
add_arguments, main = list_verb('action')
