"""The rclpy side of ``orienter bag record`` and ``orienter bag play``: raw bytes in and out.

Recording subscribes by type name (``pkg/msg/Name`` resolved to its Python class) with
``raw=True``, so each message reaches the bag as the CDR bytes it crossed the wire in, stamped
with its receive time; replay publishes those bytes unchanged.  Topic selection, QoS choice,
bag writing and replay timing are the ROS-free ``orienter_nodes.recording``.
"""

from __future__ import annotations

import time
from typing import Callable, Sequence

from orienter_nodes.cli.message_yaml import FieldError, import_type
from orienter_nodes.errors import InputError
from orienter_nodes.recording.bag import BagWriter, read_info, read_messages
from orienter_nodes.recording.playback import replay
from orienter_nodes.recording.topics import replay_qos, select_topics, subscription_qos, TopicQos

DISCOVERY_PERIOD_S = 0.1     # how often a recording looks for new topics (ros2 bag record: 0.1)
ACK_TIMEOUT_S = 2.0          # replay: how long the last messages may take to be acknowledged


def profile(q: TopicQos):
    """The rclpy ``QoSProfile`` of a ``TopicQos``."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=q.depth,
                      reliability=ReliabilityPolicy.RELIABLE if q.reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if q.transient_local
                      else DurabilityPolicy.VOLATILE)


def offered_qos(node, topic: str) -> list[TopicQos]:
    """The QoS every current publisher of ``topic`` offers."""
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    return [TopicQos(reliable=i.qos_profile.reliability == ReliabilityPolicy.RELIABLE,
                     transient_local=i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                     depth=max(1, int(i.qos_profile.depth)))
            for i in node.get_publishers_info_by_topic(topic)]


class Recorder:
    """Subscribes to the selected topics as they appear and writes what arrives to ``bag``."""

    def __init__(self, node, bag: BagWriter, topics: Sequence[str] = (),
                 all_topics: bool = False, exclude: Sequence[str] = (),
                 log: Callable[[str], None] = print) -> None:
        self.node, self.bag, self.log = node, bag, log
        self.requested, self.all_topics, self.exclude = list(topics), all_topics, list(exclude)
        self.subscriptions = {}
        self.skipped: set[str] = set()

    def discover(self) -> None:
        """Subscribe to every selected topic not subscribed yet."""
        chosen = select_topics(self.node.get_topic_names_and_types(), self.requested,
                               self.all_topics, self.exclude)
        for topic, type_name in chosen.items():
            if topic in self.subscriptions or topic in self.skipped:
                continue
            offered = offered_qos(self.node, topic)
            if not offered:
                continue                  # seen in the graph, but its publisher is gone
            try:
                msg_class = import_type(type_name, 'msg')
                self.bag.add_topic(topic, type_name, offered)
            except (InputError, FieldError) as exc:
                self.skipped.add(topic)
                self.log(f"warning: not recording '{topic}': {exc}")
                continue
            self.subscriptions[topic] = self.node.create_subscription(
                msg_class, topic, self._writer_of(topic), profile(subscription_qos(offered)),
                raw=True)
            self.log(f"Subscribed to topic '{topic}'")

    def _writer_of(self, topic: str):
        def write(data: bytes) -> None:
            self.bag.write(topic, time.time_ns(), data)
        return write

    def run(self, keep_going: Callable[[], bool]) -> None:
        """Discover and record until ``keep_going()`` is false."""
        import rclpy
        next_discovery = 0.0
        while keep_going() and rclpy.ok():
            now = time.monotonic()
            if now >= next_discovery:
                self.discover()
                next_discovery = now + DISCOVERY_PERIOD_S
            rclpy.spin_once(self.node, timeout_sec=DISCOVERY_PERIOD_S / 2)


def wait_for_subscribers(node, publishers, timeout: float) -> bool:
    """Spin until every publisher has a matched subscription, at most ``timeout`` s."""
    import rclpy
    deadline = time.monotonic() + timeout
    while any(p.get_subscription_count() == 0 for p in publishers.values()):
        if time.monotonic() > deadline:
            return False
        rclpy.spin_once(node, timeout_sec=0.05)
    return True


def play(node, path, rate: float = 1.0, topics: Sequence[str] = (),
         subscriber_timeout: float | None = None, keep_going: Callable[[], bool] = lambda: True,
         log: Callable[[str], None] = print) -> int:
    """Republish the bag at ``path`` with its recorded timing; returns the messages published.

    Each topic gets one publisher with the QoS its publishers offered while recording.  With
    ``subscriber_timeout`` replay first waits (that long at most) until every topic has a
    subscriber, so that nothing is published before anyone listens.
    """
    from rclpy.duration import Duration
    info = read_info(path)
    wanted = [t for t in info.topics if not topics or t.name in topics]
    missing = set(topics) - {t.name for t in wanted}
    if missing:
        raise InputError(f"the bag has no topic {', '.join(sorted(missing))}; it has "
                         + ', '.join(t.name for t in info.topics))
    publishers = {}
    for t in wanted:
        try:
            msg_class = import_type(t.type_name, 'msg')
        except FieldError as exc:
            log(f"warning: not replaying '{t.name}': {exc}")
            continue
        publishers[t.name] = node.create_publisher(msg_class, t.name,
                                                   profile(replay_qos(t.offered_qos)))
    if subscriber_timeout is not None and \
            not wait_for_subscribers(node, publishers, subscriber_timeout):
        log(f'warning: not every topic has a subscriber after {subscriber_timeout:g} s; '
            'playing anyway')
    messages = ((stamp, (topic, data))
                for topic, _, stamp, data in read_messages(path, list(publishers)))
    count = replay(messages, lambda item: publishers[item[0]].publish(item[1]), rate,
                   keep_going=keep_going)
    for publisher in publishers.values():
        publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S))
    return count
