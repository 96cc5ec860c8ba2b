"""The QoS of the topic verbs' subscriptions and publishers, with ros2cli's ``--qos-*`` options.

Without options a subscription matches every current publisher (``ros2 topic echo``'s rule:
reliable and transient-local only when all publishers are); each ``--qos-*`` option given
overrides one policy.
"""

from __future__ import annotations

RELIABILITY = ('system_default', 'reliable', 'best_effort')
DURABILITY = ('system_default', 'volatile', 'transient_local')


def add_qos_arguments(parser, use: str) -> None:
    """``--qos-reliability``, ``--qos-durability``, ``--qos-depth`` for a ``use`` ('subscribe' or
    'publish')."""
    parser.add_argument('--qos-reliability', choices=RELIABILITY,
                        help=f'reliability to {use} with (default: matches the publishers)'
                        if use == 'subscribe' else 'reliability to publish with (default '
                        'reliable)')
    parser.add_argument('--qos-durability', choices=DURABILITY,
                        help=f'durability to {use} with (default: matches the publishers)'
                        if use == 'subscribe' else 'durability to publish with (default '
                        'volatile)')
    parser.add_argument('--qos-depth', type=int, default=None,
                        help='queue depth (default 10)')


def _overridden(qos, args):
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    if args.qos_reliability:
        qos.reliability = ReliabilityPolicy[args.qos_reliability.upper()]
    if args.qos_durability:
        qos.durability = DurabilityPolicy[args.qos_durability.upper()]
    if args.qos_depth is not None:
        qos.depth = max(1, args.qos_depth)
    return qos


def subscription_qos(node, topic: str, args):
    """QoS that receives from every current publisher, then the ``--qos-*`` overrides."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    infos = node.get_publishers_info_by_topic(topic)
    qos = QoSProfile(depth=10)
    reliable = infos and all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                             for i in infos)
    qos.reliability = ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT
    if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                     for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return _overridden(qos, args)


def publisher_qos(args):
    """Reliable, volatile, depth 10 (what the cell's subscribers take), then the overrides."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    return _overridden(QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE), args)
