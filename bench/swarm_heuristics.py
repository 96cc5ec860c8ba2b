#!/usr/bin/env python3
"""Heuristics study of this project (the paper's simulation results, Walter-Welch-Amato Sec. VII,
are not in the copy this project works from).

Rounds and moves of the reconfiguration (fast core engine) per substrate-path heuristic over the
same random admissible goals: ``random_goal`` conditioned on admissibility by rejection sampling,
so the goals of one size follow one distribution whatever the heuristics.  Per size and heuristic
it reports the mean and 95th percentile of rounds and moves and the failures (incomplete runs or
violations); it compares every heuristic with the default ``prefer_se`` and with the size's
winner (lowest mean rounds) by the paired Wilcoxon signed-rank test over the same goals.

The defaults are the full study: 1,000 goals for each n in 10 20 40 80 160.  Admissible goals
get rare as n grows (about 1 random goal in 970 at n = 160), so sampling dominates; goals are
drawn and run in chunks on ``--workers`` processes, each chunk seeded by (seed, n, chunk) so the
result does not depend on the number of workers, and a size's draws stop at ``--max-tries``.
``--goals``/``--sizes`` run a smaller study; the results file says what was run.
Progress goes to stderr; the markdown goes to stdout and ``--output``.

A run depends on the heuristic only through the substrate path it makes Find Path return (the
modules' goal lists follow from the path), so each goal is simulated once per distinct path.
"""

from __future__ import annotations

import argparse
import multiprocessing
import random
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

BENCH = Path(__file__).resolve().parent
sys.path[:0] = [str(BENCH), str(BENCH.parent)]       # its helper scripts, then the package

from paired_test import wilcoxon_signed_rank  # noqa: E402  (bench/ is the script's directory)

from orienter_nodes.swarm.admissibility import direct_edges, find_path, goal_columns  # noqa: E402
from orienter_nodes.swarm.fast_engine import simulate_fast  # noqa: E402
from orienter_nodes.swarm.goals import random_goal  # noqa: E402
from orienter_nodes.swarm.heuristics import (DEFAULT_HEURISTIC, HEURISTICS,  # noqa: E402
                                             heuristic_names)

RESULTS = BENCH / 'results' / 'swarm_heuristics.md'
SIZES = [10, 20, 40, 80, 160]
GOALS = 1000
CHUNK = 25
"""Goals per work unit."""
MAX_TRIES = 3_000_000
"""Random goals drawn per size at most (about 970,000 gave 1,000 admissible ones at n = 160)."""
SIGNIFICANCE = 0.05


@dataclass
class GoalRuns:
    """One goal's outcome per heuristic: rounds, moves, and whether the run was clean."""

    goal: frozenset
    rounds: dict[str, int] = field(default_factory=dict)
    moves: dict[str, int] = field(default_factory=dict)
    clean: dict[str, bool] = field(default_factory=dict)
    distinct_paths: int = 0


def admissible(goal: frozenset) -> bool:
    """Admissibility of a ``random_goal`` (valid and connected by construction, so the check's
    input validation is skipped): Find Path succeeds iff the goal is admissible (Thms 1-2)."""
    columns = goal_columns(goal)
    return isinstance(columns, dict) and find_path(direct_edges(goal, columns)).admissible


def run_goal(goal: frozenset) -> GoalRuns:
    """Every heuristic on ``goal``; one simulation per distinct substrate path."""
    runs = GoalRuns(goal)
    by_path: dict[tuple, object] = {}
    columns = goal_columns(goal)
    graph = direct_edges(goal, columns)
    for name in HEURISTICS:
        path = find_path(graph, name).path
        if path not in by_path:
            by_path[path] = simulate_fast(goal, name)
        result = by_path[path]
        runs.rounds[name], runs.moves[name] = result.rounds, result.moves
        runs.clean[name] = result.complete and result.violations == 0
    runs.distinct_paths = len(by_path)
    return runs


def run_chunk(task: tuple[int, int, int, int, int]) -> tuple[int, int, int, list[GoalRuns]]:
    """Draw up to ``count`` admissible goals of ``size`` in at most ``tries`` draws; run them."""
    seed, size, chunk, count, tries = task
    rng = random.Random(f'{seed}-{size}-{chunk}')
    goals, drawn = [], 0
    while len(goals) < count and drawn < tries:
        drawn += 1
        goal = random_goal(size, rng)
        if admissible(goal):
            goals.append(goal)
    return size, chunk, drawn, [run_goal(g) for g in goals]


@dataclass
class SizeResult:
    """All goals of one size, in chunk order, and how many random goals were drawn."""

    size: int
    drawn: int = 0
    goals: list[GoalRuns] = field(default_factory=list)

    def values(self, metric: str, name: str) -> np.ndarray:
        """``metric`` ('rounds' or 'moves') of heuristic ``name`` over the goals."""
        return np.array([getattr(g, metric)[name] for g in self.goals], dtype=float)


def study(sizes: list[int], goals: int, seed: int, max_tries: int, workers: int,
          log=lambda text: print(text, file=sys.stderr, flush=True),
          time_limit: float | None = None) -> list[SizeResult]:
    """Run the study; ``log`` gets a progress line per finished chunk.  After ``time_limit``
    seconds the chunks still running are abandoned and the finished ones are returned (each
    chunk is an independent sample, so what is returned is still paired and unbiased)."""
    tasks = []
    for size in sizes:
        chunks = -(-goals // CHUNK)
        for chunk in range(chunks):
            count = min(CHUNK, goals - chunk * CHUNK)
            tasks.append((seed, size, chunk, count, max(1, max_tries * count // goals)))
    parts: dict[tuple[int, int], tuple[int, list[GoalRuns]]] = {}
    start = time.perf_counter()
    with multiprocessing.Pool(workers) if workers > 1 else _Inline() as pool:
        for size, chunk, drawn, runs in pool.imap_unordered(run_chunk, tasks):
            parts[(size, chunk)] = (drawn, runs)
            done = sum(len(r) for (s, _), (_, r) in parts.items() if s == size)
            log(f'[{time.perf_counter() - start:7.1f} s] n={size}: chunk {chunk} done, '
                f'{done} goals so far ({len(parts)}/{len(tasks)} chunks)')
            if time_limit is not None and time.perf_counter() - start > time_limit:
                log(f'time limit of {time_limit:.0f} s reached: {len(tasks) - len(parts)} '
                    'chunks abandoned')
                break
    results = []
    for size in sizes:
        result = SizeResult(size)
        for key in sorted(k for k in parts if k[0] == size):
            drawn, runs = parts[key]
            result.drawn += drawn
            result.goals.extend(runs)
        results.append(result)
    return results


class _Inline:
    """``multiprocessing.Pool``'s ``imap_unordered`` in this process (``--workers 1``)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False

    @staticmethod
    def imap_unordered(function, tasks):
        return map(function, tasks)


def winner(result: SizeResult) -> str:
    """The heuristic with the lowest mean rounds (then moves; then registry order)."""
    return min(HEURISTICS, key=lambda h: (result.values('rounds', h).mean(),
                                          result.values('moves', h).mean()))


def comparison(result: SizeResult, name: str, other: str, metric: str = 'rounds'):
    """Mean paired difference (name - other), goals that differ and the Wilcoxon p-value."""
    diff = result.values(metric, name) - result.values(metric, other)
    return diff.mean(), int(np.count_nonzero(diff)), wilcoxon_signed_rank(diff).p_value


def table(results: list[SizeResult]) -> str:
    """Markdown table: one row per (n, heuristic)."""
    lines = ['| n | heuristic | goals | rounds mean | rounds p95 | moves mean | moves p95 | '
             f'rounds - {DEFAULT_HEURISTIC} (mean) | goals differing | p (Wilcoxon, rounds) | '
             'failures |', '|---|---|---|---|---|---|---|---|---|---|---|']
    for result in results:
        if not result.goals:
            continue
        for name in HEURISTICS:
            rounds, moves = result.values('rounds', name), result.values('moves', name)
            delta, differ, p = comparison(result, name, DEFAULT_HEURISTIC)
            failures = sum(not g.clean[name] for g in result.goals)
            lines.append(
                f'| {result.size} | {name} | {len(result.goals)} | {rounds.mean():.2f} | '
                f'{np.percentile(rounds, 95):.1f} | {moves.mean():.1f} | '
                f'{np.percentile(moves, 95):.1f} | {delta:+.2f} | {differ} | {p:.2g} | '
                f'{failures} |')
    return '\n'.join(lines)


def summary(results: list[SizeResult]) -> str:
    """Per size: the winner, its margin over the default and the runner-up, significance."""
    lines = []
    for result in results:
        if not result.goals:
            lines.append(f'* n = {result.size}: ' + (f'no admissible goal in {result.drawn} draws.'
                                                     if result.drawn else 'not run.'))
            continue
        best = winner(result)
        means = {h: result.values('rounds', h).mean() for h in HEURISTICS}
        runner_up = min((h for h in HEURISTICS if h != best), key=means.get)
        parts = []
        for other in dict.fromkeys((DEFAULT_HEURISTIC, runner_up)):
            if other == best:
                continue
            delta, differ, p = comparison(result, best, other)
            moves_delta, _, moves_p = comparison(result, best, other, 'moves')
            verdict = 'significant' if p < SIGNIFICANCE else 'not significant'
            parts.append(f'{delta:+.2f} rounds ({100 * delta / means[other]:+.2f} %) and '
                         f'{moves_delta:+.1f} moves against {other} ({differ} of '
                         f'{len(result.goals)} goals differ; Wilcoxon p = {p:.2g} for rounds, '
                         f'{moves_p:.2g} for moves: {verdict} at {SIGNIFICANCE})')
        lines.append(f'* n = {result.size}: **{best}** wins with {means[best]:.2f} mean rounds'
                     + ('; ' + '; '.join(parts) if parts else '') + '.')
    return '\n'.join(lines)


def _sizes_text(sizes: list[int]) -> str:
    return 'n = ' + ', '.join(map(str, sizes)) if sizes else 'no size'


def conclusion(results: list[SizeResult]) -> str:
    """Across sizes: who wins where, the overall winner's gain over the default and whether it is
    significant (Bonferroni over the comparisons with the default at a size), the loser, and how
    far apart the heuristics' moves are."""
    results = [r for r in results if r.goals]
    if not results:
        return 'No size has admissible goals.'
    winners = {r.size: winner(r) for r in results}
    wins = {h: [n for n, w in winners.items() if w == h] for h in HEURISTICS}
    lines = ['* Fewest mean rounds: ' + '; '.join(
        f'{h} at {_sizes_text(sizes)}' for h, sizes in wins.items() if sizes) + '.']
    overall = max(HEURISTICS, key=lambda h: len(wins[h]))
    threshold = SIGNIFICANCE / (len(HEURISTICS) - 1)
    if overall != DEFAULT_HEURISTIC:
        gains, significant, not_significant = [], [], []
        for r in results:
            delta, _, p = comparison(r, overall, DEFAULT_HEURISTIC)
            gains.append(f'{100 * delta / r.values("rounds", DEFAULT_HEURISTIC).mean():+.2f} % '
                         f'at n = {r.size} (p = {p:.2g})')
            (significant if p < threshold and delta < 0 else not_significant).append(r.size)
        lines.append(f'* {overall} against the default {DEFAULT_HEURISTIC}, mean rounds: '
                     + ', '.join(gains) + f'. Significantly fewer (p < {threshold:.3g}, '
                     f'Bonferroni over {len(HEURISTICS) - 1} comparisons) at '
                     f'{_sizes_text(significant)}'
                     + (f'; not at {_sizes_text(not_significant)}.' if not_significant else '.'))
    losers = {r.size: max(HEURISTICS, key=lambda h: r.values('rounds', h).mean())
              for r in results}
    lines.append('* Most mean rounds: ' + '; '.join(
        f'{h} at {_sizes_text([n for n, l in losers.items() if l == h])}'
        for h in HEURISTICS if h in losers.values()) + '.')
    def spread(metric: str) -> float:
        return 100 * max(max(r.values(metric, h).mean() for h in HEURISTICS) /
                         min(r.values(metric, h).mean() for h in HEURISTICS) - 1 for r in results)
    lines.append('* Between the best and the worst heuristic of a size, mean rounds differ by at '
                 f"most {spread('rounds'):.2f} % and mean moves by at most "
                 f"{spread('moves'):.2f} %.")
    return '\n'.join(lines)


def report(results: list[SizeResult], args) -> str:
    """The results file: what was run, the summary, the table."""
    ran = ', '.join(f'n = {r.size}: {len(r.goals)} goals from {r.drawn} draws'
                    for r in results)
    full = all(len(r.goals) >= GOALS for r in results) and \
        sorted(r.size for r in results) == SIZES
    scope = 'the full study' if full else f'a reduced study (the full one: {GOALS} goals for ' \
        f'each n in {" ".join(map(str, SIZES))}; run without --goals/--sizes/--time-limit)'
    return ('# Substrate-path heuristics (fast core engine)\n\n'
            f'Random admissible goals (`random_goal` + admissibility, rejection sampling), seed '
            f'{args.seed}; every heuristic runs on the same goals. This is {scope}: {ran}. '
            'Each goal is simulated once per distinct substrate path (a run depends on the '
            'heuristic only through it). '
            f'Generated by `bench/swarm_heuristics.py` (`--help`).\n\n'
            '## Conclusion\n\n' + conclusion(results) + '\n\n'
            '## Winner per size (paired over the same goals)\n\n' + summary(results) + '\n\n'
            '## All heuristics\n\n' + table(results) + '\n')


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__, epilog='heuristics compared: '
                                     + heuristic_names(),
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+', default=SIZES,
                        help=f'goal sizes n (default: {" ".join(map(str, SIZES))})')
    parser.add_argument('--goals', type=int, default=GOALS,
                        help=f'admissible goals per size (default {GOALS})')
    parser.add_argument('--seed', type=int, default=7, help='random seed (default 7)')
    parser.add_argument('--max-tries', type=int, default=MAX_TRIES,
                        help=f'random goals drawn per size at most (default {MAX_TRIES})')
    parser.add_argument('--time-limit', type=float, default=None,
                        help='seconds after which the chunks still running are abandoned and '
                        'the finished ones reported (default: none, run everything)')
    parser.add_argument('--workers', type=int, default=2,
                        help='worker processes (default 2; 1 = this process)')
    parser.add_argument('--output', type=Path, default=RESULTS,
                        help='markdown output file (default bench/results/swarm_heuristics.md)')
    args = parser.parse_args()
    if args.goals < 1 or args.workers < 1 or args.max_tries < 1 or min(args.sizes) < 2:
        parser.error('--goals, --workers and --max-tries must be at least 1, sizes at least 2')
    start = time.perf_counter()
    results = study(args.sizes, args.goals, args.seed, args.max_tries, args.workers,
                    time_limit=args.time_limit)
    text = report(results, args)
    text += f'\nWall time {time.perf_counter() - start:.0f} s with {args.workers} workers.\n'
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text)


if __name__ == '__main__':
    main()
