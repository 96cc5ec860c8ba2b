"""``orienter param dump <node>``: every parameter of a node as a params file, as ``ros2 param
dump``: ``{node: {ros__parameters: {...}}}`` YAML that ``--params-file`` and ``param load``
read back."""

import yaml

from orienter_nodes.cli.parameters import add_node_arguments, all_names, call, python_value, run

HELP = 'print the parameters of a node as a YAML params file'
DESCRIPTION = None


def add_arguments(parser) -> None:
    add_node_arguments(parser)


def nested(names, values) -> dict:
    """``{'a.b': 1}`` as ``{'a': {'b': 1}}``, the shape of a params file."""
    tree: dict = {}
    for name, value in zip(names, values):
        *parents, leaf = name.split('.')
        branch = tree
        for part in parents:
            branch = branch.setdefault(part, {})
        branch[leaf] = value
    return tree


def main(args) -> int:
    def body(node, client):
        names = all_names(node, client, args.timeout)
        values = call(node, client.get_parameters(names), args.timeout).values
        node_name = args.node_name.lstrip('/')
        print(yaml.safe_dump({node_name: {'ros__parameters': nested(
            names, [python_value(v) for v in values])}}, default_flow_style=False))
    return run(args, body)
