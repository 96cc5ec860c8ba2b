"""``orienter topic type <topic>``: a topic's type, as ``ros2 topic type``."""

from orienter_nodes.cli.graph import type_verb

HELP = 'print the type of a topic'
DESCRIPTION = None
add_arguments, main = type_verb('topic')
