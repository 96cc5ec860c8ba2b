"""The look-ahead substrate-path heuristics (the NE/SE choice of Find Path, Walter-Welch-Amato
Sec. V-B): valid paths, the bound each one guarantees against its base heuristic, and clean
reconfigurations."""

import pickle
import random
import subprocess
import sys

import pytest

from orienter_nodes.swarm.admissibility import (check_admissible, definition3_violation,
                                                 goal_columns)
from orienter_nodes.swarm.controller import goal_ordering
from orienter_nodes.swarm.fast_engine import simulate_fast
from orienter_nodes.swarm.goals import band_goal
from orienter_nodes.swarm.heuristics import (HEURISTICS, LOOKAHEAD_BASE, get_heuristic,
                                             heuristic_names, list_sizes)

from support import admissible_random_goals, bench_module, REPO_ROOT

LOOKAHEAD = ('lookahead_balance', 'lookahead_shortest', 'lookahead_longest')


def _goals(seed, count, sizes):
    rng = random.Random(seed)
    goals = list(admissible_random_goals(rng, count, sizes))
    goals += [band_goal(n, rng) for n in (30, 90, 250)]
    return goals


def test_lookahead_heuristics_are_registered_and_listed():
    for name in LOOKAHEAD:
        assert HEURISTICS[name] is get_heuristic(name)
        assert name in heuristic_names()


def test_list_sizes_match_the_goal_ordering():
    for goal in _goals(4, 100, (3, 60)):
        for name in HEURISTICS:
            path = check_admissible(goal, len(goal), name).path
            ordering = goal_ordering(goal, name)
            assert list_sizes(path, goal_columns(goal)) == (len(ordering.north),
                                                            len(ordering.south))


def test_lookahead_paths_are_admissible_and_never_worse_than_their_base():
    """Each choice compares the two finished paths, one of which is the base heuristic's finish
    from there, so the criterion never gets worse than the base heuristic's path."""
    differ = 0
    for goal in _goals(11, 300, (5, 70)):
        n = len(goal)
        columns = goal_columns(goal)
        paths = {name: check_admissible(goal, n, name).path
                 for name in LOOKAHEAD + (LOOKAHEAD_BASE,)}
        for name, path in paths.items():
            assert path and definition3_violation(path, goal, n) is None, (sorted(goal), name)
        base = paths[LOOKAHEAD_BASE]
        imbalance = {k: abs(a - b) for k, (a, b) in
                     ((k, list_sizes(p, columns)) for k, p in paths.items())}
        assert imbalance['lookahead_balance'] <= imbalance[LOOKAHEAD_BASE]
        assert len(paths['lookahead_shortest']) <= len(base) <= len(paths['lookahead_longest'])
        differ += len(set(paths.values())) > 1
    assert differ > 30        # the look-ahead really chooses differently on many goals


@pytest.mark.parametrize('name', LOOKAHEAD)
def test_runs_with_lookahead_heuristics_complete_without_violations(name):
    for goal in _goals(23, 40, (5, 80)):
        result = simulate_fast(goal, name, record=True)
        assert result.complete and result.violations == 0 and not result.stalled, result.outcome
        assert set(result.frames[-1]) == set(goal)


POOLED_STUDY = '''
import pickle, sys
sys.path.insert(0, 'test')
from support import bench_module
results = bench_module('swarm_heuristics').study([9, 16], 30, 3, 100_000, workers=2,
                                                 log=lambda text: None)
sys.stdout.buffer.write(pickle.dumps([(r.size, r.drawn, [(g.goal, g.rounds, g.moves)
                                                         for g in r.goals]) for r in results]))
'''
"""The study with its pool of two processes, run as the benchmark runs: in a process of its own.
Forked from this test process (DDS threads of earlier modules, pytest-xdist's I/O thread), a
pool worker can inherit a lock held at fork time and hang."""


@pytest.mark.slow
def test_the_study_is_paired_deterministic_and_simulates_each_distinct_path_once():
    bench = bench_module('swarm_heuristics')
    inline = bench.study([9, 16], 30, 3, 100_000, workers=1, log=lambda text: None)
    run = subprocess.run([sys.executable, '-c', POOLED_STUDY], cwd=REPO_ROOT,
                         capture_output=True, timeout=300)
    assert run.returncode == 0, run.stderr.decode()[-2000:]
    pooled = pickle.loads(run.stdout)
    assert [(r.size, r.drawn) for r in inline] == [(size, drawn) for size, drawn, _ in pooled]
    for a, (_, _, b) in zip(inline, pooled):
        assert len(a.goals) == 30
        assert [(g.goal, g.rounds, g.moves) for g in a.goals] == b
        for runs in a.goals[:10]:
            assert check_admissible(runs.goal, len(runs.goal)).admissible
            for name in HEURISTICS:
                result = simulate_fast(runs.goal, name)
                assert (runs.rounds[name], runs.moves[name]) == (result.rounds, result.moves)
                assert runs.clean[name]
        best = bench.winner(a)
        assert a.values('rounds', best).mean() == min(a.values('rounds', h).mean()
                                                      for h in HEURISTICS)
    text = bench.summary(inline)
    assert f'**{bench.winner(inline[1])}** wins' in text
