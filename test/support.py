"""Test data shared by several test modules (importable: pytest puts test/ on sys.path)."""

import importlib.util
import math
import pathlib
import sys

import numpy as np
import yaml

from orienter_nodes.swarm.admissibility import C10, C11, definition3_violation
from orienter_nodes.swarm.lattice import N, NE, S, SE, neighbour

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]


def planner_cell_file(tmp_path, ros_args=()):
    """A cell configuration (written under ``tmp_path``) with the planner alone and scenario
    orientation: the smallest real cell ``orienter_cell`` can run."""
    cfg = yaml.safe_load((REPO_ROOT / 'config' / 'cell.yaml').read_text())
    planner = next(n for n in cfg['nodes'] if n['name'] == 'planner')
    planner['ready_services'] = ['/plan_orientation']
    planner['ros_args'] = list(ros_args)
    cfg['nodes'] = [planner]
    cfg['scenarios'] = ['orientation']
    cfg['cell']['ready_timeout'] = 20.0
    path = tmp_path / 'cell.yaml'
    path.write_text(yaml.safe_dump(cfg))
    return path


BENCH_DIR = REPO_ROOT / 'bench'


def bench_module(name: str):
    """The module ``bench/<name>.py``, loaded by its path: the benchmarks' helpers are scripts
    beside them, not part of the package, and a test that drives the same load uses them."""
    spec = importlib.util.spec_from_file_location(f'bench_{name}', BENCH_DIR / f'{name}.py')
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module          # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


def star_polygon(rng, n, r_min=0.3):
    """Random simple star-shaped (usually non-convex) polygon around the origin, radius <= 1."""
    t = (np.arange(n) + rng.uniform(0.05, 0.95, n)) * 2 * math.pi / n
    r = rng.uniform(r_min, 1.0, n)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def inscribed_polygons(rng, count, vertices, radius):
    """``count`` convex polygons of ``vertices`` random points on a circle of ``radius``: parts
    of one size whose widths crowd together (long recognition plans)."""
    angles = np.sort(rng.uniform(0, 2 * math.pi, (count, vertices)), axis=1)
    return [radius * np.stack([np.cos(t), np.sin(t)], axis=1) for t in angles]


def random_poses(rng, k):
    """k random rigid poses (x, y, theta): positions ~ N(0, 1), angles uniform."""
    return np.column_stack([rng.normal(0, 1.0, (k, 2)), rng.uniform(0, 2 * math.pi, k)])


def fig_2_7_parts(d1, d2):
    """Rao 1993, Fig. 2.7: equilateral triangle of altitude d1, a house of widths d1 / d2, a
    square of side d2."""
    side = 2 * d1 / math.sqrt(3)
    return {
        'triangle': [(0, 0), (side, 0), (side / 2, d1)],
        'house': [(0, 0), (d2, 0), (d2, 0.7 * d1), (d2 / 2, d1), (0, 0.7 * d1)],
        'square': [(0, 0), (d2, 0), (d2, d2), (0, d2)],
    }


def triangle_and_hexagon(x):
    """Rao 1993, Fig. 2.3: triangle ABC, hexagon BDECGF with |DE| = x|BC|, |FG| = (1 - x)|BC|
    (true twins, Thm 4)."""
    a, b, c = np.array([0.35, 1.1]), np.array([0.0, 0.0]), np.array([1.4, 0.0])
    d, e = a + x * (b - a), a + x * (c - a)
    h = b + c - a
    f, g = h + (1 - x) * (b - h), h + (1 - x) * (c - h)
    return np.array([a, b, c]), np.array([b, d, e, c, g, f])


def zoom_grid_search(envelope, poly, feasible, grid, zoom_rounds):
    """Best value of ``envelope`` over a dense grid on ``poly``'s bounding box restricted to
    ``feasible(points)``, then ``zoom_rounds`` finer grids around the best point so far.

    Returns (value, point), point None when no grid point is feasible.  An oracle for exact
    maximisers: independent of how they find their candidates.
    """
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    best_val, best_pt = -math.inf, None
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    for _ in range(zoom_rounds + 1):
        xs = np.linspace(centre[0] - half[0], centre[0] + half[0], grid)
        ys = np.linspace(centre[1] - half[1], centre[1] + half[1], grid)
        pts = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        pts = pts[feasible(pts)]
        if len(pts):
            vals = envelope(pts)
            k = int(np.argmax(vals))
            if vals[k] > best_val:
                best_val, best_pt = float(vals[k]), pts[k]
        if best_pt is None:
            return best_val, None
        centre, half = best_pt, half * 4.0 / grid
    return best_val, best_pt


def spin_for(node, seconds):
    """Let ``node`` receive messages for ``seconds`` s."""
    import time

    import rclpy
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.01)


class PartPoseReader:
    """The gripper's ground truth ``/gripper/part_pose`` (``geometry_msgs/Pose2D``), as a
    subscriber in another process sees it."""

    def __init__(self, node, topic='/gripper/part_pose'):
        from geometry_msgs.msg import Pose2D
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        self.node = node
        self.seen = []
        self.sub = node.create_subscription(
            Pose2D, topic, self.seen.append,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))

    def current(self, timeout=5.0):
        """The newest pose of those arriving within 0.1 s of the first one after this call (the
        gripper publishes at publish_rate), or None if none arrives within ``timeout`` s."""
        import time

        import rclpy
        self.seen.clear()
        deadline = time.monotonic() + timeout
        while not self.seen and time.monotonic() < deadline:
            rclpy.spin_once(self.node, timeout_sec=0.02)
        spin_for(self.node, 0.1)
        return self.seen[-1] if self.seen else None

    def close(self):
        self.node.destroy_subscription(self.sub)


def admissible_random_goals(rng, count, sizes=(6, 24)):
    """``count`` random goals (``swarm.goals.random_goal``) that pass the admissibility check."""
    from orienter_nodes.swarm.admissibility import check_admissible
    from orienter_nodes.swarm.goals import random_goal
    found = 0
    while found < count:
        goal = random_goal(rng.randint(*sizes), rng)
        if check_admissible(goal).admissible:
            found += 1
            yield goal


def brute_force_admissible(goal, n):
    """Walter-Welch-Amato Def. 4 by search: is there a simple N/S/NE/SE path c10, c11, ... to the
    last column that Definition 3 admits (canonical frame)?"""
    m = max(x for x, _ in goal)
    stack = [[C10, C11]]
    while stack:
        path = stack.pop()
        if path[-1][0] == m:
            if definition3_violation(path, goal, n) is None:
                return True
            continue
        for k in (N, S, NE, SE):
            nxt = neighbour(path[-1], k)
            if nxt in goal and nxt not in path:
                stack.append(path + [nxt])
    return False


# --------------------------------------------------------------------------- recognition cells
# Node specs and goals of the recognition tests over DDS.  Message types are imported when
# called, so the core's tests import this module without rclpy.

def namespaced(names, ns: str) -> tuple[str, ...]:
    """``names`` moved into namespace ``ns`` ('' leaves them)."""
    return tuple(ns + n for n in names)


def recognizer_spec(*ros_args, ns: str = '', name: str = 'recognizer'):
    """The ``recognizer`` node on config/recognizer.yaml, in namespace ``ns``."""
    from orienter_nodes.orchestrator.supervisor import NodeSpec
    return NodeSpec(name, 'orienter_nodes.nodes.recognizer_node', 'config/recognizer.yaml',
                    ros_args=tuple(ros_args) + (('-r', f'__ns:={ns}') if ns else ()),
                    ready_actions=namespaced(('/recognize_part',), ns))


def gripper_spec(*ros_args, ns: str = '', name: str = 'gripper', real_time: bool = False):
    """The simulated ``gripper`` node on config/gripper.yaml (as fast as possible unless
    ``real_time``), in namespace ``ns``."""
    from orienter_nodes.orchestrator.supervisor import NodeSpec
    pace = ('-p', f'real_time:={str(real_time).lower()}')
    return NodeSpec(name, 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                    ros_args=pace + tuple(ros_args) + (('-r', f'__ns:={ns}') if ns else ()),
                    ready_services=namespaced(('/gripper/place_part',), ns),
                    ready_actions=namespaced(('/gripper/execute_plan',), ns),
                    ready_topics=namespaced(('/jaw_width',), ns))


def recognize_goal(parts, **fields):
    """A ``RecognizePart`` goal for (name, outline) pairs, outlines in metres."""
    from orienter_interfaces.action import RecognizePart
    from orienter_nodes.nodes.conversions import part_msg
    return RecognizePart.Goal(parts=[part_msg(n, o) for n, o in parts], **fields)


def place_part(ros_node, name, outline, pose, ns: str = '') -> None:
    """Put the part ``outline`` at ``pose`` (x, y, theta) in the gripper through
    ``/gripper/place_part``; fails the test when it is refused."""
    from geometry_msgs.msg import Pose2D
    from orienter_interfaces.srv import PlacePart
    from orienter_nodes.nodes.conversions import part_msg
    from orienter_nodes.orchestrator.ros_client import call_service, service_client
    client = service_client(ros_node, PlacePart, f'{ns}/gripper/place_part')
    x, y, theta = (float(v) for v in pose)
    try:
        response = call_service(ros_node, client, PlacePart.Request(
            part=part_msg(name, outline), pose=Pose2D(x=x, y=y, theta=theta)), timeout=10.0)
    finally:
        ros_node.destroy_client(client)
    assert response.success, response.message


def wait_for_exit(proc, seconds: float) -> tuple[int | None, float]:
    """Wait at most ``seconds`` for the ``ManagedProcess`` ``proc`` to exit: (its exit code or
    None, seconds waited)."""
    import time
    start = time.monotonic()
    while proc.returncode() is None and time.monotonic() - start < seconds:
        time.sleep(0.05)
    return proc.returncode(), time.monotonic() - start


def ready_for_goals(ros_node, client, timeout: float = 20.0) -> None:
    """Wait until the action server of ``client`` is visible and has answered a round trip
    (``ros_client.confirm_round_trip``): a goal sent to a server that has only just appeared may
    otherwise have its answer dropped by Fast DDS."""
    from orienter_nodes.orchestrator.ros_client import confirm_servers
    from orienter_nodes.orchestrator.server_watch import ServerWatch
    assert client.wait_for_server(timeout_sec=timeout), \
        f"action server '{client._action_name}' is not available"
    assert confirm_servers(ros_node, ServerWatch.for_action(ros_node, client,
                                                            client._action_name), timeout), \
        f"action server '{client._action_name}' did not answer a round trip"


def run_cli(*args, timeout=90, stdin=None, env=None):
    """``orienter ARGS`` in its own process on this test run's domain; the CompletedProcess."""
    import os
    import subprocess
    import sys
    return subprocess.run([sys.executable, '-m', 'orienter_nodes.cli.main', *args],
                          capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})}, input=stdin)


def read_mcap(bag_dir):
    """({topic: [message, ...]}, {topic: count in the summary}) of a bag's one ``.mcap`` file,
    read with the ``mcap`` library and decoded by ``mcap-ros2-support`` from the definitions
    embedded in the file (no code shared with the writer, rosbags, or with rclpy)."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    (path,) = pathlib.Path(bag_dir).glob('*.mcap')
    decoded = {}
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        counts = {summary.channels[c].topic: n
                  for c, n in summary.statistics.channel_message_counts.items()}
        for _, channel, _, msg in reader.iter_decoded_messages():
            decoded.setdefault(channel.topic, []).append(msg)
    return decoded, counts
