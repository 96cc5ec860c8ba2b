#!/usr/bin/env python3
"""Benchmark of Algorithm A' on curved parts (Rao 1993, Sec. 3.2, Thm 11) beside Algorithm A.

Sections:

* ``by_size``: GP-parts of 4 to 1024 features (discs with k random caps cut off: k segments and
  k arcs of one circle, so Gamma has steps and ramps), the time of the transfer function (hull,
  d, Gamma) and of A' by the box-placement method, the measure-space method and the switch
  between them; beside them Algorithm A (``planning.orient``) on random convex polygons with as
  many vertices (squeeze function, then the plan).
* ``long_plans``: the part of Rao 1993, Fig. 3.11 (Thm 12: one step of width 2 z, the rest a
  ramp, N ~ (pi - 2 z) / z), where N outgrows 2 n log n and ``auto`` switches to the measure
  space (Thm 11: O(min(N n, N + n^2 log n))).

Times are wall-clock medians per call in ms.  Writes ``bench/results/curved_plans.md``.
"""

import argparse
import math
import os
import platform
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.geometry import shapes  # noqa: E402
from orienter_nodes.geometry.gp_shapes import cut_disc, flattened_disc  # noqa: E402
from orienter_nodes.planning.algorithm_a_prime import algorithm_a_prime  # noqa: E402
from orienter_nodes.planning.orient import plan_orientation  # noqa: E402
from orienter_nodes.planning.squeeze import SqueezeFunction  # noqa: E402
from orienter_nodes.planning.step_ramp import squeeze_function  # noqa: E402
from plan_orientation import time_calls  # noqa: E402  (bench/ is the script's directory)

RESULTS = Path(__file__).resolve().parent / 'results' / 'curved_plans.md'
SIZES = (4, 8, 16, 32, 64, 128, 256, 512, 1024)
METHODS = ('box', 'measure', 'auto')


def median_ms(fn, repeats: int) -> float:
    """Median wall time of ``fn()`` in ms over ``repeats`` calls after one warm-up."""
    return time_calls(fn, repeats)[0]


def repeats_for(features: int, base: int) -> int:
    """Fewer calls for the large sizes (the measure space is quadratic)."""
    return max(1, base * 16 // max(16, features))


def by_size(args) -> str:
    """A' (three implementations) on cut discs beside Algorithm A on polygons, by size."""
    rng = np.random.default_rng(args.seed)
    lines = ['### A\' by number of features (discs with k random caps cut off: 2 k features) '
             'beside Algorithm A on random convex polygons', '',
             '| features | pieces of Gamma | ramps | N | transfer function (ms) | box (ms) '
             '| measure space (ms) | auto (ms) | polygon: squeeze function (ms) '
             '| polygon: Algorithm A (ms) | polygon N |',
             '|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for features in args.sizes:
        part = cut_disc(features // 2, rng)
        repeats = repeats_for(features, args.repeats)
        fn, _ = squeeze_function(part)
        build = median_ms(lambda: squeeze_function(part), repeats)
        times, lengths = {}, set()
        for method in METHODS:
            if method == 'measure' and features > args.max_measure:
                times[method] = math.nan
                continue
            calls = repeats if method == 'measure' else max(repeats, 5)
            times[method] = median_ms(lambda m=method: algorithm_a_prime(fn, method=m), calls)
            lengths.add(len(algorithm_a_prime(fn, method=method)))
        polygon = shapes.random_convex_polygon(features, rng)
        squeeze = SqueezeFunction(polygon)
        poly_build = median_ms(lambda: SqueezeFunction(polygon), repeats)
        poly_plan = median_ms(lambda: plan_orientation(squeeze), repeats)
        assert len(lengths) == 1, 'the methods disagree on N'
        lines.append(
            f'| {features} | {len(fn.starts)} | {int(fn.ramp.sum())} | {lengths.pop()} '
            f'| {build:.2f} | {times["box"]:.2f} | {fmt(times["measure"])} '
            f'| {times["auto"]:.2f} | {poly_build:.2f} | {poly_plan:.2f} '
            f'| {plan_orientation(squeeze).length} |')
        print(lines[-1], flush=True)
    return '\n'.join(lines) + '\n'


def long_plans(args) -> str:
    """Fig. 3.11's part with shrinking z: N grows, and the switch pays off."""
    lines = ['### Long plans: Rao 1993, Fig. 3.11 (4 features, one step of width 2 z)', '',
             '| z (deg) | N | (pi - 2 z) / z | box (ms) | measure space (ms) | auto (ms) '
             '| auto switches after |',
             '|---:|---:|---:|---:|---:|---:|---:|']
    for z_deg in args.z:
        z = math.radians(z_deg)
        fn, _ = squeeze_function(flattened_disc(z))
        n = len(fn.starts)
        switch = math.ceil(2 * n * math.log2(n + 1))
        times = {m: median_ms(lambda m=m: algorithm_a_prime(fn, method=m), args.repeats)
                 for m in METHODS}
        length = len(algorithm_a_prime(fn, method='box'))
        lines.append(f'| {z_deg:g} | {length} | {(math.pi - 2 * z) / z:.1f} '
                     f'| {times["box"]:.2f} | {times["measure"]:.2f} | {times["auto"]:.2f} '
                     f'| {switch} iterations |')
        print(lines[-1], flush=True)
    return '\n'.join(lines) + '\n'


def fmt(value: float) -> str:
    """A time in ms, or 'not run' for NaN."""
    return 'not run' if math.isnan(value) else f'{value:.2f}'


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+', default=SIZES,
                        help='numbers of features (default: %(default)s)')
    parser.add_argument('--z', type=float, nargs='+', default=(10, 3, 1, 0.3, 0.1),
                        help='half-widths z (deg) of the long-plan part (default: %(default)s)')
    parser.add_argument('--repeats', type=int, default=20,
                        help='calls per measurement at 16 features or fewer (default: '
                             '%(default)s); larger sizes scale it down')
    parser.add_argument('--max-measure', type=int, default=1024,
                        help='largest size the measure-space method runs at (default: '
                             '%(default)s)')
    parser.add_argument('--seed', type=int, default=13, help='random seed (default: 13)')
    parser.add_argument('--no-write', action='store_true',
                        help=f'print only, do not write {RESULTS.relative_to(RESULTS.parents[2])}')
    args = parser.parse_args(argv)
    header = ['# curved_plans benchmark (bench/curved_plans.py)', '',
              f'numpy {np.__version__}, Python {platform.python_version()}; wall-clock medians '
              f'per call; load average at the start {os.getloadavg()[0]:.1f} on '
              f'{os.cpu_count()} cores (the machine is shared: compare within one run).', '']
    print('\n'.join(header))
    text = '\n'.join(header) + '\n' + '\n'.join([by_size(args), long_plans(args)])
    if not args.no_write:
        RESULTS.write_text(text)
        print(f'wrote {RESULTS}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
