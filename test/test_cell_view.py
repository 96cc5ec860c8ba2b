"""``cell_view`` against a running cell over DDS: ``/cell/markers`` and ``/cell/transforms``
show the gripper's part, jaws and angle, the belt's arrival and the swarm's lattice as the nodes
report them, and its Foxglove WebSocket streams the same scene to a plain WebSocket client."""

import asyncio
import json
import math
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, Pose2D, TransformStamped
from orienter_interfaces.action import ExecutePlan
from orienter_interfaces.srv import NextPart, PlacePart
import numpy as np
import pytest
import rclpy
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray
import websockets
import yaml

from orienter_nodes.nodes import qos
from orienter_nodes.nodes.conversions import cells_from_msg, part_msg, quaternion_yaw
from orienter_nodes.orchestrator.ros_client import (action_client, call_service, run_action,
                                                    service_client)
from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs, reconfigure
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.lattice import cartesian
from orienter_nodes.swarm.run import replay_frames
from support import admissible_random_goals, REPO_ROOT

pytestmark = pytest.mark.ros

L_SHAPE = np.array([(0.0, 0.0), (0.04, 0.0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03),
                    (0.0, 0.03)])
ANGLES = [0.3, 1.1]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(('127.0.0.1', port)) == 0


PORT = free_port()
GOAL = sorted(next(admissible_random_goals(random.Random(5), 1, sizes=(6, 6))))
NODES = [NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false'), ready_services=('/gripper/place_part',),
                  ready_actions=('/gripper/execute_plan',)),
         NodeSpec('belt', 'orienter_nodes.nodes.belt_node', 'config/belt.yaml',
                  ready_services=('/belt/next_part',)),
         NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                  ready_actions=('/hex/reconfigure',)),
         *module_host_specs(len(GOAL), 1),
         NodeSpec('cell_view', 'orienter_nodes.nodes.cell_view_node', 'config/cell_view.yaml',
                  ros_args=('-p', f'foxglove_port:={PORT}'), ready_topics=('/cell/markers',))]


def spin_until(node, done, timeout=30.0, what='the condition'):
    deadline = time.monotonic() + timeout
    while not done():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        rclpy.spin_once(node, timeout_sec=0.05)


class Latest:
    """The latest message of each subscribed topic."""

    def __init__(self, node, topics):
        self.msgs = {}
        self.subs = [node.create_subscription(t, name, lambda m, n=name: self.msgs.update({n: m}),
                                              q) for name, t, q in topics]


def markers_by_ns(array: MarkerArray) -> dict[str, list[Marker]]:
    out = {}
    for m in array.markers:
        if m.action == Marker.ADD:
            out.setdefault(m.ns, []).append(m)
    return out


def jaw_gap(jaws, beta: float) -> float:
    """Distance between the faces of the two drawn jaws across the gripper angle beta."""
    low, high = sorted(jaws, key=lambda m: m.id)
    axis = np.array([-math.sin(beta), math.cos(beta)])
    return float((np.array([high.pose.position.x, high.pose.position.y])
                  - np.array([low.pose.position.x, low.pose.position.y])) @ axis - low.scale.y)


def reported_width(joint_states) -> float:
    joints = dict(zip(joint_states.name, joint_states.position))
    return joints['left_jaw_joint'] + joints['right_jaw_joint']


def points(marker) -> np.ndarray:
    return np.array([(p.x, p.y) for p in marker.points])


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    start_nodes(*NODES, timeout=90.0)
    place = service_client(ros_node, PlacePart, '/gripper/place_part')
    answer = call_service(ros_node, place, PlacePart.Request(
        part=part_msg('l_shape', L_SHAPE), pose=Pose2D(x=0.002, y=-0.001, theta=0.4)), 20.0)
    assert answer.success, answer.message
    execute = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
    accepted, result = run_action(ros_node, execute, ExecutePlan.Goal(gripper_angles=ANGLES),
                                  60.0)
    assert accepted and result.success, result.message
    return ros_node, result


def test_markers_show_the_part_jaws_and_angle_the_gripper_reports(cell):
    node, result = cell
    latest = Latest(node, [('/cell/markers', MarkerArray, qos.SCENE),
                           ('/gripper/joint_states', JointState, qos.JAW_WIDTH),
                           ('/gripper/part_pose', Pose2D, qos.PART_POSE)])
    final = result.final_pose

    def drawn_at_rest():
        ns = markers_by_ns(latest.msgs['/cell/markers']) if '/cell/markers' in latest.msgs \
            else {}
        return 'part' in ns and 'jaws' in ns and '/gripper/joint_states' in latest.msgs and \
            np.allclose(points(ns['part'][0])[0], [final.x, final.y], atol=1e-9) and \
            abs(jaw_gap(ns['jaws'], ANGLES[-1])
                - reported_width(latest.msgs['/gripper/joint_states'])) < 1e-9

    # The view follows the gripper: once the gripper is idle, the markers show what it reports.
    spin_until(node, drawn_at_rest, what='markers of the part at its final pose')
    array = latest.msgs['/cell/markers']
    assert array.markers[0].action == Marker.DELETEALL
    assert {m.header.frame_id for m in array.markers} == {'cell'}
    ns = markers_by_ns(array)
    # The outline: the part's own outline at the pose the gripper reports.
    c, s = math.cos(final.theta), math.sin(final.theta)
    expected = L_SHAPE @ np.array([[c, s], [-s, c]]) + (final.x, final.y)
    (outline,) = ns['part']
    assert outline.type == Marker.LINE_STRIP
    assert np.allclose(points(outline)[:-1], expected, atol=1e-6)
    # The jaws: at the last gripper angle, faces apart by the width the joints report (the
    # plan ends with a release: they are open), on either side of the part.
    width = reported_width(latest.msgs['/gripper/joint_states'])
    low, high = sorted(ns['jaws'], key=lambda m: m.id)
    beta = ANGLES[-1]
    axis = np.array([-math.sin(beta), math.cos(beta)])
    for jaw in (low, high):
        assert jaw.type == Marker.CUBE
        assert quaternion_yaw(jaw.pose.orientation) == pytest.approx(beta)
    t = low.scale.y
    assert width > result.measured_widths[-1]       # the plan ended with a release
    across = expected @ axis
    assert np.array([low.pose.position.x, low.pose.position.y]) @ axis + t / 2 < across.min()
    assert np.array([high.pose.position.x, high.pose.position.y]) @ axis - t / 2 > across.max()
    (label,) = ns['jaw_width']
    assert f'{width * 1000:.3f} mm' in label.text
    (arrow,) = ns['gripper_angle']
    assert f'{math.degrees(beta):.2f} deg' in arrow.text
    # Station grippers that are not running draw no jaws: one gripper, one pair.
    assert len(ns['jaws']) == 2
    # Each camera's field is drawn where its parameter file puts it.
    fields = {m.id: points(m) for m in ns['camera_field']}
    assert sorted(fields) == [0, 1]
    for ident, (name, key) in enumerate((('camera.yaml', 'camera'),
                                         ('cell_camera.yaml', '/cell/camera'))):
        camera = yaml.safe_load((REPO_ROOT / 'config' / name).read_text())[key][
            'ros__parameters']
        field = fields[ident]
        assert (field.min(axis=0) + field.max(axis=0)) / 2 == \
            pytest.approx([camera['centre_x'], camera['centre_y']])
        span = field.max(axis=0) - field.min(axis=0)
        assert span == pytest.approx([camera['field_of_view'],
                                      camera['field_of_view'] * camera['height']
                                      / camera['width']])


def test_the_view_reports_its_marker_rate_on_diagnostics(cell):
    node, _ = cell
    seen = {}
    sub = node.create_subscription(DiagnosticArray, '/diagnostics',
                                   lambda m: seen.update({s.name: s for s in m.status}),
                                   qos.DIAGNOSTICS)
    spin_until(node, lambda: '/cell_view' in seen, what='/cell_view on /diagnostics')
    node.destroy_subscription(sub)
    values = {kv.key: kv.value for kv in seen['/cell_view'].values}
    assert values['/cell/markers target (Hz)'] == '5'
    assert float(values['/cell/markers rate (Hz)']) > 0


def test_transforms_give_the_gripper_and_part_frames(cell):
    node, result = cell
    frames = {}
    sub = node.create_subscription(TransformStamped, '/cell/transforms',
                                   lambda m: frames.update({m.child_frame_id: m}),
                                   qos.SCENE_TRANSFORMS)
    spin_until(node, lambda: {'gripper', 'gripper/part', 'camera', 'cell/camera', 'belt'}
               <= set(frames))
    node.destroy_subscription(sub)
    gripper, part = frames['gripper'], frames['gripper/part']
    assert gripper.header.frame_id == part.header.frame_id == 'cell'
    assert quaternion_yaw(gripper.transform.rotation) == pytest.approx(ANGLES[-1])
    final = result.final_pose
    assert (part.transform.translation.x, part.transform.translation.y) == \
        pytest.approx((final.x, final.y), abs=1e-9)
    assert quaternion_yaw(part.transform.rotation) % (2 * math.pi) == \
        pytest.approx(final.theta % (2 * math.pi), abs=1e-9)


def subscribed(node, topic: str, node_name: str) -> bool:
    return any(info.node_name == node_name for info in node.get_subscriptions_info_by_topic(topic))


def test_an_arrival_on_the_belt_is_drawn_at_the_sensing_spot(cell):
    node, _ = cell
    latest = Latest(node, [('/cell/markers', MarkerArray, qos.SCENE)])
    next_part = service_client(node, NextPart, '/belt/next_part')
    spin_until(node, lambda: subscribed(node, '/belt/arrivals', 'cell_view'),
               what='cell_view subscribed to /belt/arrivals')
    # An arrival is a volatile event: one published before the belt's writer has matched
    # cell_view's reader (discovery on a busy machine) is not delivered, by design. So the
    # belt is asked for up to three parts; the view must draw one of them, and the one drawn
    # must be the part that arrived.
    def drawn(part_id):
        ns = markers_by_ns(latest.msgs.get('/cell/markers', MarkerArray()))
        return any(m.id == part_id for m in ns.get('belt_part', []))

    asked = []
    while len(asked) < 3 and not (asked and drawn(asked[-1])):
        answer = call_service(node, next_part, NextPart.Request(), 20.0)
        assert answer.success, answer.message
        asked.append(answer.arrival.part_id)
        deadline = time.monotonic() + 10.0
        while not drawn(asked[-1]) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
    assert drawn(asked[-1]), f'none of belt parts {asked} drawn on /cell/markers'
    ns = markers_by_ns(latest.msgs['/cell/markers'])
    (marker,) = ns['belt_part']
    pose, outline = answer.arrival.pose, np.array([(p.x, p.y)
                                                   for p in answer.arrival.part.outline.points])
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    assert np.allclose(points(marker)[:-1], outline @ np.array([[c, s], [-s, c]])
                       + (pose.x, pose.y), atol=1e-6)
    assert [m.text for m in sorted(ns['station_names'], key=lambda m: m.id)] == \
        ['sensing spot', 'station_0', 'station_1']


def test_the_verifying_cameras_mark_is_drawn_in_its_field(cell):
    """A mark the cell's camera reports on /cell/camera/mark (a PointStamped, as the camera
    node publishes it) is drawn as that camera's mark."""
    node, _ = cell
    latest = Latest(node, [('/cell/markers', MarkerArray, qos.SCENE)])
    mark = node.create_publisher(PointStamped, '/cell/camera/mark', qos.CAMERA_OUTPUT)
    spin_until(node, lambda: subscribed(node, '/cell/camera/mark', 'cell_view'),
               what='cell_view subscribed to /cell/camera/mark')
    at = (0.4123, -0.0071)

    def drawn():
        ns = markers_by_ns(latest.msgs.get('/cell/markers', MarkerArray()))
        return any(m.id == 1 and (m.pose.position.x, m.pose.position.y) == pytest.approx(at)
                   for m in ns.get('camera_mark', []))

    deadline = time.monotonic() + 30.0
    while not drawn():          # volatile: published again until the view has matched it
        assert time.monotonic() < deadline, 'timed out waiting for the cell camera\'s mark'
        msg = PointStamped()
        msg.header.frame_id = 'world'
        msg.point.x, msg.point.y = at
        mark.publish(msg)
        for _ in range(4):
            rclpy.spin_once(node, timeout_sec=0.05)
    node.destroy_publisher(mark)


def test_the_lattice_shows_the_goal_and_the_modules_of_a_swarm_run(cell):
    node, _ = cell
    latest = Latest(node, [('/cell/markers', MarkerArray, qos.SCENE)])
    accepted, result = reconfigure(node, GOAL, 'prefer_se', 120.0)
    assert accepted and result.success, result.message
    frames = replay_frames(chain_cells(len(GOAL)), [(m.round, m.module_id, m.direction)
                                                    for m in result.accepted_moves],
                           result.rounds)
    radius = 0.01
    origin = np.array([0.0, -0.3])      # config/cell_view.yaml

    def centres(cells):
        return sorted(tuple(np.round(np.array(cartesian(c, radius)) + origin, 9)) for c in cells)

    def drawn_modules():
        ns = markers_by_ns(latest.msgs.get('/cell/markers', MarkerArray()))
        if 'hex_modules' not in ns:
            return None
        tri = points(ns['hex_modules'][0]).reshape(-1, 6, 3, 2)
        return sorted(tuple(np.round(c, 9)) for c in tri[:, :, 0].mean(axis=1))

    # The modules as last sensed: the world's cells at the start of the last round or after it.
    wanted = [centres(frames[-2]), centres(frames[-1])]
    spin_until(node, lambda: drawn_modules() in wanted, what='the final lattice')
    ns = markers_by_ns(latest.msgs['/cell/markers'])
    goal = points(ns['hex_goal'][0]).reshape(-1, 12, 2).mean(axis=1)
    assert sorted(tuple(np.round(c, 9)) for c in goal) == centres(GOAL)
    assert sorted(cells_from_msg(result.final_cells)) == sorted(GOAL)
    (caption,) = ns['hex_caption']
    assert f'{len(GOAL)} modules' in caption.text


SUBPROTOCOLS = ['foxglove.sdk.v1', 'foxglove.websocket.v1']
"""What a Foxglove client offers: the SDK's protocol (the successor of foxglove.websocket.v1,
with the same serverInfo / advertise / subscribe operations and binary message frames) first."""


async def _foxglove_messages(port: int, topics: set[str], wanted: int, timeout: float):
    """Connect as Foxglove does, subscribe to ``topics`` and return {topic: [payload, ...]} once
    every topic has ``wanted`` messages."""
    received = {t: [] for t in topics}
    async with websockets.connect(f'ws://127.0.0.1:{port}', subprotocols=SUBPROTOCOLS) as ws:
        assert ws.subprotocol == SUBPROTOCOLS[0]
        channels, subscribed = {}, False
        deadline = time.monotonic() + timeout
        while min(len(v) for v in received.values()) < wanted:
            assert time.monotonic() < deadline, f'foxglove: {received.keys()} {channels}'
            frame = await asyncio.wait_for(ws.recv(), timeout)
            if isinstance(frame, str):
                msg = json.loads(frame)
                if msg.get('op') == 'advertise':
                    channels.update({c['id']: c for c in msg['channels']})
                if not subscribed and topics <= {c['topic'] for c in channels.values()}:
                    subs = [{'id': k, 'channelId': cid} for k, cid in
                            enumerate(c for c in channels if channels[c]['topic'] in topics)]
                    await ws.send(json.dumps({'op': 'subscribe', 'subscriptions': subs}))
                    by_sub = {s['id']: channels[s['channelId']]['topic'] for s in subs}
                    subscribed = True
            elif frame[0] == 0x01 and subscribed:           # messageData
                (sub_id,) = struct.unpack_from('<I', frame, 1)
                received[by_sub[sub_id]].append(bytes(frame[13:]))
        return received, channels


def test_foxglove_streams_the_scene_and_the_gripper_state(cell):
    node, result = cell
    received, channels = asyncio.run(_foxglove_messages(
        PORT, {'/cell/scene', '/gripper/state', '/cell/transforms'}, 2, 60.0))
    schemas = {c['topic']: c['schemaName'] for c in channels.values()}
    assert schemas['/cell/scene'] == 'foxglove.SceneUpdate'
    assert schemas['/cell/transforms'] == 'foxglove.FrameTransforms'
    scene = received['/cell/scene'][-1]
    for entity in (b'part', b'jaws', b'jaw_width', b'gripper_angle', b'camera_field', b'cell'):
        assert entity in scene
    state = json.loads(received['/gripper/state'][-1])
    assert f'{state["jaw_width_m"] * 1000:.3f} mm'.encode() in scene
    assert state['jaw_width_m'] > result.measured_widths[-1]          # released: open
    assert state['gripper_angle_rad'] == pytest.approx(ANGLES[-1])
    assert state['part_pose'][:2] == pytest.approx([result.final_pose.x, result.final_pose.y],
                                                   abs=1e-9)
    assert b'gripper/part' in received['/cell/transforms'][-1]
    # The swarm's progress (the run of the lattice test) is a key topic too.
    progress, _ = asyncio.run(_foxglove_messages(PORT, {'/hex/progress'}, 1, 60.0))
    swarm = json.loads(progress['/hex/progress'][-1])
    assert swarm['goal_cells'] == len(GOAL) and f'{len(GOAL)} modules' in swarm['text']


def test_orienter_cell_foxglove_starts_the_stream(tmp_path):
    """``orienter_cell --foxglove PORT`` (last in this module: its cell_view joins the graph)."""
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--nodes', 'cell_view',
         '--scenario', 'none', '--keep-running', '--no-plots', '--foxglove', str(port),
         '--output-dir', str(tmp_path / 'out'), '--domain-id', os.environ['ROS_DOMAIN_ID']],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ),
        cwd=REPO_ROOT)
    try:
        lines = []
        while not any('cell running' in line for line in lines):
            lines.append(proc.stdout.readline())
            assert lines[-1], ''.join(lines)
        # Readiness is /cell/markers, which the module's cell_view publishes too: wait for the
        # new node's server itself.
        deadline = time.monotonic() + 60.0
        while not listening(port):
            assert time.monotonic() < deadline and proc.poll() is None, 'no Foxglove server'
            time.sleep(0.2)
        received, _ = asyncio.run(_foxglove_messages(port, {'/cell/scene'}, 1, 60.0))
        for entity in (b'camera_field', b'belt', b'stations'):
            assert entity in received['/cell/scene'][0]
    finally:
        proc.send_signal(signal.SIGINT)
        out = proc.communicate(timeout=60)[0]
    assert 'stopped 1 node process(es) cleanly' in out, out
