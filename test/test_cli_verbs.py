"""Every ``orienter`` verb against a real planner and gripper, each in its own process over DDS:
what it prints (ros2cli's format), its exit status, hidden names, refusals, and the hint a
client on the wrong domain gets."""

import math
import os
import pathlib
import re
import subprocess
import sys

import pytest
import yaml

from orienter_nodes.orchestrator.supervisor import NodeSpec
from support import run_cli

pytestmark = pytest.mark.ros

REPO = pathlib.Path(__file__).resolve().parents[1]
SQUARE = 0.02
SQUARE_YAML = ('{name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0}, '
               '{x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}')


@pytest.fixture(scope='module')
def cell(start_nodes):
    """A planner and a gripper (physics as fast as possible), shared by the module's tests."""
    return start_nodes(
        NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                 ready_services=('/plan_orientation',)),
        NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                 ros_args=('-p', 'real_time:=false'),
                 ready_services=('/gripper/place_part',),
                 ready_actions=('/gripper/execute_plan',)), timeout=60)


@pytest.fixture(scope='module')
def placed(cell):
    """The square placed between the gripper's jaws (through the CLI's service call)."""
    result = run_cli('service', 'call', '/gripper/place_part', 'orienter_interfaces/srv/PlacePart',
                     f'{{part: {SQUARE_YAML}, pose: {{x: 0.0, y: 0.0, theta: 0.3}}}}', '--yaml')
    assert 'success: true' in result.stdout, result.stdout + result.stderr
    return cell


def listed(*args, needle):
    """A list verb's output once it shows ``needle``, a line or a tuple of lines (discovery
    can take a few announcement periods on a loaded machine; like ros2cli without its daemon,
    a verb shows what it has found so far)."""
    needles = (needle,) if isinstance(needle, str) else needle
    for _ in range(3):
        result = run_cli(*args, '--wait', '3')
        if all(n in result.stdout for n in needles):
            break
    return result


def test_node_list_and_info(cell):
    nodes = listed('node', 'list', needle=('/planner\n', '/gripper\n'))
    assert {'/gripper', '/planner'} <= set(nodes.stdout.split())
    assert not any(n.startswith('/_') for n in nodes.stdout.split())      # the CLI's own
    assert '/_orienter_cli_list' in run_cli('node', 'list', '-a', '--wait', '3').stdout
    info = run_cli('node', 'info', '/gripper')
    assert info.returncode == 0, info.stderr
    text = info.stdout
    assert text.startswith('/gripper\n  Subscribers:\n')
    publishers = text.split('  Publishers:\n')[1].split('  Service Servers:')[0]
    assert '    /jaw_width: std_msgs/msg/Float64\n' in publishers
    assert '    /gripper/execute_plan: orienter_interfaces/action/ExecutePlan' in \
        text.split('  Action Servers:\n')[1]
    assert '_action' not in text
    assert '_action/status' in run_cli('node', 'info', '/gripper', '--include-hidden').stdout


def test_action_list_info_and_send_goal_with_feedback(placed):
    actions = listed('action', 'list', '-t', needle='/gripper/execute_plan')
    assert '/gripper/execute_plan [orienter_interfaces/action/ExecutePlan]' in \
        actions.stdout.splitlines()
    info = run_cli('action', 'info', '/gripper/execute_plan', '-t')
    assert info.stdout.startswith('Action: /gripper/execute_plan\nAction clients: '), info.stdout
    assert info.stdout.endswith('Action servers: 1\n    /gripper '
                                '[orienter_interfaces/action/ExecutePlan]\n'), info.stdout
    angles = [0.0, 0.7]
    goal = run_cli('action', 'send_goal', '/gripper/execute_plan',
                   'orienter_interfaces/action/ExecutePlan',
                   f'{{gripper_angles: {angles}}}', '--feedback', timeout=180)
    assert goal.returncode == 0, goal.stdout + goal.stderr
    out = goal.stdout
    assert out.startswith('Waiting for an action server to become available...\nSending goal:\n')
    assert re.search(r'Goal accepted with ID: [0-9a-f]{32}\n', out)
    assert 'Feedback:\n    step_index: ' in out
    assert out.rstrip().endswith('Goal finished with status: SUCCEEDED')
    result = yaml.safe_load(out.split('Result:\n    ', 1)[1].split('\nGoal finished')[0])
    assert result['success'] is True
    # A square squeezed at any angle comes to rest flat between the jaws: width = its side.
    assert result['measured_widths'] == pytest.approx([SQUARE] * len(angles), rel=0.01)
    wrong = run_cli('action', 'send_goal', '/gripper/execute_plan',
                    'orienter_interfaces/action/RecognizePart', '{}', '--timeout', '5')
    assert wrong.returncode == 3 and 'type mismatch' in wrong.stderr
    assert 'orienter_interfaces/action/ExecutePlan' in wrong.stderr


def test_param_verbs_read_refuse_and_load(cell, tmp_path):
    names = run_cli('param', 'list', '/gripper', '--param-type')
    assert names.returncode == 0, names.stderr
    assert names.stdout.startswith('/gripper:\n')
    assert '  contact_friction (type: double)\n' in names.stdout
    got = run_cli('param', 'get', '/gripper', 'real_time')
    assert got.stdout == 'Boolean value is: False\n'
    assert run_cli('param', 'get', '/gripper', 'real_time', '--hide-type').stdout == 'False\n'
    described = run_cli('param', 'describe', '/gripper', 'contact_friction').stdout
    assert described.startswith('Parameter name: contact_friction\n  Type: double\n')
    assert '    Read only: true\n' in described
    refused = run_cli('param', 'set', '/gripper', 'contact_friction', '0.3')
    assert refused.returncode == 1
    assert refused.stderr.startswith('Setting parameter failed: ') and \
        'contact_friction' in refused.stderr
    dumped = yaml.safe_load(run_cli('param', 'dump', '/planner').stdout)
    planner = dumped['planner']['ros__parameters']
    changed = planner['max_part_size'] / 2
    accepted = run_cli('param', 'set', '/planner', 'max_part_size', str(changed))
    assert accepted.stdout == 'Set parameter successful\n', accepted.stderr
    assert run_cli('param', 'get', '/planner', 'max_part_size', '--hide-type').stdout == \
        f'{changed}\n'
    planner['max_part_size'] = changed * 1.5
    params_file = tmp_path / 'planner.yaml'
    params_file.write_text(yaml.safe_dump({'planner': {'ros__parameters': {
        'max_part_size': planner['max_part_size'], 'length_tolerance': 1.0}}}))
    loaded = run_cli('param', 'load', '/planner', str(params_file))
    assert 'Set parameter max_part_size successful' in loaded.stdout
    assert 'Set parameter length_tolerance failed' in loaded.stderr
    assert loaded.returncode == 1
    assert float(run_cli('param', 'get', '/planner', 'max_part_size', '--hide-type').stdout) \
        == pytest.approx(planner['max_part_size'])


def test_interface_list_and_show():
    listing = run_cli('interface', 'list').stdout
    assert listing.startswith('Messages:\n')
    for kind, heading in (('msg', 'Messages:'), ('srv', 'Services:'), ('action', 'Actions:')):
        block = listing.split(heading + '\n')[1].split(':\n')[0]
        project = sorted(p.stem for p in (REPO / 'msg_schemas' / kind).glob(f'*.{kind}'))
        assert project and all(f'    orienter_interfaces/{kind}/{name}' in block
                               for name in project)
    assert '    std_msgs/msg/Float64\n' in listing
    shown = run_cli('interface', 'show', 'orienter_interfaces/srv/PlacePart')
    assert shown.returncode == 0, shown.stderr
    own = (REPO / 'msg_schemas' / 'srv' / 'PlacePart.srv').read_text().splitlines()
    assert [line for line in shown.stdout.splitlines() if not line.startswith('\t')] == own
    assert '\tgeometry_msgs/Polygon outline\n\t\tPoint32[] points\n\t\t\tfloat32 x\n' in \
        shown.stdout
    bare = run_cli('interface', 'show', '--no-comments', 'orienter_interfaces/srv/PlacePart')
    assert '#' not in bare.stdout and '---\n' in bare.stdout
    assert run_cli('interface', 'show', 'orienter_interfaces/msg/Nope').returncode == 3


def test_topic_list_info_type_hz(cell):
    topics = listed('topic', 'list', '-t', needle='/jaw_width')
    assert '/jaw_width [std_msgs/msg/Float64]' in topics.stdout.splitlines()
    assert '_action' not in topics.stdout
    hidden = run_cli('topic', 'list', '--include-hidden-topics', '--wait', '3').stdout
    assert '/gripper/execute_plan/_action/status' in hidden
    assert run_cli('topic', 'type', '/jaw_width').stdout == 'std_msgs/msg/Float64\n'
    info = run_cli('topic', 'info', '/jaw_width')
    assert info.stdout.startswith('Type: std_msgs/msg/Float64\nPublisher count: 1\n')
    verbose = run_cli('topic', 'info', '/jaw_width', '-v').stdout
    assert 'Endpoint type: PUBLISHER\n' in verbose and '  Reliability: RELIABLE\n' in verbose
    rate = float(yaml.safe_load(run_cli('param', 'get', '/gripper', 'publish_rate',
                                        '--hide-type').stdout))
    hz = run_cli('topic', 'hz', '/jaw_width', '--duration', '4')
    reports = re.findall(r'average rate: ([0-9.]+)\n\tmin: [0-9.]+s max: [0-9.]+s std dev: '
                         r'[0-9.]+s window: (\d+)\n', hz.stdout)
    assert reports, hz.stdout + hz.stderr
    # the wall-clock rate of a timer on a shared machine: at most the set rate, not far below
    assert 0.3 * rate < float(reports[-1][0]) < 1.2 * rate


def test_topic_echo_field_no_arr_csv_qos_and_silence(placed):
    field = run_cli('topic', 'echo', '/gripper/joint_states', '--once', '--field', 'position')
    assert field.returncode == 0, field.stderr
    position = yaml.safe_load(field.stdout.split('---')[0])
    assert isinstance(position, list) and len(position) == 5 and 'array(' not in field.stdout
    jaws = float(run_cli('topic', 'echo', '/jaw_width', '--once', '--field', 'data')
                 .stdout.split('\n')[0])
    assert sum(position[:2]) == pytest.approx(jaws, abs=0.01)     # each jaw at half the width
    no_arr = run_cli('topic', 'echo', '/gripper/joint_states', '--once', '--no-arr').stdout
    assert "position: '<sequence type: double, length: 5>'\n" in no_arr
    csv = run_cli('topic', 'echo', '/gripper/part_pose', '--once', '--csv',
                  '--qos-reliability', 'best_effort', '--qos-depth', '1').stdout.split('\n')[0]
    assert len(csv.split(',')) == 3 and all(math.isfinite(float(v)) for v in csv.split(','))
    latched = run_cli('topic', 'echo', '/gripper/part_shape', '--once', '--field', 'name',
                      '--qos-durability', 'transient_local')
    assert latched.stdout.startswith('square\n---'), latched.stderr
    silent = run_cli('topic', 'echo', '/cli_silent_topic', 'std_msgs/msg/Float64', '--once',
                     '--timeout', '2', timeout=30)
    assert silent.returncode == 2 and 'received 0 of 1' in silent.stderr


def test_topic_pub_reaches_an_echo(cell):
    echo = subprocess.Popen([sys.executable, '-m', 'orienter_nodes.cli.main', 'topic', 'echo',
                             '/cli_pub_probe', 'std_msgs/msg/Float64', '--once', '--timeout',
                             '60'], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ))
    try:
        pub = run_cli('topic', 'pub', '/cli_pub_probe', 'std_msgs/msg/Float64', '{data: 0.125}',
                      '--times', '3', '-r', '5', '--timeout', '30')
        out, err = echo.communicate(timeout=90)
    finally:
        echo.kill()
    assert pub.stdout.startswith('publisher: beginning loop\npublishing #1: '
                                 'std_msgs.msg.Float64(data=0.125)\n')
    assert pub.stdout.count('publishing #') == 3
    assert out.startswith('data: 0.125\n---\n'), err


def test_service_list_type_find_and_call(cell):
    services = listed('service', 'list', '-t', needle='/planner/ping')
    assert '/planner/ping [std_srvs/srv/Trigger]' in services.stdout.splitlines()
    assert '_action' not in services.stdout and '/_orienter_cli' not in services.stdout
    hidden = run_cli('service', 'list', '--include-hidden-services', '--wait', '3').stdout
    assert '/gripper/execute_plan/_action/send_goal' in hidden
    assert run_cli('service', 'type', '/planner/ping').stdout == 'std_srvs/srv/Trigger\n'
    found = run_cli('service', 'find', 'std_srvs/srv/Trigger', '--wait', '5').stdout.split()
    assert '/planner/ping' in found and all(not n.startswith('/gripper/') for n in found)
    wrong = run_cli('service', 'call', '/plan_orientation', 'std_srvs/srv/Trigger',
                    '--timeout', '5')
    assert wrong.returncode == 3 and 'type mismatch' in wrong.stderr
    assert 'orienter_interfaces/srv/PlanOrientation' in wrong.stderr


def test_service_call_rate_repeats_without_repeat(cell):
    calls = subprocess.Popen([sys.executable, '-m', 'orienter_nodes.cli.main', 'service', 'call',
                              '/planner/ping', 'std_srvs/srv/Trigger', '-r', '10'],
                             stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    responses = 0
    try:
        for line in calls.stdout:
            responses += line.startswith('response:')
            if responses == 3:
                break
    finally:
        calls.kill()
        calls.wait()
    assert responses == 3
    counted = run_cli('service', 'call', '/planner/ping', 'std_srvs/srv/Trigger', '-r', '20',
                      '--repeat', '2')
    assert counted.returncode == 0 and counted.stdout.count('response:') == 2


def test_a_client_on_the_wrong_domain_is_told_which_domain_it_searched(cell):
    other = str(150 + int(os.environ['ROS_DOMAIN_ID']) % 50)
    env = {'ROS_DOMAIN_ID': other}
    for args in (('service', 'call', '/planner/ping', 'std_srvs/srv/Trigger', '--timeout', '2'),
                 ('param', 'get', '/planner', 'max_part_size', '--timeout', '2'),
                 ('node', 'info', '/planner', '--timeout', '2')):
        missed = run_cli(*args, env=env)
        assert missed.returncode == 2, (args, missed.stdout, missed.stderr)
        assert f'ROS_DOMAIN_ID={other}' in missed.stderr and 'export ROS_DOMAIN_ID=' in \
            missed.stderr
    empty = run_cli('service', 'list', '--wait', '1', env=env)
    assert empty.stdout == '' and f'ROS_DOMAIN_ID={other}' in empty.stderr
