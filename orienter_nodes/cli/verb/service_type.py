"""``orienter service type <service>``: a service's type, as ``ros2 service type``."""

from orienter_nodes.cli.graph import type_verb

HELP = 'print the type of a service'
DESCRIPTION = None
add_arguments, main = type_verb('service')
