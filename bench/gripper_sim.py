#!/usr/bin/env python3
"""Benchmark of the simulated instrumented gripper (issue 3, Deliver 5).

Sections:

* ``speed``: simulated seconds per wall second (real-time factor), headless and as fast as
  possible, for one squeeze and for a whole ``plan_orientation`` plan (squeezes and releases),
  per default part; the size column is the part's hull size;
* ``fidelity``: per default part, squeezes from random initial orientations at least 2 degrees
  from every unstable equilibrium: the rate that end within 1 degree of Gamma(phi0) (rao.md 1.3)
  and the jaw-width error against d(Gamma(phi0)) (rao.md 1.2).

Target (issue 3 acceptance): a squeeze runs at least 100x faster than real time (median over
the parts).  Exit status 1 when it is missed (``--no-check`` to report only).  Writes the tables
to ``bench/results/gripper_sim.md``.
"""

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.geometry.angles import wrap_signed  # noqa: E402
from orienter_nodes.geometry.shapes import default_part_set  # noqa: E402
from orienter_nodes.planning.orient import plan_orientation  # noqa: E402
from orienter_nodes.planning.squeeze import SqueezeFunction  # noqa: E402
from orienter_nodes.sim import GripperSim  # noqa: E402

RESULTS = Path(__file__).resolve().parent / 'results' / 'gripper_sim.md'
TARGET_REAL_TIME_FACTOR = 100.0
UNSTABLE_MARGIN = math.radians(2.0)
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005


def random_start(rng: np.random.Generator, squeeze: SqueezeFunction) -> float:
    """A relative orientation at least UNSTABLE_MARGIN from every unstable equilibrium."""
    while True:
        phi0 = float(rng.uniform(0.0, 2.0 * math.pi))
        if np.abs(wrap_signed(squeeze.unstable_orientations - phi0)).min() >= UNSTABLE_MARGIN:
            return phi0


def speed(parts: dict, repeats: int, seed: int) -> tuple[str, float]:
    """Real-time factors of one squeeze and of a whole plan, per part."""
    rng = np.random.default_rng(seed)
    lines = ['### Speed (headless, as fast as possible)', '',
             '| part | hull | squeeze: sim s | wall ms | real-time factor '
             '| plan length | plan: sim s | wall ms | real-time factor |',
             '|---|---:|---:|---:|---:|---:|---:|---:|---:|']
    squeeze_factors = []
    for name, outline in parts.items():
        plan = plan_orientation(outline)
        hull = len(SqueezeFunction.from_outline(outline).hull)
        sim = GripperSim()
        sq_sim = sq_wall = pl_sim = pl_wall = 0.0
        for _ in range(repeats):
            sim.place_part(outline, (0.0, 0.0, rng.uniform(0, 2 * math.pi)))
            t0 = time.perf_counter()
            result = sim.squeeze(float(rng.uniform(0, 2 * math.pi)))
            sq_wall += time.perf_counter() - t0
            sq_sim += result.sim_time
            sim.place_part(outline, (0.0, 0.0, rng.uniform(0, 2 * math.pi)))
            t0 = time.perf_counter()
            execution = sim.execute_plan(plan.gripper_angles)
            pl_wall += time.perf_counter() - t0
            pl_sim += execution.sim_time
        squeeze_factors.append(sq_sim / sq_wall)
        lines.append(f'| {name} | {hull} | {sq_sim / repeats:.3f} | '
                     f'{sq_wall / repeats * 1e3:.1f} | {sq_sim / sq_wall:.0f} | {plan.length} | '
                     f'{pl_sim / repeats:.3f} | {pl_wall / repeats * 1e3:.1f} | '
                     f'{pl_sim / pl_wall:.0f} |')
    median = statistics.median(squeeze_factors)
    lines += ['', f'Median real-time factor of one squeeze: **{median:.0f}x** '
              f'(target >= {TARGET_REAL_TIME_FACTOR:.0f}x); time step '
              f'{GripperSim().config.time_step * 1e3:.1f} ms.', '']
    return '\n'.join(lines), median


def fidelity(parts: dict, trials: int, seed: int) -> str:
    """Agreement with Gamma and width error against d, per part."""
    rng = np.random.default_rng(seed)
    lines = ['### Fidelity against the analytic model', '',
             f'{trials} squeezes per part from random orientations >= 2 deg from every unstable '
             'equilibrium, random gripper angle, part offset up to 3 mm.', '',
             '| part | trials | end within 1 deg of Gamma | width within 0.5% of d '
             '| median width error | max width error | max angle error (deg) |',
             '|---|---:|---:|---:|---:|---:|---:|']
    for name, outline in parts.items():
        squeeze = SqueezeFunction.from_outline(outline)
        sim = GripperSim()
        angle_errors, width_errors = [], []
        for _ in range(trials):
            phi0 = random_start(rng, squeeze)
            beta = float(rng.uniform(0.0, 2.0 * math.pi))
            offset = rng.uniform(-0.003, 0.003, 2)
            sim.place_part(outline, (offset[0], offset[1], beta + phi0))
            result = sim.squeeze(beta)
            sim.release()
            expected = float(squeeze(phi0))
            d = float(squeeze.diameter(expected))
            angle_errors.append(abs(float(wrap_signed(result.relative_orientation - expected))))
            width_errors.append(abs(result.width - d) / d)
        a, w = np.asarray(angle_errors), np.asarray(width_errors)
        lines.append(f'| {name} | {trials} | {np.mean(a <= ANGLE_TOL):.1%} | '
                     f'{np.mean(w <= WIDTH_RTOL):.1%} | {np.median(w):.1e} | {w.max():.1e} | '
                     f'{math.degrees(a.max()):.3f} |')
    return '\n'.join(lines) + '\n'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--repeats', type=int, default=5,
                        help='squeezes and plans per part for the speed table (default 5)')
    parser.add_argument('--trials', type=int, default=50,
                        help='squeezes per part for the fidelity table (default 50)')
    parser.add_argument('--seed', type=int, default=3, help='random seed (default 3)')
    parser.add_argument('--no-check', action='store_true',
                        help='report only; do not fail when the speed target is missed')
    parser.add_argument('--output', type=Path, default=RESULTS,
                        help=f'Markdown file to write (default {RESULTS})')
    args = parser.parse_args()
    if args.repeats < 1 or args.trials < 1:
        parser.error('--repeats and --trials must be at least 1')
    parts = default_part_set()
    speed_md, factor = speed(parts, args.repeats, args.seed)
    report = '\n'.join(['# Simulated gripper benchmark (bench/gripper_sim.py)', '',
                        speed_md, fidelity(parts, args.trials, args.seed)])
    print(report)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(report)
    if not args.no_check and factor < TARGET_REAL_TIME_FACTOR:
        print(f'FAIL: real-time factor {factor:.0f}x < {TARGET_REAL_TIME_FACTOR:.0f}x',
              file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
