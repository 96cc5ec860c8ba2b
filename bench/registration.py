#!/usr/bin/env python3
"""Benchmark: exact registration-mark placement vs k and n, and the camera pipeline frame time.

Targets (the performance requirements of the registration planner and the camera,
``PLACEMENT_LIMIT_S`` and ``FRAME_RATE_MIN``): exact placement for k <= 8 poses on a polygon of
up to 20 vertices under 100 ms, and render + detect + identify at 640 x 480 at >= 30 frames per
second.  Prints a table and writes it to bench/results/registration.md.

The last section runs the camera node (orienter_nodes.nodes.camera_node) in its own process and
measures it through ROS: the camera/capture round trip from this process, and the rate at which
it publishes camera/image + camera/pose_estimate when its timer asks for more than it can do.
It needs rclpy and the built interfaces (run it with .venv/bin/python; --no-ros skips it).
"""

import argparse
import math
import os
from pathlib import Path
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.geometry.shapes import random_convex_polygon  # noqa: E402
from orienter_nodes.planning.registration import (  # noqa: E402
    place_registration_mark, poses_from_two_axis_grasp)
from orienter_nodes.vision.pose_id import identify_from_image  # noqa: E402
from orienter_nodes.vision.render import CameraModel, RenderSettings, render_part  # noqa: E402

PLACEMENT_LIMIT_S = 0.100
FRAME_RATE_MIN = 30.0


def time_call(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), max(times)


def placement_rows(ks, ns, repeats, seed):
    rng = np.random.default_rng(seed)
    rows = []
    for n in ns:
        part = random_convex_polygon(n, rng, radius=0.03)
        for k in ks:
            poses = np.column_stack([rng.uniform(-0.005, 0.005, (k, 2)),
                                     rng.uniform(0, 2 * math.pi, k)])
            result = place_registration_mark(part, poses)
            med, worst = time_call(lambda: place_registration_mark(part, poses), repeats)
            rows.append((k, n, result.candidates, med, worst))
    return rows


def frame_rows(frames, seed):
    rng = np.random.default_rng(seed)
    cam, st = CameraModel(640, 480), RenderSettings()
    part = random_convex_polygon(12, rng, radius=0.03)
    poses = poses_from_two_axis_grasp(part, 0.3, math.pi / 2)
    mark = place_registration_mark(part, poses).point
    parts = {'render': [], 'detect+identify': [], 'total': []}
    correct = 0
    for _ in range(frames):
        truth = int(rng.integers(len(poses)))
        t0 = time.perf_counter()
        img = render_part(part, poses[truth], mark, camera=cam, settings=st, rng=rng)
        t1 = time.perf_counter()
        _, ident = identify_from_image(img, cam, poses, mark, st.mark_threshold)
        t2 = time.perf_counter()
        correct += ident.index == truth
        parts['render'].append(t1 - t0)
        parts['detect+identify'].append(t2 - t1)
        parts['total'].append(t2 - t0)
    return parts, correct / frames, len(poses)


def ros_camera_rows(frames, seconds, seed):
    """Capture round trips (s) and publish rates (Hz) of the camera node, over DDS at 640x480."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import tempfile
    import rclpy
    from geometry_msgs.msg import Point, Pose2D
    from orienter_interfaces.msg import PartShape, PoseEstimate
    from orienter_interfaces.srv import CapturePose, SetRegistrationMark
    from sensor_msgs.msg import Image
    from orienter_nodes.nodes import qos
    from orienter_nodes.nodes.conversions import part_msg
    from orienter_nodes.orchestrator.ros_client import call_service, service_client
    from orienter_nodes.orchestrator.supervisor import Cell, NodeSpec, wait_until_ready

    root = Path(__file__).resolve().parents[1]
    rng = np.random.default_rng(seed)
    part = np.asarray(random_convex_polygon(12, rng, radius=0.03), np.float32).astype(float)
    poses = poses_from_two_axis_grasp(part, 0.3, math.pi / 2)
    mark = place_registration_mark(part, poses).point
    domain = int(os.environ['ROS_DOMAIN_ID'])
    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[], domain_id=domain)
    node = rclpy.create_node('bench_registration')
    shape_pub = node.create_publisher(PartShape, '/gripper/part_shape', qos.PART_SHAPE)
    pose_pub = node.create_publisher(Pose2D, '/gripper/part_pose', 10)
    results = {}
    try:
        for label, rate in (('capture', 0.0), ('publish', 1000.0)):
            spec = NodeSpec('camera', 'orienter_nodes.nodes.camera_node', 'config/camera.yaml',
                            ros_args=('-p', f'rate:={rate}'),
                            ready_services=('/camera/set_mark', '/camera/capture'))
            with Cell(root, domain, Path(tempfile.mkdtemp(prefix='bench_camera_'))) as cell:
                cell.start(spec)
                wait_until_ready(node, cell, [spec], 30.0, progress=lambda m: None)
                shape_pub.publish(part_msg('bench', part))
                set_mark = service_client(node, SetRegistrationMark, '/camera/set_mark')
                capture = service_client(node, CapturePose, '/camera/capture')
                call_service(node, set_mark, SetRegistrationMark.Request(
                    mark=Point(x=mark[0], y=mark[1]),
                    poses=[Pose2D(x=x, y=y, theta=t) for x, y, t in poses]))
                truth = poses[0]
                pose_pub.publish(Pose2D(x=truth[0], y=truth[1], theta=truth[2]))
                while not call_service(node, capture, CapturePose.Request()).success:
                    time.sleep(0.01)
                if label == 'capture':
                    times, right = [], 0
                    for _ in range(frames):
                        t0 = time.perf_counter()
                        response = call_service(node, capture, CapturePose.Request())
                        times.append(time.perf_counter() - t0)
                        right += response.success and response.estimate.pose_index == 0
                    results['capture'] = (np.array(times), right / frames)
                else:
                    counts = {'camera/image': 0, 'camera/pose_estimate': 0}

                    def counter(topic):
                        return lambda msg: counts.__setitem__(topic, counts[topic] + 1)
                    subs = [node.create_subscription(Image, '/camera/image',
                                                     counter('camera/image'), 10),
                            node.create_subscription(PoseEstimate, '/camera/pose_estimate',
                                                     counter('camera/pose_estimate'), 10)]
                    end = time.monotonic() + 1.0
                    while time.monotonic() < end:          # warm up
                        rclpy.spin_once(node, timeout_sec=0.01)
                    counts.update(dict.fromkeys(counts, 0))
                    t0 = time.monotonic()
                    while time.monotonic() < t0 + seconds:
                        rclpy.spin_once(node, timeout_sec=0.01)
                    span = time.monotonic() - t0
                    results['publish'] = {k: v / span for k, v in counts.items()}
                    for sub in subs:
                        node.destroy_subscription(sub)
                node.destroy_client(set_mark)
                node.destroy_client(capture)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return results, len(poses)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--ks', type=int, nargs='+', default=[2, 3, 4, 6, 8, 10, 12],
                    help='numbers of poses k (default: %(default)s)')
    ap.add_argument('--ns', type=int, nargs='+', default=[4, 8, 12, 20],
                    help='polygon vertex counts n (default: %(default)s)')
    ap.add_argument('--repeats', type=int, default=5, help='timed runs per cell (median)')
    ap.add_argument('--frames', type=int, default=300, help='camera frames to time')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--ros-frames', type=int, default=300,
                    help='camera/capture calls to time through ROS (default: %(default)s)')
    ap.add_argument('--ros-seconds', type=float, default=5.0,
                    help='seconds to count published frames (default: %(default)s)')
    ap.add_argument('--no-ros', action='store_true',
                    help='skip the camera node section (no rclpy needed)')
    ap.add_argument('--out', type=Path,
                    default=Path(__file__).resolve().parent / 'results' / 'registration.md')
    args = ap.parse_args(argv)

    lines = ['# Registration-mark placement and camera pipeline', '',
             f'numpy {np.__version__}; median of {args.repeats} runs; seed {args.seed}.', '',
             '## Exact placement (Rao 1993, Sec. 3.6): time vs k poses and n vertices', '',
             '| k | n | N = k(k-1)/2 | candidates | median ms | max ms | ratio to limit |',
             '|---|---|---|---|---|---|---|']
    ok_placement = True
    for k, n, cand, med, worst in placement_rows(args.ks, args.ns, args.repeats, args.seed):
        lines.append(f'| {k} | {n} | {k * (k - 1) // 2} | {cand} | {med * 1e3:.2f} | '
                     f'{worst * 1e3:.2f} | {med / PLACEMENT_LIMIT_S:.3f} |')
        if k <= 8 and n <= 20 and med >= PLACEMENT_LIMIT_S:
            ok_placement = False
    parts, rate, k = frame_rows(args.frames, args.seed)
    lines += ['', f'## Camera pipeline at 640x480 ({args.frames} frames, k = {k} two-axis poses, '
              'default noise and blur)', '',
              '| stage | median ms | p95 ms | frames/s (median) |', '|---|---|---|---|']
    for name, ts in parts.items():
        ts = np.array(ts)
        lines.append(f'| {name} | {np.median(ts) * 1e3:.2f} | '
                     f'{np.percentile(ts, 95) * 1e3:.2f} | {1 / np.median(ts):.0f} |')
    fps = 1.0 / float(np.median(parts['total']))
    lines += ['', f'Identification correct in {rate * 100:.1f}% of frames.', '',
              f'Acceptance: placement k <= 8, n <= 20 under {PLACEMENT_LIMIT_S * 1e3:.0f} ms: '
              f'{"PASS" if ok_placement else "FAIL"}; camera >= {FRAME_RATE_MIN:.0f} fps: '
              f'{"PASS" if fps >= FRAME_RATE_MIN else "FAIL"} ({fps:.0f} fps).']
    ok_ros = True
    if not args.no_ros:
        ros, k = ros_camera_rows(args.ros_frames, args.ros_seconds, args.seed)
        times, right = ros['capture']
        capture_fps = 1.0 / float(np.median(times))
        rates = ros['publish']
        publish_fps = min(rates.values())
        ok_ros = capture_fps >= FRAME_RATE_MIN and publish_fps >= FRAME_RATE_MIN
        lines += ['', f'## Camera node through ROS at 640x480 (k = {k} poses, config/camera.yaml '
                  'noise and blur, separate process, Fast DDS on localhost)', '',
                  '| measurement | median ms | p95 ms | frames/s | ratio to 30 fps |',
                  '|---|---|---|---|---|',
                  f'| camera/capture round trip ({args.ros_frames} calls, rate 0) | '
                  f'{np.median(times) * 1e3:.2f} | {np.percentile(times, 95) * 1e3:.2f} | '
                  f'{capture_fps:.0f} | {capture_fps / FRAME_RATE_MIN:.2f} |']
        for topic, hz in rates.items():
            lines.append(f'| {topic} published (timer asks 1000 Hz, {args.ros_seconds:g} s) | '
                         f'{1e3 / hz:.2f} | - | {hz:.0f} | {hz / FRAME_RATE_MIN:.2f} |')
        lines += ['', f'Captures naming the right pose: {right * 100:.1f}%.', '',
                  f'Acceptance: camera node >= {FRAME_RATE_MIN:.0f} fps through ROS: '
                  f'{"PASS" if ok_ros else "FAIL"} (capture {capture_fps:.0f} fps, publish '
                  f'{publish_fps:.0f} fps).']
    text = '\n'.join(lines) + '\n'
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    return 0 if ok_placement and fps >= FRAME_RATE_MIN and ok_ros else 1


if __name__ == '__main__':
    sys.exit(main())
