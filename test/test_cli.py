"""The ``orienter`` client: YAML request parsing (unit) and both verbs against real nodes."""

import math
import os
import subprocess
import sys
import threading
import time

import pytest

from orienter_nodes.cli.message_yaml import (
    FieldError, import_type, message_to_ordered_dict, message_to_yaml, set_message_fields)
from orienter_nodes.orchestrator.supervisor import NodeSpec


def test_yaml_request_fills_nested_messages_like_ros2_service_call():
    srv = import_type('orienter_interfaces/srv/PlanOrientation', 'srv')
    request = srv.Request()
    set_message_fields(request, {'part': {'name': 'sq', 'outline': {'points': [
        {'x': 0, 'y': 0}, {'x': 0.02, 'y': 0.0}, {'x': 0.02, 'y': 0.02}]}},
        'angular_tolerance': 1})
    assert request.part.name == 'sq'
    coords = [c for p in request.part.outline.points for c in (p.x, p.y)]
    assert coords == pytest.approx([0, 0, 0.02, 0, 0.02, 0.02])
    assert request.angular_tolerance == 1.0
    assert import_type('orienter_interfaces/PlanOrientation', 'srv') is srv


@pytest.mark.parametrize('values, needle', [
    ({'nope': 1}, "no field 'nope'"),
    ({'part': 3}, 'give a mapping'),
    ({'part': {'outline': {'points': 5}}}, 'give a list'),
    ({'angular_tolerance': 'wide'}, 'expects double'),
])
def test_bad_yaml_fields_are_named(values, needle):
    request = import_type('orienter_interfaces/srv/PlanOrientation', 'srv').Request()
    with pytest.raises(FieldError, match=needle):
        set_message_fields(request, values)


def test_message_to_yaml_prints_block_yaml():
    from std_msgs.msg import Float64
    assert message_to_yaml(Float64(data=0.25)) == 'data: 0.25\n'
    msg = import_type('orienter_interfaces/srv/PlanOrientation', 'srv').Response(
        gripper_angles=[0.5, 1.0])
    assert message_to_ordered_dict(msg)['gripper_angles'] == [0.5, 1.0]


def _cli(*args, timeout=60, stdin=None):
    return subprocess.run([sys.executable, '-m', 'orienter_nodes.cli.main', *args],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ),
                          input=stdin)


@pytest.mark.parametrize('verb', [[], ['service'], ['service', 'call'], ['topic', 'echo'],
                                  ['service', 'list'], ['topic', 'list'], ['plot']])
def test_every_verb_has_help(verb):
    result = _cli(*verb, '--help')
    assert result.returncode == 0 and 'usage: orienter' in result.stdout


PART_FILE = """# a user's bracket, metres, part frame
name: bracket
outline:
  points: [{x: 0.0, y: 0.0}, {x: 0.05, y: 0.0}, {x: 0.05, y: 0.012}, {x: 0.014, y: 0.012},
           {x: 0.014, y: 0.03}, {x: 0.0, y: 0.03}]
"""


def test_plot_draws_the_plan_of_a_users_part_file(tmp_path):
    from orienter_nodes.planning.orient import plan_orientation
    from orienter_nodes.planning.squeeze import SqueezeFunction
    (tmp_path / 'bracket.yaml').write_text(PART_FILE)
    result = _cli('plot', str(tmp_path / 'bracket.yaml'), '-o', str(tmp_path / 'b.png'))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'b.png').read_bytes()[:4] == b'\x89PNG'
    outline = [(0.0, 0.0), (0.05, 0.0), (0.05, 0.012), (0.014, 0.012), (0.014, 0.03),
               (0.0, 0.03)]
    plan = plan_orientation(SqueezeFunction.from_outline(outline))
    angles = ', '.join(f'{math.degrees(b):.1f}' for b in plan.gripper_angles)
    assert f"part 'bracket': 5-vertex hull, {plan.length} squeeze(s) at {angles} deg" \
        in result.stdout
    assert f'final width {plan.final_width * 1000:.3f} mm' in result.stdout
    points = ', '.join(f'{{x: {x}, y: {y}}}' for x, y in outline)
    request = f'{{part: {{name: bracket, outline: {{points: [{points}]}}}}}}'
    whole = _cli('plot', '-', '-o', str(tmp_path / 'r.png'), stdin=request)
    assert whole.returncode == 0 and f'{plan.length} squeeze(s) at {angles}' in whole.stdout


@pytest.mark.parametrize('text, reason', [
    ('name: rod\noutline: {points: [{x: 0.0, y: 0.0}, {x: 0.01, y: 0.0}]}', 'at least 3'),
    ('name: q\noutline: {pts: []}', "no field 'outline.pts'"),
    ('[1, 2]', 'one PartShape mapping'),
    ('name: [unclosed', 'not valid YAML')])
def test_plot_refuses_a_bad_part_file_with_the_reason(tmp_path, text, reason):
    (tmp_path / 'bad.yaml').write_text(text)
    result = _cli('plot', str(tmp_path / 'bad.yaml'), '-o', str(tmp_path / 'bad.png'))
    assert result.returncode == 3 and reason in result.stderr, result.stderr
    assert not (tmp_path / 'bad.png').exists()


@pytest.mark.ros
def test_service_call_against_the_planner_node(start_nodes):
    start_nodes(NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                         ready_services=('/plan_orientation',)))
    result = _cli('service', 'call', '/plan_orientation',
                  'orienter_interfaces/srv/PlanOrientation',
                  '{part: {name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0},'
                  ' {x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}}')
    assert result.returncode == 0, result.stderr
    assert 'requester: making request: orienter_interfaces.srv.PlanOrientation_Request(' \
        in result.stdout
    assert 'response:\norienter_interfaces.srv.PlanOrientation_Response(success=True' \
        in result.stdout
    assert 'plan_length=1' in result.stdout
    bad = _cli('service', 'call', '/plan_orientation', 'orienter_interfaces/srv/PlanOrientation',
               '{part: {name: x}}', '--yaml')
    assert bad.returncode == 0 and 'success: false' in bad.stdout
    # A fresh participant's discovery can take several announcement periods on a loaded machine
    # (like ros2 service list --no-daemon, the verb shows what it has discovered so far).
    for _ in range(3):
        listed = _cli('service', 'list', '-t', '--wait', '3')
        if '/plan_orientation [' in listed.stdout:
            break
    assert '/plan_orientation [orienter_interfaces/srv/PlanOrientation]' in listed.stdout
    missing = _cli('service', 'call', '/no_such_service', 'std_srvs/srv/Trigger', '--timeout', '1')
    assert missing.returncode == 2 and 'not available' in missing.stderr


@pytest.mark.ros
def test_topic_echo_prints_yaml_messages(ros_node):
    import rclpy
    from std_msgs.msg import Float64
    publisher = ros_node.create_publisher(Float64, '/cli_echo_probe', 10)
    stop = threading.Event()

    def publish():
        while not stop.is_set():
            publisher.publish(Float64(data=math.pi))
            time.sleep(0.05)

    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    try:
        result = _cli('topic', 'echo', '/cli_echo_probe', 'std_msgs/msg/Float64', '--count', '2',
                      '--timeout-total', '20')
        typed = _cli('topic', 'echo', '/cli_echo_probe', '--once', '--field', 'data')
    finally:
        stop.set()
        thread.join()
        ros_node.destroy_publisher(publisher)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count('data: 3.141592653589793\n---\n') == 2
    assert typed.returncode == 0, typed.stderr
    assert typed.stdout.startswith('3.141592653589793\n---')
    assert rclpy.ok()
