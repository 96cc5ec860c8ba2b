"""``orienter param list [node]``: the parameter names of one node or of every node, as
``ros2 param list``: the node's name, then its parameters indented, sorted."""

from orienter_nodes.cli.graph import (
    add_wait_argument, hidden_node, is_hidden, not_found, settled_graph)
from orienter_nodes.cli.parameters import (
    ParamError, TYPE_NAMES, add_node_arguments, all_names, call, remote_parameters)

HELP = 'list the parameters of a node (or of every node)'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_node_arguments(parser, optional=True)
    parser.add_argument('--param-type', action='store_true', help='print the type of each')
    parser.add_argument('--param-prefixes', nargs='+', default=[],
                        help='only the parameters with one of these prefixes')
    add_wait_argument(parser)


def print_node(args) -> None:
    """The block of one node (``args.node_name``)."""
    with remote_parameters(args) as (node, client):
        names = [n for n in all_names(node, client, args.timeout)
                 if not args.param_prefixes or n.startswith(tuple(args.param_prefixes))]
        types = (call(node, client.get_parameter_types(names), args.timeout).types
                 if args.param_type else [None] * len(names))
        print(f"/{args.node_name.lstrip('/')}:")
        for name, kind in zip(names, types):
            print(f'  {name} (type: {TYPE_NAMES[kind]})' if kind is not None else f'  {name}')


def main(args) -> int:
    try:
        if args.node_name:
            print_node(args)
            return 0
        with hidden_node('param_list') as node:
            nodes = sorted(n for n in settled_graph(node, 'node', args.wait)
                           if args.include_hidden_nodes or not is_hidden(n))
        if not nodes:
            return not_found('no node found')
        for name in nodes:
            args.node_name = name
            print_node(args)
        return 0
    except ParamError as exc:
        return not_found(str(exc))
