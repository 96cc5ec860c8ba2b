"""The DDS participant profile (orienter_nodes/nodes/dds_profile.py): a peer that freezes in the
middle of discovery must not hide later, healthy endpoints of the same type.

With Fast DDS's default type propagation, this process would ask the frozen peer for the
type's XTypes objects, get no answer, and then never report the healthy publisher either (seen
without the profile: still undiscovered after 25 s; in CI, ``/plan_recognition`` stayed
invisible for the rest of the run after a planner had exited during discovery).
"""

import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import pytest

from orienter_nodes.nodes import dds_profile
from conftest import REPO_ROOT

PEER = '''  # std_msgs/Char: a type no other test module uses (this process has not registered it)
import os, signal, sys, time
import rclpy
from std_msgs.msg import Char
rclpy.init()
node = rclpy.create_node(sys.argv[1])
deadline = time.monotonic() + 60
while sys.argv[2] not in node.get_node_names() and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
publisher = node.create_publisher(Char, '/' + sys.argv[1] + '/chars', 10)
if sys.argv[3] == 'freeze':
    os.kill(os.getpid(), signal.SIGSTOP)     # endpoint announced, type lookups never answered
time.sleep(120)
'''


def test_the_profile_disables_type_propagation_and_ships_with_the_package():
    root = ET.parse(dds_profile.PROFILE_FILE).getroot()
    properties = {p.findtext('{*}name'): p.findtext('{*}value')
                  for p in root.iter('{http://www.eprosima.com}property')}
    assert properties == {'fastdds.type_propagation': 'disabled'}
    participant = root.find('.//{*}participant')
    assert participant.get('is_default_profile') == 'true'


def test_a_profile_the_user_chose_is_kept_and_otherwise_the_project_one_applies():
    env = {}
    assert dds_profile.use_project_profile(env) == str(dds_profile.PROFILE_FILE)
    assert env == {'FASTDDS_DEFAULT_PROFILES_FILE': str(dds_profile.PROFILE_FILE)}
    mine = {'FASTDDS_DEFAULT_PROFILES_FILE': '/etc/my_cell/fastdds.xml'}
    assert dds_profile.use_project_profile(mine) == '/etc/my_cell/fastdds.xml'
    legacy = {'FASTRTPS_DEFAULT_PROFILES_FILE': '/etc/my_cell/old.xml'}
    assert dds_profile.use_project_profile(legacy) == '/etc/my_cell/old.xml'
    assert 'FASTDDS_DEFAULT_PROFILES_FILE' not in legacy
    # The test run itself, and so every node it starts, uses the project's profile.
    assert os.environ['FASTDDS_DEFAULT_PROFILES_FILE'] == str(dds_profile.PROFILE_FILE)


def _topics(node):
    return {name for name, _ in node.get_topic_names_and_types()}


def _start_peer(name, watcher, mode):
    return subprocess.Popen([sys.executable, '-c', PEER, name, watcher, mode],
                            env=dict(os.environ), cwd=REPO_ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def _seen_within(node, topic, seconds):
    import rclpy
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        if topic in _topics(node):
            return True
    return False


@pytest.mark.ros
def test_a_healthy_publisher_is_seen_after_a_peer_of_its_type_froze_in_discovery(ros_node):
    watcher = ros_node.get_name()
    frozen = _start_peer('frozen_peer', watcher, 'freeze')
    healthy = None
    try:
        deadline = time.monotonic() + 60
        while frozen.poll() is None and time.monotonic() < deadline:
            with open(f'/proc/{frozen.pid}/stat') as stat:
                if stat.read().split(') ', 1)[1].startswith('T'):
                    break                                  # stopped itself after announcing
            time.sleep(0.05)
        assert frozen.poll() is None, frozen.stderr.read()
        healthy = _start_peer('healthy_peer', watcher, 'serve')
        assert _seen_within(ros_node, '/healthy_peer/chars', 30.0), \
            'a healthy std_msgs/Char publisher stayed undiscovered after a frozen one'
    finally:
        for proc in (frozen, healthy):
            if proc is not None:
                proc.send_signal(signal.SIGKILL)
                proc.wait(10)
