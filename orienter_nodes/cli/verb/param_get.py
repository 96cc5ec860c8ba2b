"""``orienter param get <node> <name>``: one parameter's value, as ``ros2 param get``."""

from orienter_nodes.cli.parameters import VALUE_LABELS, add_node_arguments, call, python_value, run

HELP = 'get a parameter of a node'
DESCRIPTION = "Print a parameter's value with its type, e.g. 'Double value is: 0.001'."


def add_arguments(parser) -> None:
    add_node_arguments(parser)
    parser.add_argument('parameter_name', help='name of the parameter')
    parser.add_argument('--hide-type', action='store_true', help='hide the type information')


def main(args) -> int:
    def body(node, client):
        values = call(node, client.get_parameters([args.parameter_name]), args.timeout).values
        if not values or values[0].type == 0:
            print('Parameter not set.')
            return 1
        value = python_value(values[0])
        print(value if args.hide_type else f'{VALUE_LABELS[values[0].type]} {value}')
        return 0
    return run(args, body)
