"""rosbag2 bags in MCAP storage: write, read, describe (through the ``rosbags`` library).

``BagWriter`` makes what ``ros2 bag record -s mcap`` makes: a directory holding
``<name>.mcap`` (messages as CDR, each channel with its offered QoS, each schema the type's
complete ros2msg definition) and ``metadata.yaml`` (rosbag2 format version 9: topics, types, type
hashes, counts, times).  ``read_info`` reads ``metadata.yaml`` back, ``format_info`` prints it as
``ros2 bag info`` does, and ``read_messages`` yields the raw messages in recorded order.
"""

from __future__ import annotations

from dataclasses import dataclass
import pathlib
import time
from typing import Iterator, Sequence

import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.recording.definitions import message_definition, normalize_type
from orienter_nodes.recording.topics import TopicQos

ROSBAG2_VERSION = 9
SERIALIZATION = 'cdr'
INFO_INDENT = 19          # ros2 bag info: the longest label ('Topic information: ') plus one


def _rosbags_qos(q: TopicQos):
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)
    zero = QosTime(0, 0)
    return Qos(QosHistory.KEEP_LAST, int(q.depth),
               QosReliability.RELIABLE if q.reliable else QosReliability.BEST_EFFORT,
               QosDurability.TRANSIENT_LOCAL if q.transient_local else QosDurability.VOLATILE,
               zero, zero, QosLiveliness.AUTOMATIC, zero, False)


def _topic_qos(q) -> TopicQos:
    from rosbags.interfaces import QosDurability, QosReliability
    return TopicQos(reliable=q.reliability != QosReliability.BEST_EFFORT,
                    transient_local=q.durability == QosDurability.TRANSIENT_LOCAL,
                    depth=max(1, int(q.depth)))


class BagWriter:
    """A new bag at ``path`` (a directory that must not exist yet); use as a context manager.

    ``add_topic`` once per topic, then ``write`` its serialized messages; leaving the context
    writes the MCAP summary and ``metadata.yaml``.
    """

    def __init__(self, path: str | pathlib.Path) -> None:
        from rosbags.rosbag2 import StoragePlugin, Writer, WriterError
        self.path = pathlib.Path(path)
        if self.path.exists():
            raise InputError(f'{self.path} exists already; a recording never overwrites')
        try:
            self._writer = Writer(self.path, version=ROSBAG2_VERSION,
                                  storage_plugin=StoragePlugin.MCAP)
        except WriterError as exc:
            raise InputError(str(exc)) from None
        self._connections = {}
        self.counts: dict[str, int] = {}
        self._open = False

    def __enter__(self) -> 'BagWriter':
        self._writer.open()
        self._open = True
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Write the index and ``metadata.yaml``; a second call does nothing."""
        if self._open:
            self._open = False
            self._writer.close()

    @property
    def topics(self) -> dict[str, str]:
        return {name: conn.msgtype for name, conn in self._connections.items()}

    def add_topic(self, topic: str, type_name: str, offered: Sequence[TopicQos] = ()) -> None:
        """Register ``topic`` of ``type_name`` with its publishers' QoS (InputError if its
        definition is not installed or the topic is already registered)."""
        if topic in self._connections:
            raise InputError(f'topic {topic} is already in the bag')
        definition = message_definition(type_name)
        self._connections[topic] = self._writer.add_connection(
            topic, definition.type_name, msgdef=definition.text, rihs01=definition.type_hash,
            serialization_format=SERIALIZATION,
            offered_qos_profiles=[_rosbags_qos(q) for q in offered])
        self.counts[topic] = 0

    def write(self, topic: str, timestamp_ns: int, data: bytes) -> None:
        """Append one serialized (CDR) message of a registered topic, stamped in ns."""
        self._writer.write(self._connections[topic], int(timestamp_ns), data)
        self.counts[topic] += 1


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag's metadata."""

    name: str
    type_name: str
    count: int
    serialization_format: str
    offered_qos: tuple[TopicQos, ...] = ()
    type_hash: str = ''


@dataclass(frozen=True)
class BagInfo:
    """What ``metadata.yaml`` says about a bag, plus its size on disk."""

    path: pathlib.Path
    files: tuple[str, ...]
    bag_size: int
    storage_id: str
    ros_distro: str
    start_ns: int
    duration_ns: int
    message_count: int
    topics: tuple[TopicInfo, ...]


def _is_service_event(topic: TopicInfo) -> bool:
    return topic.name.endswith('/_service_event') and topic.type_name.endswith('_Event')


def read_info(path: str | pathlib.Path) -> BagInfo:
    """The metadata of the bag directory ``path``; InputError if it is not a rosbag2 bag."""
    from rosbags.rosbag2.metadata import parse_qos
    path = pathlib.Path(path)
    meta_path = path / 'metadata.yaml'
    try:
        data = yaml.safe_load(meta_path.read_text(encoding='utf-8'))
        meta = data['rosbag2_bagfile_information']
        topics = tuple(TopicInfo(
            name=t['topic_metadata']['name'], type_name=t['topic_metadata']['type'],
            count=int(t['message_count']),
            serialization_format=t['topic_metadata']['serialization_format'],
            offered_qos=tuple(_topic_qos(q) for q in
                              parse_qos(t['topic_metadata'].get('offered_qos_profiles', []))),
            type_hash=t['topic_metadata'].get('type_description_hash', ''))
            for t in meta.get('topics_with_message_count') or [])
        files = tuple(meta.get('relative_file_paths') or [])
        info = BagInfo(
            path=path, files=files,
            bag_size=sum((path / f).stat().st_size for f in files if (path / f).is_file()),
            storage_id=meta.get('storage_identifier', ''),
            ros_distro=meta.get('ros_distro') or 'unknown',
            start_ns=int(meta['starting_time']['nanoseconds_since_epoch']),
            duration_ns=int(meta['duration']['nanoseconds']),
            message_count=int(meta['message_count']), topics=topics)
    except OSError as exc:
        raise InputError(f'{path} is not a bag: cannot read {meta_path}: {exc.strerror}') from None
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise InputError(f'{meta_path} is not rosbag2 metadata: {exc!r}') from None
    return info


def format_size(size: int) -> str:
    """Bytes as ``ros2 bag info`` prints them: ``123 B``, ``4.5 KiB``, ``6.7 MiB``."""
    value, units = float(size), ('B', 'KiB', 'MiB', 'GiB', 'TiB')
    index = 0
    while value >= 1024 and index < len(units) - 1:
        value /= 1024
        index += 1
    return f'{value:.0f} {units[index]}' if index == 0 else f'{value:.1f} {units[index]}'


def _seconds(ns: int) -> str:
    return f'{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}'


def format_time(ns: int) -> str:
    """A time as ``ros2 bag info`` prints it: local date and time, then seconds since the epoch:
    ``Dec 24 2026 14:50:01.123456789 (1798123801.123456789)``."""
    local = time.localtime(ns // 1_000_000_000)
    day = f'{local.tm_mday:>2}'
    return (time.strftime(f'%b {day} %Y %H:%M:%S', local)
            + f'.{ns % 1_000_000_000:09d} ({_seconds(ns)})')


def _lines(first_label: str, items: list[str], indent: int) -> list[str]:
    if not items:
        return [first_label]
    return [first_label + items[0]] + [' ' * indent + item for item in items[1:]]


def format_info(info: BagInfo) -> str:
    """The text ``ros2 bag info`` prints for the bag (topics sorted by name)."""
    topics = sorted((t for t in info.topics if not _is_service_event(t)), key=lambda t: t.name)
    services = sorted((t for t in info.topics if _is_service_event(t)), key=lambda t: t.name)
    label = '{:<' + str(INFO_INDENT) + '}'
    lines = ['']
    lines += _lines(label.format('Files:'), list(info.files), INFO_INDENT)
    lines += [label.format('Bag size:') + format_size(info.bag_size),
              label.format('Storage id:') + info.storage_id,
              label.format('ROS Distro:') + info.ros_distro,
              label.format('Duration:') + _seconds(info.duration_ns) + 's',
              label.format('Start:') + format_time(info.start_ns),
              label.format('End:') + format_time(info.start_ns + info.duration_ns),
              label.format('Messages:') + str(info.message_count - sum(s.count for s in services))]
    lines += _lines('Topic information: ', [
        f'Topic: {t.name} | Type: {t.type_name} | Count: {t.count} | '
        f'Serialization Format: {t.serialization_format}' for t in topics], INFO_INDENT)
    lines += [label.format('Service:') + str(len(services))]
    lines += _lines('Service information: ', [
        f"Service: {s.name[:-len('/_service_event')]} | "
        f"Type: {s.type_name[:-len('_Event')]} | "
        f'Event Count: {s.count} | Serialization Format: {s.serialization_format}'
        for s in services], INFO_INDENT + 2)
    return '\n'.join(lines) + '\n'


def read_messages(path: str | pathlib.Path, topics: Sequence[str] = ()
                  ) -> Iterator[tuple[str, str, int, bytes]]:
    """(topic, type, timestamp ns, CDR bytes) of every message, in recorded order; only those of
    ``topics`` when given."""
    from rosbags.rosbag2 import Reader, ReaderError
    try:
        with Reader(pathlib.Path(path)) as reader:
            connections = [c for c in reader.connections if not topics or c.topic in topics]
            if not connections:
                return
            for connection, stamp, data in reader.messages(connections=connections):
                yield connection.topic, normalize_type(connection.msgtype), stamp, bytes(data)
    except ReaderError as exc:
        raise InputError(f'cannot read the bag {path}: {exc}') from None
