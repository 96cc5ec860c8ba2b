"""The acceptance run: ``make demo`` recorded (``orienter_cell --record`` on config/cell.yaml,
every scenario) reads back completely with an independent reader and plays back to a
subscriber, and the demo's plots are written.

The bag is read with the ``mcap`` library and its ``mcap-ros2-support`` decoder, which build
their decoders from the definitions embedded in the file and share no code with the writer
(``rosbags``) or with rclpy.
"""

import os
import subprocess
import sys

from orienter_interfaces.msg import PartReport, SwarmRound
import numpy as np
import pytest
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
import yaml

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.swarm.goals import default_goal
from orienter_nodes.swarm.lattice import cartesian
from support import read_mcap, REPO_ROOT, spin_for

# The whole demo runs in the module's first test: about 90 s on an idle 2-core machine, several
# times that on a busy one, so the test timeout is raised above the demo's own limit.
pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timeout(960)]

CONFIG = cell_config.load(REPO_ROOT / 'config' / 'cell.yaml')
FEED = {mode['action'].rsplit('/feed', 1)[0] + '/part_reports': mode['parts']
        for mode in yaml.safe_load((REPO_ROOT / 'config' / 'cell.yaml').read_text())[
            'cell_feed']['modes']}
"""Each controller's part-report topic and the parts its mode feeds (cell_feed in cell.yaml)."""


@pytest.fixture(scope='module')
def demo(tmp_path_factory):
    """``make demo``'s run with ``--record``: its printout, output directory and bag."""
    out = tmp_path_factory.mktemp('demo')
    bag_dir = out / 'bag'
    result = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--config',
         str(REPO_ROOT / 'config' / 'cell.yaml'), '--output-dir', str(out / 'out'),
         '--domain-id', os.environ['ROS_DOMAIN_ID'], '--record', str(bag_dir)],
        capture_output=True, text=True, timeout=840, env=dict(os.environ), cwd=REPO_ROOT)
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    assert f'recorded the run to {bag_dir}' in result.stdout
    return result.stdout, out / 'out', bag_dir


def read_all(bag_dir):
    """{topic: [decoded message, ...]} of every message, the summary's counts and the
    metadata.yaml counts."""
    decoded, counts = read_mcap(bag_dir)
    info = yaml.safe_load((bag_dir / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    listed = {t['topic_metadata']['name']: t['message_count']
              for t in info['topics_with_message_count']}
    return decoded, counts, listed


def test_the_demo_passes_and_writes_every_plot(demo):
    stdout, out, _ = demo
    assert f'report: {len(CONFIG.scenarios)}/{len(CONFIG.scenarios)} scenario(s) passed' \
        in stdout
    expected = {f'orientation_{name}.png' for name in (*CONFIG.parts, *CONFIG.curved_parts)}
    expected |= {'swarm_rounds.png', 'cell_timeline.png'}
    written = {p.name for p in out.glob('*.png')}
    assert expected <= written, sorted(expected - written)
    assert all((out / name).read_bytes()[:4] == b'\x89PNG' for name in expected)
    assert (out / 'swarm.gif').read_bytes()[:6] == b'GIF89a'


def test_every_recorded_message_decodes_and_the_counts_agree(demo):
    _, _, bag_dir = demo
    decoded, counts, listed = read_all(bag_dir)
    # (a topic discovered but silent, e.g. a camera that saw no part, has a channel and 0)
    assert {t: len(m) for t, m in decoded.items()} == {t: n for t, n in counts.items() if n} \
        == {t: n for t, n in listed.items() if n}
    assert set(counts) == set(listed)
    for topic in ('/cell/markers', '/cell/transforms', '/diagnostics', '/jaw_width',
                  '/belt/arrivals', '/hex/round', '/camera/mark', '/rosout', *FEED):
        assert decoded.get(topic), f'{topic} was not recorded'
    # Every part the cell fed has its one report in the bag.
    for topic, parts in FEED.items():
        ids = [m.part_id for m in decoded[topic]]
        assert len(ids) == len(set(ids)) == parts, (topic, ids)
    # The last scene recorded shows the swarm's goal (the demo's last scenario).
    last = {m.ns: m for m in decoded['/cell/markers'][-1].markers if m.action == 0}
    goal = np.array([(p.x, p.y) for p in last['hex_goal'].points]).reshape(-1, 12, 2)
    view = yaml.safe_load((REPO_ROOT / 'config' / 'cell_view.yaml').read_text())[
        'cell_view']['ros__parameters']
    origin = (view['lattice_origin_x'], view['lattice_origin_y'])
    expected = sorted(tuple(np.round(np.add(cartesian(c, view['hex_radius']), origin), 9))
                      for c in default_goal())
    assert sorted(tuple(np.round(c, 9)) for c in goal.mean(axis=1)) == expected


def test_the_recorded_reports_and_rounds_play_back_to_a_subscriber(demo, ros_node):
    _, _, bag_dir = demo
    decoded, _, _ = read_all(bag_dir)
    played = {'/cell/part_reports': PartReport, '/hex/round': SwarmRound}
    received = {t: [] for t in played}
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
    subs = [ros_node.create_subscription(kind, topic, received[topic].append, qos)
            for topic, kind in played.items()]
    player = subprocess.Popen(
        [sys.executable, '-m', 'orienter_nodes.cli.main', 'bag', 'play', str(bag_dir),
         '--rate', '20', '--topics', *played, '--wait-for-subscribers', '30'],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ))
    try:
        while player.poll() is None:
            rclpy.spin_once(ros_node, timeout_sec=0.05)
        spin_for(ros_node, 1.0)
    finally:
        player.kill()
        out = player.communicate()[0]
        for sub in subs:
            ros_node.destroy_subscription(sub)
    assert player.returncode == 0, out
    assert [m.part_id for m in received['/cell/part_reports']] == \
        [m.part_id for m in decoded['/cell/part_reports']]
    assert [(m.run, m.round, m.moves) for m in received['/hex/round']] == \
        [(m.run, m.round, m.moves) for m in decoded['/hex/round']]
