#!/usr/bin/env python3
"""Physics against prediction for curved parts: squeeze and push-grasp plans in the simulator.

Sections (the cell's gripper parameters, ``config/gripper.yaml``; arcs as chords of
``sim.part.ARC_STEP``):

* ``plans``: per part and action, the plan of ``planning.part_plan.plan_part`` for the gripper's
  ``angular_accuracy`` (every step's margin covers it: later steps start at least that far from
  a boundary), executed from random initial orientations whose first action starts at least
  ``--clearance`` from every boundary between two pieces of its transfer function (Rao 1993,
  Secs. 3.3-3.4: an unstable equilibrium, or a step meeting a ramp); the rate that end within
  1 degree of the plan's final orientation, and the worst error.  A push-grasp pushes the
  plan's ``push_distance`` (Rao 1993, Sec. 3.4, after Peshkin 1986).  A random part for which
  no plan absorbs the accuracy, or whose push distance is beyond the table, is replaced by
  another (counted).  Parts: the pie (Rao 1993,
  Figs. 3.6, 3.19), the filleted plate of ``config/cell.yaml`` and random GP-parts (convex
  polygons with arcs, ``gp_shapes.rounded_polygon``, one per trial);
* ``near boundaries``: single actions that start exactly a given angle from a piece boundary
  (random part, action side and boundary): the rate that end as predicted, against that angle;
* ``hidden boundaries``: single push-grasps from starts at least ``--clearance`` from every
  boundary of Gamma o p, binned by how close the push leaves the part to an unstable
  equilibrium of d (a boundary of Gamma), or how close the squeeze's minimum lies to one (a
  shallow minimum): Gamma o p hides both inside one action.

Writes the tables to ``bench/results/curved_gripper.md``.
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from orienter_nodes.errors import InputError  # noqa: E402
from orienter_nodes.geometry import gp_shapes  # noqa: E402
from orienter_nodes.geometry.angles import wrap  # noqa: E402
from orienter_nodes.planning.part_plan import plan_part  # noqa: E402
from orienter_nodes.planning.push_grasp import push_function, push_grasp_function  # noqa: E402
from orienter_nodes.planning.step_ramp import squeeze_function  # noqa: E402
from orienter_nodes.sim import GripperConfig, GripperSim  # noqa: E402

PARAMS_FILE = Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml'
RESULTS = Path(__file__).resolve().parent / 'results' / 'curved_gripper.md'
AGREEMENT = math.radians(1.0)
SYMMETRY_TOL = 1e-5            # rad, the planner's symmetry_tolerance (config/planner.yaml)
DISTANCES_DEG = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0)
MARGIN_EDGES_DEG = (0.0, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, math.inf)
HIDDEN_EDGES_DEG = (0.0, 0.1, 0.25, 0.5, 1.0, 2.0, math.inf)
ACTIONS = ('squeeze', 'push_grasp')


def transfer(part, action):
    """The exact transfer function of one action on ``part``."""
    if action == 'squeeze':
        return squeeze_function(part, symmetry_tol=SYMMETRY_TOL)[0]
    return push_grasp_function(part, symmetry_tol=SYMMETRY_TOL)


def boundary_distance(fn, phi: float) -> float:
    """Angle (rad) from ``phi`` to the nearest boundary between two pieces of ``fn``."""
    return float(np.min(np.abs(wrap(fn.starts - phi + math.pi) - math.pi)))


def angular_error(a: float, b: float) -> float:
    return abs(float(wrap(a - b + math.pi)) - math.pi)


def run_plan(sim, part, action, rng, clearance):
    """(error (rad), actions, margin (rad)) of one plan from a random start at least
    ``clearance`` from a boundary, the margin being the smallest of the later steps (infinite
    for a one-step plan); None when no plan absorbs the gripper's angular accuracy or its push
    is longer than the table."""
    v = part.vertices
    try:
        plan, _ = plan_part(v[:, 0].tolist(), v[:, 1].tolist(), part.bulges.tolist(),
                            action=action, symmetry_tol=SYMMETRY_TOL,
                            angle_tolerance=sim.config.angular_accuracy)
    except InputError:
        return None
    fn = transfer(part, action)
    beta = plan.gripper_angles[0]
    while True:
        psi = rng.uniform(0.0, 2 * math.pi)
        if boundary_distance(fn, float(wrap(psi - beta))) >= clearance:
            break
    sim.place_part(v, (0.0, 0.0, psi), part.bulges)
    try:            # a push longer than the table (max_push_distance) is refused
        run = sim.execute_plan(list(plan.gripper_angles), action=action,
                               push_distance=plan.push_distance)
    except InputError:
        return None
    got = float(wrap(run.final_pose.psi - plan.gripper_angles[-1]))
    return (min(angular_error(got, f) for f in plan.final_orientations),
            len(plan.gripper_angles), min(plan.margins[1:], default=math.inf))


def by_margin(name: str, action: str, errors, margins) -> list[str]:
    """Rows of agreement against the plan's smallest later-step margin."""
    rows = []
    edges = np.radians(MARGIN_EDGES_DEG)
    for low, high in zip(edges, edges[1:]):
        chosen = (margins >= low) & ((margins < high) | (high == math.inf))
        if chosen.any():
            rows.append(f'| {name} | {action} | {math.degrees(low):g}-{math.degrees(high):g} | '
                        f'{chosen.sum()} | {np.mean(errors[chosen] < AGREEMENT):.1%} |')
    return rows


RANDOM_PARTS = 'random GP-parts (6-gons with arcs, 25-35 mm)'
PART_KEYS = {'pie': 'pie (40 deg, r 40 mm)', 'plate': 'filleted plate 50 x 30 mm',
             'random': RANDOM_PARTS}


def plans(config, trials: int, seed: int, clearance: float,
          parts=tuple(PART_KEYS.values()), actions=ACTIONS) -> str:
    rng = np.random.default_rng(seed)
    fixed = {'pie (40 deg, r 40 mm)': gp_shapes.pie(0.04, math.radians(20.0)),
             'filleted plate 50 x 30 mm': gp_shapes.filleted_rectangle(0.05, 0.03, 0.005)}
    rows = ['## Plans from random starts', '',
            f'{trials} plans per row; starts at least {math.degrees(clearance):g} deg from a '
            'piece boundary of the first action; agreement within 1 deg of the plan\'s final '
            'orientation.', '',
            '| part | action | actions per plan | within 1 deg | worst (deg) | parts without a plan |',
            '|---|---|---|---|---|---|']
    margin_rows = ['', '### Agreement by plan margin', '',
                   'The smallest margin of the plan\'s later steps (how far the image of one '
                   'step lies inside the next step\'s interval; a one-step plan has none).', '',
                   '| part | action | margin (deg) | plans | within 1 deg |', '|---|---|---|---|---|']
    sim = GripperSim(config)
    for name in parts:
        for action in actions:
            errors, lengths, margins, replaced = [], [], [], 0
            while len(errors) < trials:
                part = fixed.get(name) or gp_shapes.rounded_polygon(
                    6, rng, rng.uniform(0.0125, 0.0175))
                outcome = run_plan(sim, part, action, rng, clearance)
                if outcome is None:
                    replaced += 1
                    continue
                errors.append(outcome[0])
                lengths.append(outcome[1])
                margins.append(outcome[2])
            errors = np.array(errors)
            margin_rows += by_margin(name, action, errors, np.array(margins))
            rows.append(f'| {name} | {action} | {min(lengths)}-{max(lengths)} | '
                        f'{np.mean(errors < AGREEMENT):.1%} | '
                        f'{math.degrees(errors.max()):.3f} | {replaced} |')
            print(rows[-1], flush=True)
    return '\n'.join(rows + margin_rows) + '\n'


def near_boundaries(config, trials: int, seed: int) -> str:
    rng = np.random.default_rng(seed + 1)
    rows = ['## Single actions near a piece boundary', '',
            f'{trials} actions per cell, random 6-gons with arcs, a random boundary and side (no '
            'other boundary nearer).', '',
            '| distance (deg) | ' + ' | '.join(ACTIONS) + ' |',
            '|---|' + '---|' * len(ACTIONS)]
    sim = GripperSim(config)
    for distance in DISTANCES_DEG:
        cells = []
        for action in ACTIONS:
            good = done = 0
            while done < trials:
                while True:
                    part = gp_shapes.rounded_polygon(6, rng, 0.015)
                    fn = transfer(part, action)
                    phi = (float(rng.choice(fn.starts))
                           + rng.choice((-1, 1)) * math.radians(distance))
                    if boundary_distance(fn, phi) > 0.999 * math.radians(distance):
                        break
                beta = rng.uniform(0.0, 2 * math.pi)
                sim.place_part(part.vertices, (0.0, 0.0, beta + phi), part.bulges)
                try:
                    run = sim.execute_plan([beta], action=action)
                except InputError:          # a push beyond the table: another part
                    continue
                done += 1
                got = float(wrap(run.final_pose.psi - beta))
                good += angular_error(got, float(fn(wrap(phi)))) < AGREEMENT
            cells.append(f'{good / trials:.1%}')
        rows.append(f'| {distance:g} | ' + ' | '.join(cells) + ' |')
        print(rows[-1], flush=True)
    return '\n'.join(rows) + '\n'


def hidden_boundaries(config, trials: int, seed: int, clearance: float) -> str:
    rng = np.random.default_rng(seed + 2)
    sim = GripperSim(config)
    hidden, errors = [], []
    while len(errors) < trials:
        part = gp_shapes.rounded_polygon(6, rng, 0.015)
        fn = transfer(part, 'push_grasp')
        push, squeeze = push_function(part, symmetry_tol=SYMMETRY_TOL), transfer(part, 'squeeze')
        while True:
            phi = rng.uniform(0.0, 2 * math.pi)
            if boundary_distance(fn, phi) >= clearance:
                break
        beta = rng.uniform(0.0, 2 * math.pi)
        sim.place_part(part.vertices, (0.0, 0.0, beta + phi), part.bulges)
        try:
            run = sim.execute_plan([beta], action='push_grasp')
        except InputError:                  # a push beyond the table: another part
            continue
        pushed = float(push(phi))
        hidden.append(min(boundary_distance(squeeze, pushed),
                          boundary_distance(squeeze, float(squeeze(pushed)))))
        got = float(wrap(run.final_pose.psi - beta))
        errors.append(angular_error(got, float(fn(phi))))
    hidden, errors = np.array(hidden), np.array(errors)
    rows = ['## Push-grasps near a hidden boundary', '',
            f'{trials} single push-grasps of random 6-gons with arcs from starts at least '
            f'{math.degrees(clearance):g} deg from a boundary of Gamma o p, by the distance of '
            'the pushed orientation p(phi), or of the squeeze\'s minimum Gamma(p(phi)), to the '
            'nearest boundary of Gamma (an unstable equilibrium of d), whichever is smaller.', '',
            '| hidden distance (deg) | actions | within 1 deg |', '|---|---|---|']
    edges = np.radians(HIDDEN_EDGES_DEG)
    for low, high in zip(edges, edges[1:]):
        chosen = (hidden >= low) & (hidden < high)
        if chosen.any():
            rows.append(f'| {math.degrees(low):g}-{math.degrees(high):g} | {chosen.sum()} | '
                        f'{np.mean(errors[chosen] < AGREEMENT):.1%} |')
    rows.append(f'| all | {trials} | {np.mean(errors < AGREEMENT):.1%} |')
    print('\n'.join(rows[-len(edges):]), flush=True)
    return '\n'.join(rows) + '\n'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trials', type=int, default=500, help='plans per row (default 500)')
    parser.add_argument('--near-trials', type=int, default=100,
                        help='actions per cell of the near-boundary table (default 100)')
    parser.add_argument('--hidden-trials', type=int, default=1000,
                        help='single push-grasps of the hidden-boundary table (default 1000)')
    parser.add_argument('--sections', default='plans,near,hidden',
                        help='comma-separated sections to run: plans, near, hidden (default all)')
    parser.add_argument('--parts', default='pie,plate,random',
                        help='comma-separated parts of the plans table: pie, plate, random '
                             '(default all)')
    parser.add_argument('--actions', default=','.join(ACTIONS),
                        help='comma-separated actions of the plans table (default both)')
    parser.add_argument('--clearance-deg', type=float, default=1.0,
                        help='starts at least this far from a boundary (default 1 deg, the '
                             "gripper's angular_accuracy)")
    parser.add_argument('--seed', type=int, default=5, help='random seed (default 5)')
    parser.add_argument('--params-file', type=Path, default=PARAMS_FILE,
                        help=f'gripper parameters (ROS YAML, default {PARAMS_FILE})')
    parser.add_argument('--output', type=Path, default=RESULTS,
                        help=f'Markdown file to write (default {RESULTS})')
    args = parser.parse_args()
    if min(args.trials, args.near_trials, args.hidden_trials) < 1:
        parser.error('--trials, --near-trials and --hidden-trials must be at least 1')
    sections = set(args.sections.split(','))
    if not sections <= {'plans', 'near', 'hidden'}:
        parser.error('--sections takes plans, near and hidden')
    config = GripperConfig.from_params_file(args.params_file)
    clearance = math.radians(args.clearance_deg)
    parts = ['# Curved parts in the simulated gripper (bench/curved_gripper.py)', '']
    chosen = args.parts.split(',')
    actions = args.actions.split(',')
    if not set(chosen) <= set(PART_KEYS) or not set(actions) <= set(ACTIONS):
        parser.error(f'--parts takes {", ".join(PART_KEYS)}; --actions {", ".join(ACTIONS)}')
    if 'plans' in sections:
        parts.append(plans(config, args.trials, args.seed, clearance,
                           [PART_KEYS[k] for k in chosen], actions))
    if 'near' in sections:
        parts.append(near_boundaries(config, args.near_trials, args.seed))
    if 'hidden' in sections:
        parts.append(hidden_boundaries(config, args.hidden_trials, args.seed, clearance))
    report = '\n'.join(parts)
    args.output.write_text(report)
    print(f'wrote {args.output}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
