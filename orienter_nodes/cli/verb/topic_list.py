"""``orienter topic list``: the topics of the ROS graph, as ``ros2 topic list``."""

from orienter_nodes.cli.graph import list_verb

HELP = 'list the topics in the ROS graph'
DESCRIPTION = None
add_arguments, main = list_verb('topic')
