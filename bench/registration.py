#!/usr/bin/env python3
"""Benchmark: exact registration-mark placement vs k and n, and the camera pipeline frame time.

Issue 5 acceptance: exact placement for k <= 8 poses on a polygon of up to 20 vertices under
100 ms, and render + detect + identify at 640 x 480 at >= 30 frames per second.  Prints a table
and writes it to bench/results/registration.md.
"""

import argparse
import math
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
    ap.add_argument('--out', type=Path,
                    default=Path(__file__).resolve().parent / 'results' / 'registration.md')
    args = ap.parse_args(argv)

    lines = ['# Registration-mark placement and camera pipeline', '',
             f'numpy {np.__version__}; median of {args.repeats} runs; seed {args.seed}.', '',
             '## Exact placement (rao.md 3.7): time vs k poses and n vertices', '',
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
    text = '\n'.join(lines) + '\n'
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    return 0 if ok_placement and fps >= FRAME_RATE_MIN else 1


if __name__ == '__main__':
    sys.exit(main())
