#!/usr/bin/env python3
"""Swarm benchmark (issue 6 item 6).

Core section: rounds per second and wall time to completion of the ROS-free simulation for
n = 10 ... 10,000 on constructive admissible ``band_goal`` goals (moves grow as n^2), stopping
when the total time limit is spent and reporting how far it got.  Acceptance: a 1,000-module
reconfiguration completes in under 30 s.  Each section is a function returning table rows, so a
ROS end-to-end section can be added next to ``core_section``.
Prints a markdown table and writes bench/results/swarm.md.
"""

from __future__ import annotations

import argparse
import random
import time
from pathlib import Path

from orienter_nodes.swarm.goals import band_goal
from orienter_nodes.swarm.simulate import simulate

RESULTS = Path(__file__).resolve().parent / 'results' / 'swarm.md'
DEFAULT_SIZES = [10, 30, 100, 300, 1000, 3000, 10000]
ACCEPTANCE_N = 1000
ACCEPTANCE_SECONDS = 30.0
HEADER = ['section', 'n', 'outcome', 'rounds', 'moves', 'violations', 'wall time (s)',
          'rounds/s', 'time ratio to previous n']


def core_section(sizes: list[int], time_limit: float, seed: int) -> list[list]:
    """Run the core simulation for each size until ``time_limit`` seconds have been used."""
    rows, spent, previous = [], 0.0, None
    rng = random.Random(seed)
    for n in sizes:
        remaining = time_limit - spent
        if remaining <= 0:
            rows.append(['core', n, f'skipped: time limit {time_limit:g} s used', '', '', '', '',
                         '', ''])
            continue
        goal = band_goal(n, rng)
        start = time.perf_counter()

        def progress(report, world, start=start, remaining=remaining):
            if time.perf_counter() - start > remaining:
                raise TimeoutError
        try:
            result = simulate(goal, progress=progress)
        except TimeoutError:
            elapsed = time.perf_counter() - start
            spent += elapsed
            rows.append(['core', n, 'stopped at the time limit', '', '', '', f'{elapsed:.2f}',
                         '', ''])
            continue
        elapsed = time.perf_counter() - start
        spent += elapsed
        ratio = f'{elapsed / previous:.1f}' if previous else ''
        previous = elapsed
        rows.append(['core', n, result.outcome, result.rounds, result.moves, result.violations,
                     f'{elapsed:.2f}', f'{result.rounds / elapsed:.0f}', ratio])
    return rows


def table(rows: list[list]) -> str:
    """Markdown table."""
    lines = ['| ' + ' | '.join(HEADER) + ' |', '|' + '---|' * len(HEADER)]
    lines += ['| ' + ' | '.join(str(v) for v in row) + ' |' for row in rows]
    return '\n'.join(lines)


def acceptance(rows: list[list]) -> str:
    """Verdict on the core acceptance criterion."""
    for row in rows:
        if row[0] == 'core' and row[1] == ACCEPTANCE_N and row[2] == 'complete':
            ok = float(row[6]) < ACCEPTANCE_SECONDS and row[5] == 0
            return (f'Acceptance (core, n = {ACCEPTANCE_N} in < {ACCEPTANCE_SECONDS:g} s, '
                    f'0 violations): {"PASS" if ok else "FAIL"} ({row[6]} s)')
    return f'Acceptance (core, n = {ACCEPTANCE_N}): not run to completion'


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+', default=DEFAULT_SIZES,
                        help='module counts (default: 10 30 100 300 1000 3000 10000)')
    parser.add_argument('--time-limit', type=float, default=600.0,
                        help='total seconds for the core section (default 600)')
    parser.add_argument('--seed', type=int, default=1, help='random seed of the goals')
    parser.add_argument('--output', type=Path, default=RESULTS, help='markdown output file')
    args = parser.parse_args()
    rows = core_section(args.sizes, args.time_limit, args.seed)
    text = ('# Swarm benchmark\n\nCore: ROS-free simulation, band goals (NE/SE substrate path '
            'with runs of up to 3 cells above and below).\n\n' + table(rows) + '\n\n'
            + acceptance(rows) + '\n')
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text)


if __name__ == '__main__':
    main()
