"""``orienter node info <node>``: a node's topics, services and actions, as ``ros2 node info``."""

from orienter_nodes.cli.graph import hidden_node, is_hidden, not_found, wait_for_node

HELP = "print a node's subscribers, publishers, services and actions"
DESCRIPTION = None


def add_arguments(parser) -> None:
    parser.add_argument('node_name', help='fully qualified node name, e.g. /planner')
    parser.add_argument('--include-hidden', action='store_true',
                        help='also show hidden topics, services and actions')
    parser.add_argument('--timeout', type=float, default=5.0,
                        help='s to wait for the node to appear (default 5)')


def sections(node, name: str, namespace: str) -> dict[str, list]:
    """{heading: [(name, types)]} in the order ``ros2 node info`` prints them."""
    from rclpy.action import (get_action_client_names_and_types_by_node,
                              get_action_server_names_and_types_by_node)
    return {
        'Subscribers': node.get_subscriber_names_and_types_by_node(name, namespace),
        'Publishers': node.get_publisher_names_and_types_by_node(name, namespace),
        'Service Servers': node.get_service_names_and_types_by_node(name, namespace),
        'Service Clients': node.get_client_names_and_types_by_node(name, namespace),
        'Action Servers': get_action_server_names_and_types_by_node(node, name, namespace),
        'Action Clients': get_action_client_names_and_types_by_node(node, name, namespace),
    }


def main(args) -> int:
    with hidden_node('node_info') as node:
        full = wait_for_node(node, args.node_name, args.timeout)
        if full is None:
            return not_found(f"node '{args.node_name}' not found within {args.timeout:g} s")
        namespace, _, name = full.rpartition('/')
        found = sections(node, name, namespace or '/')
    print(full)
    for heading, entries in found.items():
        print(f'  {heading}:')
        print(*[f"    {n}: {', '.join(t)}" for n, t in sorted(entries)
                if args.include_hidden or not is_hidden(n)], sep='\n')
    return 0
