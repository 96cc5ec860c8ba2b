"""``orienter param describe <node> [names...]``: parameter descriptors, as ``ros2 param
describe``: type, description and constraints (read-only, range)."""

from orienter_nodes.cli.parameters import TYPE_NAMES, add_node_arguments, all_names, call, run

HELP = 'show the descriptors of parameters (type, description, read-only, range)'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_node_arguments(parser)
    parser.add_argument('parameter_names', nargs='*', help='names (default: all)')


def print_descriptor(descriptor) -> None:
    """The block ``ros2 param describe`` prints for one descriptor."""
    print('Parameter name:', descriptor.name)
    print('  Type:', TYPE_NAMES.get(descriptor.type, descriptor.type))
    if descriptor.description:
        print('  Description:', descriptor.description)
    print('  Constraints:')
    if descriptor.read_only:
        print('    Read only: true')
    ranges = list(descriptor.floating_point_range) + list(descriptor.integer_range)
    if ranges:
        print('    Min value:', ranges[0].from_value)
        print('    Max value:', ranges[0].to_value)
        if ranges[0].step:
            print('    Step:', ranges[0].step)
    if descriptor.additional_constraints:
        print('    Additional constraints:', descriptor.additional_constraints)


def main(args) -> int:
    def body(node, client):
        names = args.parameter_names or all_names(node, client, args.timeout)
        for descriptor in call(node, client.describe_parameters(names), args.timeout).descriptors:
            print_descriptor(descriptor)
    return run(args, body)
