#!/usr/bin/env python3
"""Benchmark of the simulated instrumented gripper.

Sections:

* ``speed``: simulated seconds per wall second (real-time factor), headless and as fast as
  possible, for one squeeze, for one modified squeeze (Rao's modified grasp, Rao 1993, App. A.1:
  three squeezes at beta, beta - delta, beta with the releases between them; delta from the
  cell's gripper parameters, ``--params-file``) and for a whole ``plan_orientation`` plan
  (single squeezes and releases), per default part; the size column is the part's hull size;
* ``large parts``: how long nearly round 10-gons of 50-60 mm and of the largest accepted size
  take to come to rest (the slowest parts: the squeeze torque grows with size, the moment of
  inertia with its fourth power), from random starts at least ``angular_accuracy`` from every
  unstable equilibrium, with the cell's gripper parameters;
* ``margins``: squeezes of the cell's gripper that start exactly a margin away from an unstable
  equilibrium: the rate that end as predicted, against the margin (what ``angular_accuracy``
  is chosen from), for random convex parts and for nearly round large ones;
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

from orienter_nodes.geometry.shapes import default_part_set  # noqa: E402
from orienter_nodes.planning.orient import plan_orientation  # noqa: E402
from orienter_nodes.planning.squeeze import SqueezeFunction  # noqa: E402
from orienter_nodes.sim import GripperConfig, GripperSim  # noqa: E402
from orienter_nodes.sim.trials import (MIN_BARRIER, draw_resolvable,  # noqa: E402
                                       nearly_round_part, random_part, random_start,
                                       squeeze_error, start_near_unstable)

PARAMS_FILE = Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml'
RESULTS = Path(__file__).resolve().parent / 'results' / 'gripper_sim.md'
TARGET_REAL_TIME_FACTOR = 100.0
UNSTABLE_MARGIN = math.radians(2.0)
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
MARGINS_DEG = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0)
LARGE_SIZES = {'50-60 mm': (0.05, 0.06), 'largest accepted': None}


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
            phi0 = random_start(rng, squeeze, UNSTABLE_MARGIN)
            beta = float(rng.uniform(0.0, 2.0 * math.pi))
            offset = rng.uniform(-0.003, 0.003, 2)
            for each, errors in ((sim, angle_errors), (modified_sim, modified_errors)):
                each.place_part(outline, (offset[0], offset[1], beta + phi0))
                result = each.squeeze(beta)
                each.release()
                angle_error, width_error = squeeze_error(squeeze, phi0,
                                                         result.relative_orientation,
                                                         result.width)
                errors.append(angle_error)
                if each is sim:
                    width_errors.append(width_error)
        a, w = np.asarray(angle_errors), np.asarray(width_errors)
        m = np.asarray(modified_errors)
        lines.append(f'| {name} | {trials} | {np.mean(a <= ANGLE_TOL):.1%} | '
                     f'{np.mean(m <= ANGLE_TOL):.1%} | '
                     f'{np.mean(w <= WIDTH_RTOL):.1%} | {np.median(w):.1e} | {w.max():.1e} | '
                     f'{math.degrees(a.max()):.3f} |')
    return '\n'.join(lines) + '\n'


def squeeze_from(sim: GripperSim, outline, phi0: float, rng: np.random.Generator):
    """Place the part at relative orientation phi0 to a random gripper angle (offset up to
    3 mm), squeeze, release; the squeeze's result."""
    beta = float(rng.uniform(0.0, 2.0 * math.pi))
    offset = rng.uniform(-0.003, 0.003, 2)
    sim.place_part(outline, (offset[0], offset[1], beta + phi0))
    result = sim.squeeze(beta)
    sim.release()
    return result


def large_part(rng: np.random.Generator, sizes, config: GripperConfig):
    """A nearly round 10-gon of a size drawn from ``sizes`` (None: the largest accepted)."""
    size = config.max_part_size * (1 - 1e-9) if sizes is None else rng.uniform(*sizes)
    return nearly_round_part(rng, float(size))


def as_predicted(result, squeeze: SqueezeFunction, phi0: float) -> bool:
    """Settled within 1 degree of Gamma(phi0), reading d(Gamma(phi0)) within 0.5%."""
    angle_error, width_error = squeeze_error(squeeze, phi0, result.relative_orientation,
                                             result.width)
    return result.settled and angle_error <= ANGLE_TOL and width_error <= WIDTH_RTOL


def large_parts(trials: int, seed: int, cell: GripperConfig) -> str:
    """Time to rest of nearly round large parts (the slowest to turn) with the cell's gripper."""
    rng = np.random.default_rng(seed)
    sim = GripperSim(cell)
    margin = cell.angular_accuracy
    lines = ['### Large parts', '',
             f'Nearly round 10-gons, {trials} per row, from random starts at least '
             f'angular_accuracy = {math.degrees(margin):.2f} deg from every unstable equilibrium, '
             'with the cell\'s gripper (each squeeze is the modified grasp: three squeezes); '
             f'max_squeeze_time {cell.max_squeeze_time:g} s per squeeze.', '',
             '| parts | as predicted | median sim s | max sim s '
             '| max one squeeze (and release) sim s | real-time factor |',
             '|---|---:|---:|---:|---:|---:|']
    for name, sizes in LARGE_SIZES.items():
        good, times, longest, wall = 0, [], 0.0, 0.0
        for _ in range(trials):
            outline, squeeze, phi0, _ = draw_resolvable(
                lambda: large_part(rng, sizes, cell),
                lambda s: random_start(rng, s, margin))
            beta = float(rng.uniform(0.0, 2.0 * math.pi))
            sim.place_part(outline, (0.0, 0.0, beta + phi0))
            ends = [sim.time]
            t0 = time.perf_counter()
            result = sim.start_squeeze(beta).run(on_rest=lambda rest: ends.append(rest.time))
            wall += time.perf_counter() - t0
            sim.release()
            good += as_predicted(result, squeeze, phi0)
            times.append(result.sim_time)
            longest = max(longest, max(b - a for a, b in zip(ends, ends[1:])))
        lines.append(f'| {name} | {good}/{trials} | {statistics.median(times):.2f} | '
                     f'{max(times):.2f} | {longest:.2f} | {sum(times) / wall:.0f} |')
    return '\n'.join(lines) + '\n'


def margins(trials: int, seed: int, cell: GripperConfig) -> str:
    """Agreement with Gamma of squeezes that start exactly a margin from an unstable
    equilibrium, against the margin, with the cell's gripper."""
    lines = ['### Start margin from an unstable equilibrium', '',
             f'Each squeeze of the cell\'s gripper starts exactly the margin to a random side of '
             'a random unstable equilibrium; "as predicted": settled within 1 deg of Gamma, '
             f'width within 0.5% of d.  Parts whose predicted minimum is shallower than '
             f'{MIN_BARRIER * 1e6:g} um are drawn again (redraws in brackets).  '
             f'angular_accuracy = {math.degrees(cell.angular_accuracy):.2f} deg.', '',
             f'| margin (deg) | random convex parts, 2-5 cm ({trials}) '
             f'| nearly round 10-gons, 50-80 mm ({max(1, trials // 4)}) |', '|---:|---:|---:|']
    populations = (
        (trials, lambda rng: random_part(rng, cell)),
        (max(1, trials // 4),
         lambda rng: large_part(rng, (0.05, cell.max_part_size * (1 - 1e-9)), cell)))
    for margin_deg in MARGINS_DEG:
        margin = math.radians(margin_deg)
        cells = []
        for count, draw in populations:
            rng = np.random.default_rng(seed)
            sim = GripperSim(cell)
            good = redraws = 0
            for _ in range(count):
                outline, squeeze, phi0, again = draw_resolvable(
                    lambda: draw(rng), lambda s: start_near_unstable(rng, s, margin))
                redraws += again
                good += as_predicted(squeeze_from(sim, outline, phi0, rng), squeeze, phi0)
            cells.append(f'{good / count:.1%} ({redraws})')
        lines.append(f'| {margin_deg:g} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--repeats', type=int, default=5,
                        help='squeezes and plans per part for the speed table (default 5)')
    parser.add_argument('--trials', type=int, default=50,
                        help='squeezes per part for the fidelity table (default 50)')
    parser.add_argument('--large-trials', type=int, default=20,
                        help='nearly round parts per row of the large-parts table (default 20)')
    parser.add_argument('--margin-trials', type=int, default=200,
                        help='squeezes per margin of random convex parts (a quarter as many '
                             'nearly round ones) for the margin table (default 200)')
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
    if min(args.repeats, args.trials, args.large_trials, args.margin_trials) < 1:
        parser.error('--repeats, --trials, --large-trials and --margin-trials must be at '
                     'least 1')
    cell = modified = GripperConfig.from_params_file(args.params_file)
    if args.delta_deg is not None:
        modified = modified.replace(modified_grasp_delta=math.radians(args.delta_deg))
    if modified.modified_grasp_delta == 0:
        parser.error('the modified squeeze needs modified_grasp_delta > 0 (see --delta-deg)')
    modified = GripperConfig().replace(modified_grasp_delta=modified.modified_grasp_delta)
    parts = default_part_set()
    speed_md, factor, modified_factor = speed(parts, args.repeats, args.seed, modified)
    report = '\n'.join(['# Simulated gripper benchmark (bench/gripper_sim.py)', '',
                        speed_md, fidelity(parts, args.trials, args.seed, modified),
                        large_parts(args.large_trials, args.seed, cell),
                        margins(args.margin_trials, args.seed, cell)])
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
