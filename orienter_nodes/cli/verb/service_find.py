"""``orienter service find <type>``: the services of one type, as ``ros2 service find``."""

from orienter_nodes.cli.graph import find_verb

HELP = 'list the services of a given type'
DESCRIPTION = None
add_arguments, main = find_verb('service')
