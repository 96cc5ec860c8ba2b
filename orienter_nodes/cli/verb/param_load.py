"""``orienter param load <node> <file>``: set the parameters of a params file on a running node,
as ``ros2 param load``; each is reported ("Set parameter NAME successful" or "... failed: the
node's reason"), and the exit status is 1 if any was refused."""

from orienter_nodes.cli.parameters import add_node_arguments, run, set_results

HELP = 'load a YAML params file into a running node'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_node_arguments(parser)
    parser.add_argument('parameter_file', help='params file ({node: {ros__parameters: ...}})')
    parser.add_argument('--no-use-wildcard', action='store_true',
                        help="do not load the parameters of the '/**' section into the node")


def main(args) -> int:
    from rclpy.parameter import parameter_dict_from_yaml_file
    node_name = '/' + args.node_name.lstrip('/')
    try:
        parameters = list(parameter_dict_from_yaml_file(
            args.parameter_file, not args.no_use_wildcard, target_nodes=[node_name]).values())
    except (OSError, RuntimeError, ValueError) as exc:
        from orienter_nodes.cli import EXIT_BAD_INPUT
        import sys
        print(f'error: cannot read {args.parameter_file}: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    return run(args, lambda node, client: set_results(node, client, parameters, args.timeout,
                                                       named=True))
