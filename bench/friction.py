#!/usr/bin/env python3
"""Plans under jaw friction (Rao 1993, Sec. 3.5) against the simulated gripper's Coulomb contacts.

Sections (the cell's gripper, ``config/gripper.yaml``, at each friction coefficient mu):

* ``plans``: random convex parts whose Theorem 19 bound c_1 exceeds atan mu, so the planner's
  plan under friction is guaranteed.  Both that plan and the part's frictionless plan (both made
  for the gripper's ``angular_accuracy``) are executed from uniformly random orientations in the
  simulator at mu.  The table gives how often each ends within 1 deg of its predicted final
  orientation.
* ``model``: single squeezes of random parts from random orientations at mu: how often pymunk
  ends where the deterministic model says, with the friction orientations of Rao 1993,
  Sec. 3.5.1 (within atan mu of a step end) and with the contact-chord orientations the planner
  uses for polygons (``planning.wedging``).
* ``timing``: plan time with friction against without, on random convex hulls of 4 to 256
  vertices: the frictionless plan of the service's path (``plan_part``, the compiled kernel),
  Algorithm A' on the same step-ramp function, and the plans under friction of both models.

Writes the tables to ``bench/results/friction.md``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.errors import InputError  # noqa: E402
from orienter_nodes.geometry.angles import TWO_PI, wrap_signed  # noqa: E402
from orienter_nodes.geometry.gp_part import GPPart  # noqa: E402
from orienter_nodes.geometry.hull import convex_hull  # noqa: E402
from orienter_nodes.geometry import shapes  # noqa: E402
from orienter_nodes.geometry.shapes import random_convex_polygon  # noqa: E402
from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp  # noqa: E402
from orienter_nodes.planning.friction import (DETERMINISTIC, deterministic_function,  # noqa: E402
                                              friction_angle, GUARANTEED,
                                              in_friction_orientation, NON_DETERMINISTIC,
                                              theorem_19_bounds)
from orienter_nodes.planning.part_plan import plan_part_with_friction  # noqa: E402
from orienter_nodes.planning.step_ramp import squeeze_function  # noqa: E402
from orienter_nodes.sim import GripperConfig, GripperSim  # noqa: E402
from orienter_nodes.planning.wedging import wedging_orientations  # noqa: E402
from orienter_nodes.sim.trials import final_errors, plan_finals  # noqa: E402

PARAMS_FILE = Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml'
RESULTS = Path(__file__).resolve().parent / 'results' / 'friction.md'
FRICTIONS = (0.05, 0.1, 0.2, 0.3)
AGREEMENT = math.radians(1.0)       # rad: a final orientation this close is the predicted one
SYMMETRY_TOL = 1e-5                 # rad, the planner's symmetry_tolerance (config/planner.yaml)
MIN_THICKNESS = 0.002               # m: thinner random parts are drawn again
TIMING_SIZES = (4, 8, 16, 32, 64, 128, 256)
SECTIONS = ('plans', 'model', 'cases', 'timing')


@dataclasses.dataclass(frozen=True)
class PartPlans:
    """A part, its plan under friction (guaranteed) and its frictionless plan."""

    outline: np.ndarray
    friction: object            # planning.friction.FrictionPlan
    frictionless: object        # planning.orient.OrientationPlan


def simulator(config: GripperConfig, mu: float) -> GripperSim:
    """The gripper of ``config`` with contact friction ``mu``."""
    return GripperSim(dataclasses.replace(config, contact_friction=float(mu)))


def random_part(rng: np.random.Generator, config: GripperConfig) -> np.ndarray:
    """A random convex part, 2-5 cm across, 3-8 vertices, not a sliver."""
    return shapes.random_part(rng, max(MIN_THICKNESS, config.min_part_width), max_vertices=8)


def guaranteed_part(rng: np.random.Generator, config: GripperConfig, mu: float,
                    max_draws: int = 10_000) -> tuple[PartPlans, int]:
    """(a random part with a guaranteed plan at ``mu`` and its frictionless plan, both made for
    the gripper's angular accuracy; how many parts were drawn for it)."""
    for draws in range(1, max_draws + 1):
        outline = random_part(rng, config)
        xs, ys = outline[:, 0].tolist(), outline[:, 1].tolist()
        try:
            friction, _ = plan_part_with_friction(
                xs, ys, friction=mu, angle_tolerance=config.angular_accuracy,
                symmetry_tol=SYMMETRY_TOL)
            frictionless, _ = plan_part_with_friction(
                xs, ys, friction=0.0, angle_tolerance=config.angular_accuracy,
                symmetry_tol=SYMMETRY_TOL)
        except InputError:
            continue
        if friction.case == GUARANTEED:
            return PartPlans(outline, friction, frictionless.plan), draws
    raise RuntimeError(f'no part with a guaranteed plan at mu = {mu:g} in {max_draws} draws')


def plan_success(sim: GripperSim, outline, plan, starts) -> np.ndarray:
    """True where ``plan`` executed in ``sim`` from start orientation psi_0 ends within
    ``AGREEMENT`` of its predicted final orientation."""
    finals = plan_finals(sim, outline, plan.gripper_angles, starts)
    return final_errors(finals, plan.final_orientations, plan.period) < AGREEMENT


def plan_trials(config: GripperConfig, mu: float, parts: int, trials: int,
                rng: np.random.Generator) -> dict:
    """``trials`` executions of each of ``parts`` random parts' two plans at ``mu``: the
    successes of the guaranteed plan and of the frictionless plan (arrays, one per trial),
    and the parts drawn to find them."""
    sim = simulator(config, mu)
    guaranteed, frictionless, draws = [], [], 0
    per_part = -(-trials // parts)
    for k in range(parts):
        count = min(per_part, trials - k * per_part)
        if count <= 0:
            break
        plans, drawn = guaranteed_part(rng, config, mu)
        draws += drawn
        starts = rng.uniform(0.0, TWO_PI, count)
        guaranteed.append(plan_success(sim, plans.outline, plans.friction.plan, starts))
        frictionless.append(plan_success(sim, plans.outline, plans.frictionless, starts))
    return {'guaranteed': np.concatenate(guaranteed),
            'frictionless': np.concatenate(frictionless), 'draws': draws}


def squeeze_outcomes(config: GripperConfig, mu: float, squeezes: int,
                     rng: np.random.Generator) -> dict:
    """Single squeezes of random parts from random starts x at ``mu``: per squeeze, whether x
    lies in the friction orientations of Rao 1993, Sec. 3.5.1 ('rao_inside') and in the
    polygon's contact-chord orientations ('chord_inside'), and whether pymunk's final
    orientation agrees (within ``AGREEMENT``) with the deterministic Gamma_f of each
    ('rao_right', 'chord_right') and with the frictionless Gamma ('turned')."""
    sim = simulator(config, mu)
    alpha = friction_angle(mu)
    rows = {k: [] for k in ('rao_inside', 'chord_inside', 'rao_right', 'chord_right', 'turned')}
    for _ in range(squeezes):
        outline = random_part(rng, config)
        fn = squeeze_function(GPPart.from_bulges(outline), symmetry_tol=SYMMETRY_TOL)[0]
        zones = wedging_orientations(convex_hull(outline), alpha)
        x, beta = rng.uniform(0.0, TWO_PI, 2)
        final = plan_finals(sim, outline, [beta], [beta + x])[0]

        def agrees(model) -> bool:
            return abs(float(wrap_signed(final - float(model(x))))) < AGREEMENT
        rows['rao_inside'].append(bool(in_friction_orientation(fn, mu, x)))
        rows['chord_inside'].append(bool(in_friction_orientation(fn, mu, x, zones)))
        rows['rao_right'].append(agrees(deterministic_function(fn, mu)))
        rows['chord_right'].append(agrees(deterministic_function(fn, mu, zones)))
        rows['turned'].append(agrees(fn))
    return {k: np.array(v) for k, v in rows.items()}


def plans_section(config, frictions, parts, trials, seed) -> list[str]:
    rows = ['## Guaranteed and frictionless plans in the simulator', '',
            f'{trials} executions per friction coefficient, over {parts} random parts whose '
            'c1 exceeds atan mu (so the plan under friction is guaranteed); each start '
            'orientation uniformly random; success: within 1 deg of the plan\'s predicted '
            'final orientation.  Both plans are made for the gripper\'s angular_accuracy.', '',
            '| mu | alpha (deg) | guaranteed plan | frictionless plan | parts drawn |',
            '|---:|---:|---:|---:|---:|']
    for mu in frictions:
        rng = np.random.default_rng([seed, round(mu * 1000)])
        got = plan_trials(config, mu, parts, trials, rng)
        _row(rows, f'{mu:g}', f'{math.degrees(friction_angle(mu)):.2f}',
             f"{got['guaranteed'].mean():.1%}", f"{got['frictionless'].mean():.1%}",
             got['draws'])
    return rows + ['']


def model_section(config, frictions, squeezes, seed) -> list[str]:
    rows = ['## The deterministic model against pymunk', '',
            f'{squeezes} single squeezes per friction coefficient, random parts (3-8 vertices) '
            'and starts x.  Two deterministic models (Rao 1993, Sec. 3.5.2: the part wedges '
            'in the friction orientations, elsewhere it turns to Gamma(x)), with the friction '
            'orientations of Sec. 3.5.1 (within alpha of the ends of Gamma\'s steps) and with '
            'those of the contact-chord condition (planning/wedging.py), which also stops a part '
            'that enters them on its way.  "agrees": pymunk ends within 1 deg of the model.', '',
            '| mu | x in Sec. 3.5.1 orientations | x in chord orientations | '
            'Sec. 3.5.1 model agrees | chord model agrees | frictionless Gamma agrees | '
            'Sec. 3.5.1 model wrong, chord model right |',
            '|---:|---:|---:|---:|---:|---:|---:|']
    for mu in frictions:
        rng = np.random.default_rng([seed, 7, round(mu * 1000)])
        c = squeeze_outcomes(config, mu, squeezes, rng)
        shares = [c[k].mean() for k in ('rao_inside', 'chord_inside', 'rao_right',
                                         'chord_right', 'turned')]
        shares.append((~c['rao_right'] & c['chord_right']).mean())
        _row(rows, f'{mu:g}', *(f'{v:.1%}' for v in shares))
    return rows + ['']


def _row(rows: list, *cells) -> None:
    """Append one Markdown table row of ``cells`` to ``rows`` and print it (progress)."""
    rows.append('| ' + ' | '.join(str(c) for c in cells) + ' |')
    print(rows[-1], flush=True)


def _median_seconds(call, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        call()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def timing_section(sizes, mu, repeats, seed) -> list[str]:
    rng = np.random.default_rng(seed)
    rows = ['## Plan time with friction against without', '',
            f'Median of {repeats} plans of one random convex n-gon (radius 20 mm) per row, in '
            'process.  "steps" is the number of steps of Gamma over 2 pi (the table the '
            'planners search).  Frictionless: the service\'s path (compiled kernel) and '
            'Algorithm A\' on the same step-ramp function.  With friction, the whole request '
            f'(hull, Gamma, chord orientations, bounds, plan): at mu = {mu:g} under each model '
            '(a random n-gon has a small c1, so this is the deterministic-only plan), and at '
            'mu = tan(c1 / 2), where the plan is the guaranteed one (the box search against '
            'friction as an adversary).', '',
            '| vertices | steps | frictionless kernel (ms) | A\' (ms) | '
            f'mu {mu:g} non-det. (ms) | mu {mu:g} det. (ms) | guaranteed (ms) | '
            f'mu {mu:g} / kernel | guaranteed / kernel |',
            '|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for n in sizes:
        outline = random_convex_polygon(n, rng, 0.02)
        xs, ys = outline[:, 0].tolist(), outline[:, 1].tolist()
        fn, d = squeeze_function(GPPart.from_bulges(outline))
        mu_g = math.tan(0.5 * max(theorem_19_bounds(fn).c1, 1e-6))

        def friction(model, coefficient):
            try:
                return plan_part_with_friction(xs, ys, friction=coefficient,
                                               friction_model=model)[0]
            except InputError:
                return None
        kernel = _median_seconds(lambda: plan_part_with_friction(xs, ys), repeats)
        a_prime = _median_seconds(lambda: plan_step_ramp(fn, diameter=d), repeats)
        nondet = _median_seconds(lambda: friction(NON_DETERMINISTIC, mu), repeats)
        det = _median_seconds(lambda: friction(DETERMINISTIC, mu), repeats)
        guaranteed = _median_seconds(lambda: friction(NON_DETERMINISTIC, mu_g), repeats)
        answer = friction(NON_DETERMINISTIC, mu_g)
        mark = '' if answer is not None and answer.case == GUARANTEED else ' (not guaranteed)'
        _row(rows, n, int(np.count_nonzero(~fn.ramp)),
             *(f'{t * 1e3:.3f}' for t in (kernel, a_prime, nondet, det)),
             f'{guaranteed * 1e3:.1f}{mark}', f'{nondet / kernel:.0f}',
             f'{guaranteed / kernel:.0f}')
    return rows + ['']


def bounds_note(config) -> list[str]:
    """Where c1 and c2 of the random parts lie: how often a guaranteed plan exists at each mu."""
    rng = np.random.default_rng(19)
    c1, c2 = [], []
    for _ in range(400):
        fn = squeeze_function(GPPart.from_bulges(random_part(rng, config)))[0]
        b = theorem_19_bounds(fn)
        c1.append(b.c1)
        c2.append(b.c2)
    c1, c2 = np.array(c1), np.array(c2)
    rows = ['## How often each case holds for random parts', '',
            '400 random parts (3-8 vertices): the share with atan mu below c1 (guaranteed), '
            'between c1 and c2 (deterministic model only) and above c2 (refused).', '',
            '| mu | guaranteed | deterministic only | refused |', '|---:|---:|---:|---:|']
    for mu in (0.05, 0.1, 0.2, 0.3, 0.5, 1.0):
        a = friction_angle(mu)
        rows.append(f'| {mu:g} | {np.mean(a < c1):.1%} | {np.mean((c1 <= a) & (a <= c2)):.1%} '
                    f'| {np.mean(a > c2):.1%} |')
    return rows + ['']


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trials', type=int, default=500,
                        help='plan executions per friction coefficient (default 500)')
    parser.add_argument('--parts', type=int, default=50,
                        help='random parts the executions are spread over (default 50)')
    parser.add_argument('--squeezes', type=int, default=500,
                        help='single squeezes per friction coefficient (default 500)')
    parser.add_argument('--frictions', type=float, nargs='+', default=list(FRICTIONS),
                        help='friction coefficients (default 0.05 0.1 0.2 0.3)')
    parser.add_argument('--repeats', type=int, default=20,
                        help='plans timed per row of the timing table (default 20)')
    parser.add_argument('--seed', type=int, default=14, help='random seed (default 14)')
    parser.add_argument('--sections', nargs='+', choices=SECTIONS, default=list(SECTIONS),
                        help='the tables to make (default: all of ' + ', '.join(SECTIONS) + ')')
    parser.add_argument('--params-file', type=Path, default=PARAMS_FILE,
                        help=f'gripper parameters (ROS YAML, default {PARAMS_FILE})')
    parser.add_argument('--output', type=Path, default=RESULTS,
                        help=f'Markdown file to write (default {RESULTS})')
    args = parser.parse_args()
    if min(args.trials, args.parts, args.squeezes, args.repeats) < 1:
        parser.error('--trials, --parts, --squeezes and --repeats must be at least 1')
    if any(not 0.0 < mu <= 10.0 for mu in args.frictions):
        parser.error('every friction coefficient must be in (0, 10]')
    config = GripperConfig.from_params_file(args.params_file)
    lines = ['# Plans under friction in the simulated gripper (bench/friction.py)', '',
             f'Gripper: {args.params_file.name} (modified grasp delta '
             f'{math.degrees(config.modified_grasp_delta):g} deg, angular accuracy '
             f'{math.degrees(config.angular_accuracy):g} deg), contact_friction = mu.', '']
    if 'plans' in args.sections:
        lines += plans_section(config, args.frictions, args.parts, args.trials, args.seed)
    if 'model' in args.sections:
        lines += model_section(config, args.frictions, args.squeezes, args.seed)
    if 'cases' in args.sections:
        lines += bounds_note(config)
    if 'timing' in args.sections:
        lines += timing_section(TIMING_SIZES, 0.1, args.repeats, args.seed)
    args.output.write_text('\n'.join(lines))
    print(f'wrote {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
