"""``orienter action info <action>``: an action's clients and servers, as ``ros2 action info``."""

from orienter_nodes.cli.graph import hidden_node, names_and_types, not_found, spin_until

HELP = 'print the clients and servers of an action'
DESCRIPTION = None


def add_arguments(parser) -> None:
    parser.add_argument('action_name', help='e.g. /gripper/execute_plan')
    parser.add_argument('-t', '--show-types', action='store_true', help='show the action type')
    parser.add_argument('-c', '--count', action='store_true',
                        help='only print the numbers of clients and servers')
    parser.add_argument('--timeout', type=float, default=5.0,
                        help='s to wait for the action to appear (default 5)')


def endpoints(node, action: str) -> dict[str, list[tuple[str, list[str]]]]:
    """{'clients'/'servers': [(node name, types)]} of ``action``."""
    from rclpy.action import (get_action_client_names_and_types_by_node,
                              get_action_server_names_and_types_by_node)
    found = {'clients': [], 'servers': []}
    for name, namespace in node.get_node_names_and_namespaces():
        full = namespace.rstrip('/') + '/' + name
        for kind, query in (('clients', get_action_client_names_and_types_by_node),
                            ('servers', get_action_server_names_and_types_by_node)):
            for action_name, types in query(node, name, namespace):
                if action_name == action:
                    found[kind].append((full, types))
    return found


def _with_servers(node, action: str):
    """``endpoints`` once it names a server, else None."""
    found = endpoints(node, action)
    return found if found['servers'] else None


def main(args) -> int:
    with hidden_node('action_info') as node:
        if not spin_until(node, lambda: args.action_name in names_and_types(node, 'action'),
                          args.timeout):
            return not_found(f"action '{args.action_name}' not found within {args.timeout:g} s")
        # the name can be seen before the node that serves it (a client's endpoints may come
        # first): wait for a server's node, and print what there is when none comes in time
        found = spin_until(node, lambda: _with_servers(node, args.action_name),
                           args.timeout) or endpoints(node, args.action_name)
    print(f'Action: {args.action_name}')
    for kind in ('clients', 'servers'):
        print(f'Action {kind}: {len(found[kind])}')
        if args.count:
            continue
        for name, types in sorted(found[kind]):
            print(f"    {name} [{', '.join(types)}]" if args.show_types else f'    {name}')
    return 0
