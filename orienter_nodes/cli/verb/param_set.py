"""``orienter param set <node> <name> <value>``: set a parameter, as ``ros2 param set``.

The value is YAML (``0.02``, ``true``, ``[1, 2]``, text) and its type is guessed the way
ros2cli does. The cell's parameters are read-only unless declared dynamic: the node then
refuses and its reason is printed ("Setting parameter failed: ...", exit status 1).
"""

from orienter_nodes.cli.parameters import add_node_arguments, run, set_results

HELP = 'set a parameter of a node'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    add_node_arguments(parser)
    parser.add_argument('parameter_name', help='name of the parameter')
    parser.add_argument('value', help='value of the parameter (YAML)')


def main(args) -> int:
    from rcl_interfaces.msg import Parameter
    from rclpy.parameter import get_parameter_value
    parameter = Parameter(name=args.parameter_name, value=get_parameter_value(args.value))
    return run(args, lambda node, client: set_results(node, client, [parameter], args.timeout,
                                                       named=False))
