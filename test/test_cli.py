"""The ``orienter`` client: YAML request parsing (unit) and both verbs against real nodes."""

import math
import threading
import time

import pytest

from orienter_nodes.cli.main import COMMANDS
from orienter_nodes.cli.message_yaml import (
    FieldError, import_type, message_to_ordered_dict, message_to_yaml, set_message_fields)
from orienter_nodes.orchestrator.supervisor import NodeSpec
from support import run_cli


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


@pytest.mark.parametrize('verb', [[]] + [
    [command] + ([verb] if verb else []) for command, (_, verbs) in COMMANDS.items()
    for verb in ([None] + sorted(verbs) if isinstance(verbs, dict) else [None])])
def test_every_verb_has_help(verb):
    result = run_cli(*verb, '--help')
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
    result = run_cli('plot', str(tmp_path / 'bracket.yaml'), '-o', str(tmp_path / 'b.png'))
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
    whole = run_cli('plot', '-', '-o', str(tmp_path / 'r.png'), stdin=request)
    assert whole.returncode == 0 and f'{plan.length} squeeze(s) at {angles}' in whole.stdout


def test_plot_reads_a_dxf_drawing_in_its_units(tmp_path):
    import ezdxf
    from orienter_nodes.planning.orient import plan_orientation
    from orienter_nodes.planning.squeeze import SqueezeFunction
    doc = ezdxf.new()
    doc.header['$INSUNITS'] = 4                                   # millimetres
    corners = [(0, 0), (50, 0), (50, 12), (14, 12), (14, 30), (0, 30)]
    doc.modelspace().add_lwpolyline(corners, close=True)
    doc.saveas(tmp_path / 'bracket.dxf')
    result = run_cli('plot', str(tmp_path / 'bracket.dxf'), '-o', str(tmp_path / 'd.png'))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'd.png').read_bytes()[:4] == b'\x89PNG'
    plan = plan_orientation(SqueezeFunction.from_outline([(x / 1000, y / 1000)
                                                          for x, y in corners]))
    assert f"part 'bracket': 5-vertex hull, {plan.length} squeeze(s)" in result.stdout
    assert f'final width {plan.final_width * 1000:.3f} mm' in result.stdout
    doc = ezdxf.new()                                             # a slot with round ends
    doc.header['$INSUNITS'] = 0                                   # and no units
    doc.modelspace().add_lwpolyline([(0, 0, 0, 0, 0), (40, 0, 0, 0, 1), (40, 20, 0, 0, 0),
                                     (0, 20, 0, 0, 1)], format='xyseb', close=True)
    doc.saveas(tmp_path / 'slot.dxf')
    unitless = run_cli('plot', str(tmp_path / 'slot.dxf'), '-o', str(tmp_path / 's.png'))
    assert unitless.returncode == 3 and '--units' in unitless.stderr, unitless.stderr
    curved = run_cli('plot', str(tmp_path / 'slot.dxf'), '--units', 'mm', '-o',
                     str(tmp_path / 's.png'))
    assert curved.returncode == 0, curved.stderr
    assert "part 'slot':" in curved.stdout and 'push-grasp' in curved.stdout
    assert (tmp_path / 's.png').read_bytes()[:4] == b'\x89PNG'


@pytest.mark.parametrize('text, reason', [
    ('name: rod\noutline: {points: [{x: 0.0, y: 0.0}, {x: 0.01, y: 0.0}]}', 'at least 3'),
    ('name: q\noutline: {pts: []}', "no field 'outline.pts'"),
    ('[1, 2]', 'one PartShape mapping'),
    ('name: [unclosed', 'not valid YAML')])
def test_plot_refuses_a_bad_part_file_with_the_reason(tmp_path, text, reason):
    (tmp_path / 'bad.yaml').write_text(text)
    result = run_cli('plot', str(tmp_path / 'bad.yaml'), '-o', str(tmp_path / 'bad.png'))
    assert result.returncode == 3 and reason in result.stderr, result.stderr
    assert not (tmp_path / 'bad.png').exists()


@pytest.mark.ros
def test_service_call_against_the_planner_node(start_nodes):
    start_nodes(NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                         ready_services=('/plan_orientation',)))
    result = run_cli('service', 'call', '/plan_orientation',
                  'orienter_interfaces/srv/PlanOrientation',
                  '{part: {name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0},'
                  ' {x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}}')
    assert result.returncode == 0, result.stderr
    assert 'requester: making request: orienter_interfaces.srv.PlanOrientation_Request(' \
        in result.stdout
    assert 'response:\norienter_interfaces.srv.PlanOrientation_Response(success=True' \
        in result.stdout
    assert 'plan_length=1' in result.stdout
    bad = run_cli('service', 'call', '/plan_orientation', 'orienter_interfaces/srv/PlanOrientation',
               '{part: {name: x}}', '--yaml')
    assert bad.returncode == 0 and 'success: false' in bad.stdout
    # A fresh participant's discovery can take several announcement periods on a loaded machine
    # (like ros2 service list --no-daemon, the verb shows what it has discovered so far).
    for _ in range(3):
        listed = run_cli('service', 'list', '-t', '--wait', '3')
        if '/plan_orientation [' in listed.stdout:
            break
    assert '/plan_orientation [orienter_interfaces/srv/PlanOrientation]' in listed.stdout
    missing = run_cli('service', 'call', '/no_such_service', 'std_srvs/srv/Trigger',
                      '--timeout', '1')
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
        result = run_cli('topic', 'echo', '/cli_echo_probe', 'std_msgs/msg/Float64', '--count', '2',
                      '--timeout-total', '20')
        typed = run_cli('topic', 'echo', '/cli_echo_probe', '--once', '--field', 'data')
    finally:
        stop.set()
        thread.join()
        ros_node.destroy_publisher(publisher)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count('data: 3.141592653589793\n---\n') == 2
    assert typed.returncode == 0, typed.stderr
    assert typed.stdout.startswith('3.141592653589793\n---')
    assert rclpy.ok()


def test_a_field_array_prints_as_a_yaml_list_and_no_arr_summarises_it():
    import array
    import yaml
    from sensor_msgs.msg import JointState
    from orienter_nodes.cli.message_yaml import field_value, message_to_csv, value_to_yaml
    msg = JointState(name=['l', 'r'], position=[0.05, 0.025])
    printed = value_to_yaml(field_value(msg, 'position'))
    assert 'array(' not in printed and yaml.safe_load(printed) == [0.05, 0.025]
    assert value_to_yaml(array.array('d', [1.5])) == '- 1.5\n'
    summary = yaml.safe_load(message_to_yaml(msg, no_arr=True))
    assert summary['position'] == '<sequence type: double, length: 2>'
    assert summary['header']['frame_id'] == ''
    assert message_to_csv(msg).split(',')[-4:] == ['l', 'r', '0.05', '0.025']
    with pytest.raises(FieldError, match="no field 'nope'"):
        field_value(msg, 'header.nope')


@pytest.mark.parametrize('name, hidden', [
    ('/gripper/execute_plan/_action/status', True), ('/_orienter_cli_list_1/x', True),
    ('/gripper/execute_plan', False), ('/plan_orientation', False)])
def test_hidden_names_follow_ros2cli(name, hidden):
    from orienter_nodes.cli.graph import is_hidden
    assert is_hidden(name) is hidden


def test_topic_hz_statistics_of_known_arrivals():
    import statistics
    from orienter_nodes.cli.verb.topic_hz import rate_line
    rng = __import__('random').Random(3)
    arrivals = [0.0]
    for _ in range(20):
        arrivals.append(arrivals[-1] + rng.uniform(0.01, 0.03))
    deltas = [b - a for a, b in zip(arrivals, arrivals[1:])]
    line = rate_line(arrivals)
    assert line.startswith(f'average rate: {len(deltas) / (arrivals[-1] - arrivals[0]):.3f}\n')
    assert f'min: {min(deltas):.3f}s max: {max(deltas):.3f}s' in line
    assert f'std dev: {statistics.pstdev(deltas):.5f}s window: 21' in line
    assert rate_line([1.0]) is None


def test_interface_show_expands_nested_types_of_the_project_schemas():
    from orienter_nodes.cli.interfaces import SCHEMAS, definition_lines, interface_files
    files = interface_files()
    assert files['orienter_interfaces/msg/PartShape'] == SCHEMAS / 'msg' / 'PartShape.msg'
    lines = definition_lines('orienter_interfaces/msg/PartShape', False, False, files)
    assert lines[:3] == ['string name', 'geometry_msgs/Polygon outline', '\tPoint32[] points']
    assert lines[3:] == ['\t\tfloat32 x', '\t\tfloat32 y', '\t\tfloat32 z', 'float64[] bulges']
    with pytest.raises(LookupError, match='unknown interface'):
        definition_lines('orienter_interfaces/msg/Nope', True, False, files)
