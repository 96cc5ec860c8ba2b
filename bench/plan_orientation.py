#!/usr/bin/env python3
"""Benchmark of sensorless orienting plans (Goldberg 1993; Rao 1993, Sec. 3.1.1).

Sections (each a function returning a Markdown section; add more, e.g. the DDS service latency,
by appending to ``SECTIONS``):

* ``hull_sizes``: in-process reference plan on random convex n-gons, n = 4, 8, ..., 1024
  (whole pipeline: hull, d, Gamma, symmetry, Algorithm A, plan recovery), the Python reference
  beside ``plan_outline`` (the service's path: the compiled kernel up to
  ``KERNEL_MAX_POINTS`` points, the reference beyond);
* ``point_clouds``: the same on 10^3, 10^4, 10^5 uniform random points in a square;
* ``service_latency``: round trip of ``/plan_orientation`` through DDS (planner node in its own
  process) beside the trivial ``/planner/ping`` (std_srvs/Trigger) in the same run
  (``bench/dds_latency.py``), then the message floor: the same 32-point requests answered by a
  no-op handler in the same node (``bench/message_floor_server.py``).

Targets (the planner's performance requirements, ``TARGETS_MS``): a 64-vertex hull in under
1 ms, a 10^5-point input in under 100 ms (medians), the service's p50 for a 32-vertex part
within 1.5x the trivial service's, and within 1.15x the *message floor*'s (the same request
answered without planning, same run: the planner's own share). The exit status is 1 when a
target is missed (``--no-check`` to report only).
Writes the tables to ``bench/results/plan_orientation.md``.
"""

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.geometry import shapes  # noqa: E402
from orienter_nodes.geometry.hull import convex_hull  # noqa: E402
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL, FLOAT32_RTOL  # noqa: E402
from orienter_nodes.planning.fast_plan import plan_outline, reference_plan  # noqa: E402

RESULTS = Path(__file__).resolve().parent / 'results' / 'plan_orientation.md'
SERVICE_TOLERANCES = {'symmetry_tol': 1e-5, 'length_tol': DEFAULT_LENGTH_TOL,
                      'coordinate_rtol': FLOAT32_RTOL}
"""What /plan_orientation passes (config/planner.yaml): both pipelines are timed with it."""
TARGETS_MS = {('hull_sizes', 64): 1.0, ('point_clouds', 100_000): 100.0,
              ('service_p50_ratio_new_part', 32): 1.5, ('service_p50_ratio_same_part', 32): 1.5,
              ('service_p50_floor_ratio_new_part', 32): 1.15}


def time_calls(fn, repeats: int) -> tuple[float, float]:
    """(median, p95) wall time of ``fn()`` in ms over ``repeats`` calls after one warm-up."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    times.sort()
    return statistics.median(times), times[min(len(times) - 1, int(0.95 * len(times)))]


def table(title: str, rows: list[dict], size_label: str) -> str:
    """Markdown table: size, reference median and p95, ratio of the median to the previous
    size's, the compiled path's median and its speed-up, hull size, plan length."""
    lines = [f'### {title}', '',
             f'| {size_label} | reference median (ms) | reference p95 (ms) | ratio to previous '
             '| compiled median (ms) | speed-up | hull | plan length |',
             '|---:|---:|---:|---:|---:|---:|---:|---:|']
    previous = None
    for row in rows:
        ratio = '' if previous is None else f"{row['median'] / previous:.2f}"
        lines.append(f"| {row['size']} | {row['median']:.3f} | {row['p95']:.3f} | {ratio} | "
                     f"{row['compiled']:.4f} | {row['median'] / row['compiled']:.2g}x | "
                     f"{row['hull']} | {row['length']} |")
        previous = row['median']
    return '\n'.join(lines) + '\n'


def compiled_time(points, repeats: int) -> float:
    """Median ms of ``plan_outline`` (the service's path) on ``points`` given as coordinate lists:
    the compiled kernel up to ``KERNEL_MAX_POINTS`` points, beyond it the reference plus the
    conversion of the lists to an array (which the service does for any outline)."""
    xs, ys = np.asarray(points)[:, 0].tolist(), np.asarray(points)[:, 1].tolist()
    return time_calls(lambda: plan_outline(xs, ys, **SERVICE_TOLERANCES), repeats)[0]


def reference(points):
    """The reference pipeline's plan (hull, d, Gamma, symmetry, Algorithm A, plan recovery)."""
    return reference_plan(points, **SERVICE_TOLERANCES)[0]


def hull_sizes(args) -> tuple[str, dict]:
    """Plan time against hull size (random convex polygons, several shapes per size)."""
    rng = np.random.default_rng(args.seed)
    rows, medians = [], {}
    for n in args.sizes:
        polys = [shapes.random_convex_polygon(n, rng) for _ in range(args.shapes)]
        samples = [time_calls(lambda p=p: reference(p), args.repeats) for p in polys]
        median = statistics.median(s[0] for s in samples)
        p95 = statistics.median(s[1] for s in samples)
        compiled = statistics.median(compiled_time(p, args.repeats) for p in polys)
        lengths = sorted({reference(p).length for p in polys})
        rows.append({'size': n, 'median': median, 'p95': p95, 'compiled': compiled, 'hull': n,
                     'length': '-'.join(map(str, (lengths[0], lengths[-1])))
                     if len(lengths) > 1 else lengths[0]})
        medians[('hull_sizes', n)] = median
    text = table(f'In-process plan time by hull size ({args.shapes} random convex polygons per '
                 f'size, {args.repeats} calls each)', rows, 'hull vertices')
    return text, medians


def point_clouds(args) -> tuple[str, dict]:
    """Plan time against the number of input points (uniform in the unit square)."""
    rng = np.random.default_rng(args.seed + 1)
    rows, medians = [], {}
    for m in args.points:
        cloud = rng.random((m, 2)) * 0.04
        median, p95 = time_calls(lambda: reference(cloud), args.repeats)
        rows.append({'size': m, 'median': median, 'p95': p95,
                     'compiled': compiled_time(cloud, args.repeats),
                     'hull': len(convex_hull(cloud)),
                     'length': reference(cloud).length})
        medians[('point_clouds', m)] = median
    text = table(f'In-process plan time by input size (uniform random points, {args.repeats} '
                 'calls each)', rows, 'input points')
    return text, medians


def service_latency(args) -> tuple[str, dict]:
    """DDS round trip of the plan service against a trivial service, same node, same run; then
    the message floor: the same request answered by a handler that does nothing."""
    if args.no_dds:
        return '', {}
    import dds_latency
    sizes = (8, 32, 128)
    rows = dds_latency.measure(sizes=sizes, calls=args.dds_calls, progress=None)
    floor = dds_latency.measure_message_floor(32, calls=args.dds_calls, progress=None)
    ratio_of = {label: ratio for label, _, _, ratio in rows}
    ratios = {(f"service_p50_ratio_{kind.replace(' ', '_')}", n):
              ratio_of[dds_latency.plan_label(n, kind)]
              for n in sizes for kind in ('new part', 'same part')}
    (_, base, _, _), (_, null, _, null_ratio), (_, real, _, real_ratio) = floor
    floor_ratio = real / null
    text = ('### Service round trip through DDS (planner node in its own process)\n\n'
            'New part: every call plans a different random part (the planner computes every '
            'plan). Same part: one part asked for again, answered from the plan cache '
            '(parameter plan_cache_size). Every round calls each case once, in a shuffled '
            'order.\n\n' + dds_latency.table(rows) + '\n\n'
            '### Message floor (bench/message_floor_server.py: the planner node plus a no-op '
            'service)\n\n'
            'The same PlanOrientation request answered by a handler that never reads it: what '
            'rclpy spends converting a 32-point geometry_msgs/Polygon (one Python Point32 per '
            'vertex) and the response, before any planning. The floor ratio is each p50 over '
            'the no-op handler\'s.\n\n' + floor_table(floor)
            + f'\n\nMessage conversion: {null_ratio - 1:.2f}x of the trivial round trip '
            f'({null - base:.3f} ms); the planner\'s share: {real_ratio - null_ratio:.2f}x '
            f'({real - null:.3f} ms), {floor_ratio:.3f}x the floor.\n')
    ratios[('message_floor_ratio', 32)] = null_ratio
    ratios[('service_p50_floor_ratio_new_part', 32)] = floor_ratio
    return text, ratios


def floor_table(rows) -> str:
    """``dds_latency.table`` with the p50 ratio to the message floor (the second row) beside the
    ratio to the trivial service."""
    floor = rows[1][1]
    lines = ['| service | p50 (ms) | p99 (ms) | p50 ratio to trivial | p50 ratio to floor |',
             '|---|---:|---:|---:|---:|']
    lines += [f'| {label} | {p50:.3f} | {p99:.3f} | {ratio:.2f} | {p50 / floor:.3f} |'
              for label, p50, p99, ratio in rows]
    return '\n'.join(lines)


SECTIONS = [hull_sizes, point_clouds, service_latency]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+',
                        default=[4 * 2**k for k in range(9)], help='hull sizes (4 ... 1024)')
    parser.add_argument('--points', type=int, nargs='+', default=[1000, 10_000, 100_000],
                        help='input point counts')
    parser.add_argument('--repeats', type=int, default=50, help='timed calls per case')
    parser.add_argument('--shapes', type=int, default=5, help='random polygons per hull size')
    parser.add_argument('--seed', type=int, default=2, help='random seed')
    parser.add_argument('--output', type=Path, default=RESULTS, help='Markdown output file')
    parser.add_argument('--no-check', action='store_true', help='do not fail on missed targets')
    parser.add_argument('--no-dds', action='store_true', help='skip the DDS service section')
    parser.add_argument('--dds-calls', type=int, default=300,
                        help='timed round trips per service in the DDS section')
    args = parser.parse_args(argv)

    parts, medians = ['# plan_orientation benchmark', '',
                      f'numpy {np.__version__}, Python {sys.version.split()[0]}; '
                      'times are wall-clock per call; load average at the start '
                      f'{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (other jobs share '
                      'the machine: ratios measured in one run are what to compare).', ''], {}
    for section in SECTIONS:
        text, numbers = section(args)
        print(text)
        parts.append(text)
        medians.update(numbers)
    verdicts = []
    for key, limit in TARGETS_MS.items():
        if key in medians:
            ok = medians[key] < limit
            unit = 'x' if 'ratio' in key[0] else ' ms'
            verdicts.append((ok, f'{key[0]} {key[1]}: {medians[key]:.3f}{unit}, target < '
                                 f'{limit:g}{unit}: {"PASS" if ok else "FAIL"}'))
    parts.append('### Targets\n\n' + '\n'.join(f'* {v}' for _, v in verdicts) + '\n')
    for _, v in verdicts:
        print(v)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text('\n'.join(parts))
    print(f'wrote {args.output}')
    return 0 if args.no_check or all(ok for ok, _ in verdicts) else 1


if __name__ == '__main__':
    sys.exit(main())
