#!/usr/bin/env python3
"""Benchmark of the simulated instrumented gripper.

Sections:

* ``speed``: simulated seconds per wall second (real-time factor), headless and as fast as
  possible, for one squeeze, for one modified squeeze (Rao's modified grasp, Rao 1993, App. A.1:
  three squeezes at beta, beta - delta, beta with the releases between them; delta from the
  cell's gripper parameters, ``--params-file``) and for a whole ``plan_orientation`` plan
  (single squeezes and releases), per default part; the size column is the part's hull size;
* ``fidelity``: per default part, squeezes from random initial orientations at least 2 degrees
  from every unstable equilibrium: the rate that end within 1 degree of Gamma(phi0) (Rao 1993,
  Sec. 1.4.1, Thm 2), single and modified, and the single squeeze's jaw-width error against
  d(Gamma(phi0)) (Rao 1993, Sec. 1.4.1).

Target: a squeeze, single and modified, runs at least 100x faster than real time (median over
the parts).  Exit status 1 when it is missed (``--no-check`` to report
only).  Writes the tables to ``bench/results/gripper_sim.md``.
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
from orienter_nodes.sim import GripperConfig, GripperSim  # noqa: E402

PARAMS_FILE = Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml'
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


def timed_squeeze(sim: GripperSim, outline, rng: np.random.Generator) -> tuple[float, float]:
    """(simulated s, wall s) of one squeeze from a random pose at a random gripper angle."""
    sim.place_part(outline, (0.0, 0.0, rng.uniform(0, 2 * math.pi)))
    t0 = time.perf_counter()
    result = sim.squeeze(float(rng.uniform(0, 2 * math.pi)))
    return result.sim_time, time.perf_counter() - t0


def speed(parts: dict, repeats: int, seed: int, modified: GripperConfig
          ) -> tuple[str, float, float]:
    """Real-time factors of one squeeze, one modified squeeze and a whole plan, per part."""
    rng = np.random.default_rng(seed)
    delta = math.degrees(modified.modified_grasp_delta)
    lines = ['### Speed (headless, as fast as possible)', '',
             f'Modified squeeze: Rao 1993, App. A.1 with delta = {delta:.3f} deg (three squeezes, '
             'two releases).', '',
             '| part | hull | squeeze: sim s | wall ms | real-time factor '
             '| modified squeeze: sim s | wall ms | real-time factor '
             '| plan length | plan: sim s | wall ms | real-time factor |',
             '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    squeeze_factors, modified_factors = [], []
    for name, outline in parts.items():
        plan = plan_orientation(outline)
        hull = len(SqueezeFunction.from_outline(outline).hull)
        sim = GripperSim()
        modified_sim = GripperSim(modified)
        sq_sim = sq_wall = md_sim = md_wall = pl_sim = pl_wall = 0.0
        for _ in range(repeats):
            sim_s, wall_s = timed_squeeze(sim, outline, rng)
            sq_sim, sq_wall = sq_sim + sim_s, sq_wall + wall_s
            sim_s, wall_s = timed_squeeze(modified_sim, outline, rng)
            md_sim, md_wall = md_sim + sim_s, md_wall + wall_s
            sim.place_part(outline, (0.0, 0.0, rng.uniform(0, 2 * math.pi)))
            t0 = time.perf_counter()
            execution = sim.execute_plan(plan.gripper_angles)
            pl_wall += time.perf_counter() - t0
            pl_sim += execution.sim_time
        squeeze_factors.append(sq_sim / sq_wall)
        modified_factors.append(md_sim / md_wall)
        lines.append(f'| {name} | {hull} | {sq_sim / repeats:.3f} | '
                     f'{sq_wall / repeats * 1e3:.1f} | {sq_sim / sq_wall:.0f} | '
                     f'{md_sim / repeats:.3f} | {md_wall / repeats * 1e3:.1f} | '
                     f'{md_sim / md_wall:.0f} | {plan.length} | '
                     f'{pl_sim / repeats:.3f} | {pl_wall / repeats * 1e3:.1f} | '
                     f'{pl_sim / pl_wall:.0f} |')
    median = statistics.median(squeeze_factors)
    modified_median = statistics.median(modified_factors)
    lines += ['', f'Median real-time factor of one squeeze: **{median:.0f}x**, of one modified '
              f'squeeze: **{modified_median:.0f}x** (target >= {TARGET_REAL_TIME_FACTOR:.0f}x); '
              f'time step {GripperConfig().time_step * 1e3:.1f} ms.', '']
    return '\n'.join(lines), median, modified_median


def fidelity(parts: dict, trials: int, seed: int, modified: GripperConfig) -> str:
    """Agreement with Gamma (single and modified squeeze) and width error against d, per part."""
    rng = np.random.default_rng(seed)
    lines = ['### Fidelity against the analytic model', '',
             f'{trials} squeezes per part from random orientations >= 2 deg from every unstable '
             'equilibrium, random gripper angle, part offset up to 3 mm; the modified squeeze '
             '(delta as above) from the same starts.', '',
             '| part | trials | end within 1 deg of Gamma | modified: within 1 deg '
             '| width within 0.5% of d | median width error | max width error '
             '| max angle error (deg) |',
             '|---|---:|---:|---:|---:|---:|---:|---:|']
    for name, outline in parts.items():
        squeeze = SqueezeFunction.from_outline(outline)
        sim, modified_sim = GripperSim(), GripperSim(modified)
        angle_errors, width_errors, modified_errors = [], [], []
        for _ in range(trials):
            phi0 = random_start(rng, squeeze)
            beta = float(rng.uniform(0.0, 2.0 * math.pi))
            offset = rng.uniform(-0.003, 0.003, 2)
            expected = float(squeeze(phi0))
            d = float(squeeze.diameter(expected))
            for each, errors in ((sim, angle_errors), (modified_sim, modified_errors)):
                each.place_part(outline, (offset[0], offset[1], beta + phi0))
                result = each.squeeze(beta)
                each.release()
                errors.append(abs(float(wrap_signed(result.relative_orientation - expected))))
                if each is sim:
                    width_errors.append(abs(result.width - d) / d)
        a, w = np.asarray(angle_errors), np.asarray(width_errors)
        m = np.asarray(modified_errors)
        lines.append(f'| {name} | {trials} | {np.mean(a <= ANGLE_TOL):.1%} | '
                     f'{np.mean(m <= ANGLE_TOL):.1%} | '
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
    parser.add_argument('--params-file', type=Path, default=PARAMS_FILE,
                        help='gripper parameters (ROS YAML) whose modified_grasp_delta the '
                             f'modified squeeze uses (default {PARAMS_FILE})')
    parser.add_argument('--delta-deg', type=float, default=None,
                        help='modified_grasp_delta in degrees instead of the parameter file\'s')
    parser.add_argument('--output', type=Path, default=RESULTS,
                        help=f'Markdown file to write (default {RESULTS})')
    args = parser.parse_args()
    if args.repeats < 1 or args.trials < 1:
        parser.error('--repeats and --trials must be at least 1')
    modified = GripperConfig.from_params_file(args.params_file)
    if args.delta_deg is not None:
        modified = modified.replace(modified_grasp_delta=math.radians(args.delta_deg))
    if modified.modified_grasp_delta == 0:
        parser.error('the modified squeeze needs modified_grasp_delta > 0 (see --delta-deg)')
    modified = GripperConfig().replace(modified_grasp_delta=modified.modified_grasp_delta)
    parts = default_part_set()
    speed_md, factor, modified_factor = speed(parts, args.repeats, args.seed, modified)
    report = '\n'.join(['# Simulated gripper benchmark (bench/gripper_sim.py)', '',
                        speed_md, fidelity(parts, args.trials, args.seed, modified)])
    print(report)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(report)
    if not args.no_check and min(factor, modified_factor) < TARGET_REAL_TIME_FACTOR:
        print(f'FAIL: real-time factor {factor:.0f}x (single), {modified_factor:.0f}x '
              f'(modified) < {TARGET_REAL_TIME_FACTOR:.0f}x', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
