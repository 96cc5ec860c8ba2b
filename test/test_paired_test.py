"""The benchmarks' Wilcoxon signed-rank test (``bench/paired_test.py``) against brute force."""

import itertools
import random

import numpy as np

from support import bench_module

paired = bench_module('paired_test')


def _brute_force_p(differences):
    """Two-sided p over all 2^k sign assignments of the ranks of the non-zero differences."""
    d = np.array([x for x in differences if x != 0], dtype=float)
    ranks = paired.average_ranks(np.abs(d))
    mean = ranks.sum() / 2
    observed = abs(ranks[d > 0].sum() - mean)
    hits = sum(abs(sum(r for r, s in zip(ranks, signs) if s) - mean) >= observed - 1e-9
               for signs in itertools.product((0, 1), repeat=len(d)))
    return hits / 2 ** len(d)


def test_average_ranks_share_ties():
    ranks = paired.average_ranks(np.array([3.0, 1.0, 3.0, 2.0, 3.0]))
    assert list(ranks) == [4.0, 1.0, 4.0, 2.0, 4.0]


def test_exact_p_value_equals_enumeration_with_ties_and_zeros():
    rng = random.Random(5)
    for _ in range(40):
        k = rng.randint(1, 12)
        diff = [rng.choice((-3, -2, -1, 0, 1, 1, 2, 4)) for _ in range(k)]
        result = paired.wilcoxon_signed_rank(diff)
        assert result.exact
        assert abs(result.p_value - _brute_force_p(diff)) < 1e-12, diff


def test_normal_approximation_meets_the_exact_value_at_the_limit():
    rng = np.random.default_rng(9)
    for shift in (0.0, 0.3, 0.6):
        diff = rng.normal(shift, 1.0, paired.EXACT_LIMIT + 1)
        approx = paired.wilcoxon_signed_rank(diff)
        assert not approx.exact
        ranks = paired.average_ranks(np.abs(diff))
        exact = paired.exact_p_value(ranks, approx.w_plus)
        assert abs(approx.p_value - exact) < 0.01


def test_a_shift_is_detected_and_symmetric_noise_is_not():
    rng = np.random.default_rng(1)
    assert paired.wilcoxon_signed_rank(rng.normal(0.5, 1.0, 400)).p_value < 1e-6
    p_values = [paired.wilcoxon_signed_rank(rng.normal(0.0, 1.0, 200)).p_value
                for _ in range(200)]
    assert 0.02 < np.mean(np.array(p_values) < 0.05) < 0.09      # about 5 % false alarms
    assert paired.wilcoxon_signed_rank([0, 0, 0]).p_value == 1.0
