"""Recording and replay against real nodes over DDS: ``orienter bag record|info|play`` and
``orienter_cell --record``, each in its own process as a user runs them.

The bags are read back with the ``mcap`` library and its ``mcap-ros2-support`` decoder, which
build their decoders from the definitions embedded in the file and share no code with the writer
(``rosbags``) or with rclpy.
"""

import os
import subprocess
import sys
import time

from geometry_msgs.msg import Pose2D
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from orienter_interfaces.action import ExecutePlan
from orienter_interfaces.msg import PartShape
from orienter_interfaces.srv import PlacePart
import pytest
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from orienter_nodes.geometry.shapes import regular_polygon
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, run_action,
                                                  service_client)
from orienter_nodes.orchestrator.supervisor import NodeSpec
from support import planner_cell_file, read_mcap, REPO_ROOT

pytestmark = pytest.mark.ros

GRIPPER = NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                   ros_args=('-p', 'real_time:=false'), ready_services=('/gripper/place_part',),
                   ready_actions=('/gripper/execute_plan',), ready_topics=('/jaw_width',))
TOPICS = {'/jaw_width': Float64, '/gripper/joint_states': JointState,
          '/gripper/part_pose': Pose2D, '/gripper/part_shape': PartShape}
LATCHED = {'/gripper/part_shape'}
RECORDER_NODE = '_orienter_cli_bag_record'


def orienter(*args, timeout=60):
    return subprocess.run([sys.executable, '-m', 'orienter_nodes.cli.main', *args],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


def qos(topic):
    return QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if topic in LATCHED
                      else DurabilityPolicy.VOLATILE)


def content(topic, msg):
    """What identifies a message of ``topic``, the same for rclpy's and mcap's decoded ones."""
    if topic == '/jaw_width':
        return msg.data
    if topic == '/gripper/joint_states':
        return (msg.header.stamp.sec, msg.header.stamp.nanosec, tuple(msg.name),
                tuple(msg.position))
    if topic == '/gripper/part_pose':
        return (msg.x, msg.y, msg.theta)
    return (msg.name, len(msg.outline.points))


def spin_until(node, done, timeout):
    deadline = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < deadline, 'timed out'
        rclpy.spin_once(node, timeout_sec=0.05)


def subscribe(node, topics):
    """Live subscriptions: {topic: [content, ...]} and the subscriptions."""
    received = {t: [] for t in topics}
    subs = [node.create_subscription(TOPICS[t], t,
                                     lambda m, t=t: received[t].append(content(t, m)), qos(t))
            for t in topics]
    return received, subs


def read_bag(bag_dir):
    """{topic: [content, ...]} of every message, decoded by mcap, and the summary's counts."""
    decoded, counts = read_mcap(bag_dir)
    return {t: [content(t, m) for m in msgs] for t, msgs in decoded.items()}, counts


def contiguous_in(part, whole):
    """True when ``part`` occurs in ``whole`` as one unbroken run."""
    n = len(part)
    return any(whole[i:i + n] == part for i in range(len(whole) - n + 1))


def recorder_subscribed(node, topics):
    return all(any(i.node_name.startswith(RECORDER_NODE)
                   for i in node.get_subscriptions_info_by_topic(t)) for t in topics)


@pytest.fixture(scope='module')
def cell(start_nodes):
    return start_nodes(GRIPPER, timeout=60.0)


@pytest.fixture(scope='module')
def recording(ros_node, cell, tmp_path_factory):
    """A recorded gripper run: the bag, and what a live subscriber received meanwhile.

    The recorder subscribes first; the gripper stops before the recorder and the live
    subscriber do, so the live subscriber's messages all fall inside the recording.
    """
    bag_dir = tmp_path_factory.mktemp('bags') / 'gripper_run'
    recorder = cell.start_process('recorder', [sys.executable, '-m', 'orienter_nodes.cli.main',
                                               'bag', 'record', '-o', str(bag_dir), *TOPICS])
    spin_until(ros_node, lambda: recorder_subscribed(ros_node, TOPICS), 30.0)
    received, subs = subscribe(ros_node, TOPICS)
    spin_until(ros_node, lambda: len(received['/gripper/joint_states']) >= 10, 30.0)
    place = service_client(ros_node, PlacePart, '/gripper/place_part')
    execute = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
    for name, sides, theta in (('square', 4, 0.3), ('hexagon', 6, 1.1)):
        response = call_service(ros_node, place, PlacePart.Request(
            part=part_msg(name, regular_polygon(sides, 0.02)), pose=Pose2D(theta=theta)),
            timeout=20.0)
        assert response.success, response.message
        accepted, result = run_action(ros_node, execute, ExecutePlan.Goal(
            gripper_angles=[0.0, 0.8]), timeout=60.0)
        assert accepted and result.success, result.message
    shown = len(received['/gripper/joint_states'])
    spin_until(ros_node, lambda: len(received['/gripper/joint_states']) >= shown + 10, 30.0)
    assert cell.stop('gripper') == 0
    spin_until(ros_node, lambda: not ros_node.count_publishers('/jaw_width'), 30.0)
    quiet = time.monotonic() + 1.0          # the last messages reach both subscribers
    spin_until(ros_node, lambda: time.monotonic() > quiet, 30.0)
    for sub in subs:
        ros_node.destroy_subscription(sub)
    code = cell.stop('recorder')
    assert code == 0, '\n'.join(recorder.last_lines())
    return bag_dir, received


def test_every_recorded_message_decodes_and_matches_the_live_subscriber(recording):
    bag_dir, live = recording
    decoded, counts = read_bag(bag_dir)
    assert set(decoded) == set(TOPICS)
    for topic in TOPICS:
        assert counts[topic] == len(decoded[topic]), topic
    # what the live subscriber received is in the bag, complete and in order
    for topic in ('/jaw_width', '/gripper/joint_states', '/gripper/part_pose'):
        assert len(live[topic]) > 0 and contiguous_in(live[topic], decoded[topic]), topic
    assert decoded['/gripper/part_shape'] == live['/gripper/part_shape'] == [('square', 4),
                                                                             ('hexagon', 6)]
    # joint states carry their stamp: the bag holds each exactly once, in publishing order
    stamps = [s[:2] for s in decoded['/gripper/joint_states']]
    assert stamps == sorted(set(stamps))
    # the squeezes moved the jaws: the recorded widths are not one repeated value
    assert len(set(decoded['/jaw_width'])) > 2


def test_bag_info_reports_the_counts_the_file_holds(recording):
    bag_dir, _ = recording
    _, counts = read_bag(bag_dir)
    result = orienter('bag', 'info', str(bag_dir))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[1] == f'Files:             {bag_dir.name}.mcap'
    assert 'Storage id:        mcap' in lines
    assert f'Messages:          {sum(counts.values())}' in lines
    for topic, msg_type in TOPICS.items():
        type_name = f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"
        assert any(f'Topic: {topic} | Type: {type_name} | Count: {counts[topic]} | '
                   'Serialization Format: cdr' in line for line in lines), topic


def test_a_played_bag_arrives_in_order_with_the_recorded_content(ros_node, recording):
    bag_dir, _ = recording                 # the gripper has stopped: only the replay publishes
    played = ('/jaw_width', '/gripper/joint_states', '/gripper/part_shape')
    received, subs = subscribe(ros_node, played + ('/gripper/part_pose',))
    player = subprocess.Popen(
        [sys.executable, '-m', 'orienter_nodes.cli.main', 'bag', 'play', str(bag_dir),
         '--rate', '2', '--topics', *played, '--wait-for-subscribers', '30'],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
    try:
        spin_until(ros_node, lambda: player.poll() is not None, 120.0)
        spin_until(ros_node, lambda: True, 1.0)
    finally:
        player.kill()
        out = player.communicate()[0]
    assert player.returncode == 0, out
    decoded, _ = read_bag(bag_dir)
    assert f'Played {sum(len(decoded[t]) for t in played)} message(s)' in out
    for topic in played:
        assert received[topic] == decoded[topic], topic
    assert received['/gripper/part_pose'] == []           # not asked for
    for sub in subs:
        ros_node.destroy_subscription(sub)


def test_bad_bags_and_rates_are_refused_with_a_reason(tmp_path):
    result = orienter('bag', 'info', str(tmp_path / 'missing'))
    assert result.returncode == 3 and 'is not a bag' in result.stderr
    result = orienter('bag', 'play', str(tmp_path), '--rate', '0')
    assert result.returncode == 3 and 'rate' in result.stderr
    result = orienter('bag', 'record')
    assert result.returncode == 3 and '-a' in result.stderr


def test_the_cell_records_its_whole_run(tmp_path):
    bag_dir = tmp_path / 'cell_run'
    result = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--config',
         str(planner_cell_file(tmp_path)), '--output-dir', str(tmp_path / 'out'), '--no-plots',
         '--domain-id', os.environ['ROS_DOMAIN_ID'], '--record', str(bag_dir)],
        capture_output=True, text=True, timeout=180, env=dict(os.environ), cwd=REPO_ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f'recorded the run to {bag_dir}' in result.stdout
    (path,) = bag_dir.glob('*.mcap')
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        logs = [msg for _, channel, _, msg in reader.iter_decoded_messages(topics=['/rosout'])]
    assert any(log.name == 'planner' and 'planner ready' in log.msg for log in logs), \
        [(log.name, log.msg[:60]) for log in logs] + [result.stdout[-2000:]]
