"""``orienter service list``: the services of the ROS graph, as ``ros2 service list``."""

from orienter_nodes.cli.graph import list_verb

HELP = 'list the services in the ROS graph'
DESCRIPTION = None
add_arguments, main = list_verb('service')
