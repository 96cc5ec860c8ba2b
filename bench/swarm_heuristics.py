#!/usr/bin/env python3
"""Heuristics study of this project (the paper's simulation results, Sec. VII, are not in the copy
this project works from).

Mean rounds and moves of the core reconfiguration per substrate-path heuristic over the same
random admissible goals (rejection-sampled ``random_goal``) of several sizes.
Prints a markdown table and writes bench/results/swarm_heuristics.md.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
from pathlib import Path

from orienter_nodes.swarm.admissibility import check_admissible
from orienter_nodes.swarm.goals import random_goal
from orienter_nodes.swarm.heuristics import HEURISTICS
from orienter_nodes.swarm.simulate import simulate

RESULTS = Path(__file__).resolve().parent / 'results' / 'swarm_heuristics.md'


def sample_goals(size: int, count: int, rng: random.Random, max_tries: int) -> list:
    """``count`` admissible goals of ``size`` modules (fewer if ``max_tries`` runs out)."""
    goals = []
    for _ in range(max_tries):
        if len(goals) == count:
            break
        goal = random_goal(size, rng)
        if check_admissible(goal, size).admissible:
            goals.append(goal)
    return goals


def study(sizes: list[int], count: int, seed: int, max_tries: int) -> list[dict]:
    """Run every heuristic on the same goals; one row per (size, heuristic)."""
    rng = random.Random(seed)
    rows = []
    for size in sizes:
        goals = sample_goals(size, count, rng, max_tries)
        baseline: list[int] = []
        for name in sorted(HEURISTICS, key=lambda h: h != 'prefer_se'):   # baseline first
            start = time.perf_counter()
            results = [simulate(g, name) for g in goals]
            rounds = [r.rounds for r in results]
            if name == 'prefer_se':
                baseline = rounds
            rows.append({
                'size': size, 'heuristic': name, 'goals': len(goals),
                'rounds': statistics.fmean(rounds) if rounds else float('nan'),
                'moves': statistics.fmean(r.moves for r in results) if results else float('nan'),
                'failures': sum(not r.complete or r.violations > 0 for r in results),
                'differs': sum(a != b for a, b in zip(rounds, baseline)),
                'seconds': time.perf_counter() - start,
            })
    return rows


def table(rows: list[dict]) -> str:
    """Markdown table of the study."""
    lines = ['| n | heuristic | goals | mean rounds | mean moves | rounds differ from prefer_se '
             '| failures | time (s) |', '|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append(f"| {r['size']} | {r['heuristic']} | {r['goals']} | {r['rounds']:.2f} | "
                     f"{r['moves']:.2f} | {r['differs']} | {r['failures']} | "
                     f"{r['seconds']:.2f} |")
    return '\n'.join(lines)


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+', default=[10, 20, 30, 40],
                        help='goal sizes n (default: 10 20 30 40)')
    parser.add_argument('--goals', type=int, default=100, help='admissible goals per size')
    parser.add_argument('--seed', type=int, default=7, help='random seed')
    parser.add_argument('--max-tries', type=int, default=200000,
                        help='random goals drawn per size at most (rejection sampling)')
    parser.add_argument('--output', type=Path, default=RESULTS, help='markdown output file')
    args = parser.parse_args()
    rows = study(args.sizes, args.goals, args.seed, args.max_tries)
    text = ('# Substrate-path heuristics (core simulation)\n\n'
            f'Random admissible goals (random_goal + admissibility filter), seed {args.seed}; '
            'every heuristic runs on the same goals.\n\n' + table(rows) + '\n')
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text)


if __name__ == '__main__':
    main()
