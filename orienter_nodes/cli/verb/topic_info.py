"""``orienter topic info <topic> [-v]``: a topic's type and endpoint counts, as ``ros2 topic
info``; ``-v`` adds each publisher and subscription with its node and QoS."""

from orienter_nodes.cli.graph import hidden_node, names_and_types, not_found, spin_until

HELP = 'print the type, publishers and subscriptions of a topic'
DESCRIPTION = None


def add_arguments(parser) -> None:
    parser.add_argument('topic_name', help='e.g. /jaw_width')
    parser.add_argument('-v', '--verbose', action='store_true',
                        help='print each endpoint: node, type, QoS')
    parser.add_argument('--timeout', type=float, default=5.0,
                        help='s to wait for the topic to appear (default 5)')


def main(args) -> int:
    name = args.topic_name
    end = '\n\n' if args.verbose else '\n'
    with hidden_node('topic_info') as node:
        types = spin_until(node, lambda: names_and_types(node, 'topic').get(name), args.timeout)
        if types is None:
            return not_found(f"unknown topic '{name}' (not seen within {args.timeout:g} s)")
        print(f'Type: {types[0] if len(types) == 1 else types}', end=end)
        for label, count, infos in (
                ('Publisher', node.count_publishers, node.get_publishers_info_by_topic),
                ('Subscription', node.count_subscribers, node.get_subscriptions_info_by_topic)):
            print(f'{label} count: {count(name)}', end=end)
            if args.verbose:
                for info in infos(name):
                    print(info, end=end)
    return 0
