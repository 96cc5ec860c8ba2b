"""The ROS-free recording core: definitions, topic selection, bag writing and reading, replay.

The bags written here are read back with the ``mcap`` library and ``mcap-ros2-support``, which
share no code with ``rosbags`` (the writer) or rclpy; the CDR bytes are built by hand.
"""

import math
import struct

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest
from rosbags.typesys import get_types_from_msg, Stores, get_typestore
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.recording.bag import (BagWriter, format_info, format_size, read_info,
                                          read_messages)
from orienter_nodes.recording.definitions import DELIMITER, message_definition, normalize_type
from orienter_nodes.recording.playback import replay
from orienter_nodes.recording.topics import (is_hidden, select_topics, subscription_qos,
                                             TopicQos)

TYPES = ('std_msgs/msg/Float64', 'std_msgs/Header', 'sensor_msgs/msg/JointState',
         'geometry_msgs/msg/Pose2D', 'orienter_interfaces/msg/PartShape',
         'orienter_interfaces/msg/RecognitionNode', 'rcl_interfaces/msg/Log',
         'diagnostic_msgs/msg/DiagnosticArray')
T0 = 1_800_000_000_123_456_789


def float64_cdr(value):
    """std_msgs/Float64 in CDR: little-endian encapsulation header, then the double."""
    return b'\x00\x01\x00\x00' + struct.pack('<d', value)


def pose2d_cdr(x, y, theta):
    return b'\x00\x01\x00\x00' + struct.pack('<3d', x, y, theta)


def sections(text):
    """(type name, .msg text) of each definition in a ros2msg text."""
    out, name, lines = [], None, []
    for line in text.split('\n'):
        if line == DELIMITER:
            out.append((name, '\n'.join(lines)))
            name, lines = None, []
        elif name is None and line.startswith('MSG: ') and not lines:
            name = line[len('MSG: '):]
        else:
            lines.append(line)
    out.append((name, '\n'.join(lines)))
    return out


@pytest.mark.parametrize('type_name', TYPES)
def test_a_definition_is_complete_and_hashes_to_the_installed_type_hash(type_name):
    definition = message_definition(type_name)
    parts = sections(definition.text)
    assert parts[0][0] is None and [n for n, _ in parts[1:]] == list(definition.nested)
    # rosbags' own parser and RIHS01 hash (independent of rosidl's generator) agree with the
    # hash rosidl installed: the text holds every nested type, each with its real fields.
    store = get_typestore(Stores.EMPTY)
    for name, text in [(definition.type_name, parts[0][1])] + parts[1:]:
        store.register(get_types_from_msg(text, name))
    assert store.hash_rihs01(definition.type_name) == definition.type_hash
    assert definition.type_hash.startswith('RIHS01_')


def test_type_names_are_normalized_and_bad_ones_refused():
    assert normalize_type('std_msgs/Float64') == 'std_msgs/msg/Float64'
    assert normalize_type('std_msgs/msg/Float64') == 'std_msgs/msg/Float64'
    for bad in ('Float64', 'std_msgs/srv/Trigger', 'a/b/c/d', ''):
        with pytest.raises(InputError):
            normalize_type(bad)
    with pytest.raises(InputError, match='no definition'):
        message_definition('no_such_pkg/msg/Nothing')


GRAPH = [('/jaw_width', ['std_msgs/msg/Float64']), ('/rosout', ['rcl_interfaces/msg/Log']),
         ('/gripper/execute_plan/_action/feedback',
          ['orienter_interfaces/action/ExecutePlan_FeedbackMessage']),
         ('/_hidden', ['std_msgs/msg/Float64']), ('/gripper/part_pose', ['geometry_msgs/Pose2D'])]


def test_all_topics_skips_hidden_ones_and_the_excluded():
    chosen = select_topics(GRAPH, all_topics=True, exclude=['rosout'])
    assert chosen == {'/jaw_width': 'std_msgs/msg/Float64',
                      '/gripper/part_pose': 'geometry_msgs/msg/Pose2D'}
    assert is_hidden('/gripper/execute_plan/_action/feedback') and not is_hidden('/jaw_width')


def test_named_topics_are_taken_once_discovered():
    assert select_topics(GRAPH, ['jaw_width', '/not/yet']) == {'/jaw_width':
                                                               'std_msgs/msg/Float64'}
    with pytest.raises(InputError, match='-a'):
        select_topics(GRAPH)
    with pytest.raises(InputError):
        select_topics(GRAPH, ['/a b'])


def test_the_subscription_hears_every_publisher():
    reliable_latched = TopicQos(True, True, 1)
    best_effort = TopicQos(False, False, 5)
    assert subscription_qos([reliable_latched]) == TopicQos(True, True, 10)
    mixed = subscription_qos([reliable_latched, best_effort])
    assert not mixed.reliable and not mixed.transient_local


def write_sample_bag(path):
    widths = [0.001 * i for i in range(7)]
    stamps = [T0 + i * 20_000_000 for i in range(7)]
    pose = (0.01, -0.02, 1.5)
    with BagWriter(path) as bag:
        bag.add_topic('/jaw_width', 'std_msgs/Float64', [TopicQos(True, False, 10)])
        bag.add_topic('/gripper/part_pose', 'geometry_msgs/msg/Pose2D', [TopicQos(True, True, 1)])
        for stamp, width in zip(stamps, widths):
            bag.write('/jaw_width', stamp, float64_cdr(width))
        bag.write('/gripper/part_pose', stamps[3] + 1, pose2d_cdr(*pose))
    return widths, stamps, pose


def test_a_written_bag_reads_back_with_an_independent_mcap_reader(tmp_path):
    path = tmp_path / 'run'
    widths, stamps, pose = write_sample_bag(path)
    mcap_files = list(path.glob('*.mcap'))
    assert len(mcap_files) == 1 and (path / 'metadata.yaml').is_file()
    with open(mcap_files[0], 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == {
            'std_msgs/msg/Float64': 'ros2msg', 'geometry_msgs/msg/Pose2D': 'ros2msg'}
        assert {c.message_encoding for c in summary.channels.values()} == {'cdr'}
        decoded = [(c.topic, m.log_time, d) for _, c, m, d in reader.iter_decoded_messages()]
    got_widths = [(t, d.data) for topic, t, d in decoded if topic == '/jaw_width']
    assert got_widths == list(zip(stamps, widths))
    (poses,) = [(d.x, d.y, d.theta) for topic, _, d in decoded if topic == '/gripper/part_pose']
    assert poses == pose


def test_metadata_has_counts_hashes_and_offered_qos(tmp_path):
    path = tmp_path / 'run'
    widths, stamps, _ = write_sample_bag(path)
    info = read_info(path)
    assert info.storage_id == 'mcap' and info.message_count == len(widths) + 1
    assert info.start_ns == stamps[0] and info.duration_ns == stamps[-1] - stamps[0]
    topics = {t.name: t for t in info.topics}
    assert topics['/jaw_width'].count == len(widths)
    assert topics['/gripper/part_pose'].offered_qos == (TopicQos(True, True, 1),)
    assert topics['/jaw_width'].type_hash == message_definition('std_msgs/Float64').type_hash
    raw = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert raw['version'] == 9 and raw['relative_file_paths'] == [info.files[0]]


def test_messages_come_back_in_recorded_order_and_filtered(tmp_path):
    path = tmp_path / 'run'
    widths, stamps, _ = write_sample_bag(path)
    messages = list(read_messages(path))
    assert [m[2] for m in messages] == sorted(m[2] for m in messages)
    only = list(read_messages(path, ['/jaw_width']))
    assert [(m[2], struct.unpack('<d', m[3][4:])[0]) for m in only] == list(zip(stamps, widths))


def test_a_bag_is_never_overwritten_and_a_non_bag_is_refused(tmp_path):
    write_sample_bag(tmp_path / 'run')
    with pytest.raises(InputError, match='exists'):
        BagWriter(tmp_path / 'run')
    with pytest.raises(InputError, match='not a bag'):
        read_info(tmp_path / 'nothing')
    (tmp_path / 'bad').mkdir()
    (tmp_path / 'bad' / 'metadata.yaml').write_text('a: [')
    with pytest.raises(InputError, match='not rosbag2 metadata'):
        read_info(tmp_path / 'bad')


def test_info_prints_what_ros2_bag_info_prints(tmp_path):
    path = tmp_path / 'run'
    widths, stamps, _ = write_sample_bag(path)
    info = read_info(path)
    lines = format_info(info).split('\n')
    assert lines[0] == ''
    labels = [line[:19].rstrip() for line in lines[1:10]]
    assert labels == ['Files:', 'Bag size:', 'Storage id:', 'ROS Distro:', 'Duration:', 'Start:',
                      'End:', 'Messages:', 'Topic information:']
    assert lines[5] == f'Duration:          0.{stamps[-1] - stamps[0]:09d}s'
    assert lines[6].endswith(f'({T0 // 10**9}.{T0 % 10**9:09d})')
    assert lines[8] == f'Messages:          {len(widths) + 1}'
    assert lines[9] == ('Topic information: Topic: /gripper/part_pose | Type: '
                        'geometry_msgs/msg/Pose2D | Count: 1 | Serialization Format: cdr')
    assert lines[10] == (' ' * 19 + 'Topic: /jaw_width | Type: std_msgs/msg/Float64 | '
                         f'Count: {len(widths)} | Serialization Format: cdr')
    assert lines[11] == 'Service:           0'


@pytest.mark.parametrize('size, text', [(0, '0 B'), (1023, '1023 B'), (1024, '1.0 KiB'),
                                        (1536, '1.5 KiB'), (5 * 2**20, '5.0 MiB')])
def test_sizes_are_printed_in_binary_units(size, text):
    assert format_size(size) == text


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now

    def sleep(self, seconds):
        assert seconds > 0
        self.now += seconds


@pytest.mark.parametrize('rate', [0.5, 1.0, 4.0])
def test_replay_publishes_in_order_when_each_message_is_due(rate):
    clock = FakeClock()
    stamps = [T0, T0 + 250_000_000, T0 + 250_000_000, T0 + 1_000_000_000]
    published = []
    count = replay([(s, i) for i, s in enumerate(stamps)],
                   lambda item: published.append((item, clock.now)), rate, clock, clock.sleep)
    assert count == len(stamps) and [p[0] for p in published] == list(range(len(stamps)))
    for (i, at), stamp in zip(published, stamps):
        assert math.isclose(at - 100.0, (stamp - T0) / 1e9 / rate, abs_tol=1e-9)


def test_replay_stops_when_asked_and_refuses_bad_rates():
    clock = FakeClock()
    published = []
    messages = [(T0 + i * 10**9, i) for i in range(10)]
    replay(messages, published.append, 1.0, clock, clock.sleep,
           keep_going=lambda: clock.now < 102.5)
    assert published == [0, 1, 2]
    for rate in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(InputError, match='rate'):
            replay(messages, published.append, rate)
