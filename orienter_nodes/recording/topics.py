"""Which topics a recording takes, and the QoS it subscribes and replays them with.

``ros2 bag record`` conventions: ``-a`` takes every topic of the graph except hidden ones (a
name component starting with ``_``, such as an action's ``_action/feedback``); named topics are
taken once they appear.  A recorder subscribes with what every current publisher offers, so it
hears reliable and best-effort publishers alike and receives latched (transient local) samples;
replay offers the QoS the publishers offered while recording.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.recording.definitions import normalize_type

MAX_TOPICS = 4096
"""Most topics one recording subscribes to (the swarm of 100 modules has about 110)."""

DEFAULT_DEPTH = 10
"""History depth of a recording subscription (rosbag2's default) and of replay without QoS."""


@dataclass(frozen=True)
class TopicQos:
    """The part of a QoS profile a bag keeps: reliability, durability and history depth."""

    reliable: bool = True
    transient_local: bool = False
    depth: int = DEFAULT_DEPTH


def topic_name(name: str) -> str:
    """A fully qualified topic name: ``jaw_width`` -> ``/jaw_width``; InputError if empty or
    malformed."""
    name = name.strip()
    if not name.startswith('/'):
        name = '/' + name
    if name == '/' or '//' in name or name.endswith('/') or any(c.isspace() for c in name):
        raise InputError(f"'{name}' is not a topic name")
    return name


def is_hidden(name: str) -> bool:
    """True for hidden topics: some component of the name starts with ``_``."""
    return any(part.startswith('_') for part in name.split('/') if part)


def select_topics(graph: Iterable[tuple[str, Sequence[str]]], requested: Sequence[str] = (),
                  all_topics: bool = False, exclude: Sequence[str] = ()) -> dict[str, str]:
    """{topic: message type} of the discovered topics a recording takes.

    ``graph`` is what the ROS graph lists (name, types); ``requested`` the topics asked for by
    name (those not yet discovered are simply absent), ``all_topics`` takes every visible topic.
    A topic with several types takes its first, as rosbag2 does.
    """
    if not all_topics and not requested:
        raise InputError('name the topics to record, or give -a to record all of them')
    wanted = {topic_name(t) for t in requested}
    excluded = {topic_name(t) for t in exclude}
    chosen = {}
    for name, types in graph:
        if not types or name in excluded:
            continue
        if name in wanted or (all_topics and not is_hidden(name)):
            chosen[name] = normalize_type(types[0])
    if len(chosen) > MAX_TOPICS:
        raise InputError(f'{len(chosen)} topics to record; at most {MAX_TOPICS} are supported')
    return chosen


def subscription_qos(offered: Sequence[TopicQos]) -> TopicQos:
    """QoS that receives from every offering publisher: reliable only if all of them are,
    transient local only if all of them are (a best-effort or volatile one would not match)."""
    return TopicQos(reliable=bool(offered) and all(q.reliable for q in offered),
                    transient_local=bool(offered) and all(q.transient_local for q in offered),
                    depth=max([DEFAULT_DEPTH] + [q.depth for q in offered]))


def replay_qos(offered: Sequence[TopicQos]) -> TopicQos:
    """QoS to republish a recorded topic with: what its publishers offered (the first, if they
    differed; reliable and volatile when the bag has none)."""
    return offered[0] if offered else TopicQos()
