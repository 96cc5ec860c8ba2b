"""Wilcoxon signed-rank test of paired differences (two-sided), for comparing two methods run on
the same inputs (F. Wilcoxon, "Individual comparisons by ranking methods", Biometrics Bulletin 1,
1945).

Zero differences are dropped (Wilcoxon's own treatment), tied magnitudes get their average rank.
With at most ``EXACT_LIMIT`` non-zero differences the p-value is exact: the null distribution of
the positive rank sum over all 2^k sign assignments, counted by dynamic programming on the
doubled (hence integer) ranks, so ties are handled too.  Above it the normal approximation with
the tie-corrected variance and a continuity correction is used.  A helper script of the
benchmarks, not part of the package.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

#: Largest number of non-zero differences for which the p-value is computed exactly.
EXACT_LIMIT = 50


@dataclass(frozen=True)
class SignedRankResult:
    """The test's outcome: non-zero pairs, positive rank sum W+, its null mean, p (two-sided)."""

    pairs: int
    w_plus: float
    null_mean: float
    p_value: float
    exact: bool


def average_ranks(values: np.ndarray) -> np.ndarray:
    """Ranks 1..k of ``values``, ties sharing the average of the ranks they occupy."""
    order = np.argsort(values, kind='stable')
    ranks = np.empty(len(values))
    sorted_values = values[order]
    start = 0
    while start < len(values):
        stop = start
        while stop + 1 < len(values) and sorted_values[stop + 1] == sorted_values[start]:
            stop += 1
        ranks[order[start:stop + 1]] = (start + stop) / 2 + 1
        start = stop + 1
    return ranks


def exact_p_value(ranks: np.ndarray, w_plus: float) -> float:
    """P(|W+ - mean| >= |w_plus - mean|) when every sign is +/- with probability 1/2."""
    doubled = np.rint(2 * ranks).astype(np.int64)
    total = int(doubled.sum())
    counts = np.zeros(total + 1)
    counts[0] = 1.0
    for r in doubled:
        counts[r:] = counts[r:] + counts[:total + 1 - r].copy()
    counts /= counts.sum()
    sums = np.arange(total + 1)
    distance = abs(2 * w_plus - total / 2)
    return float(min(1.0, counts[np.abs(sums - total / 2) >= distance - 1e-9].sum()))


def wilcoxon_signed_rank(differences: Sequence[float]) -> SignedRankResult:
    """Two-sided Wilcoxon signed-rank test that the differences are symmetric about zero."""
    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    k = len(d)
    if k == 0:
        return SignedRankResult(0, 0.0, 0.0, 1.0, True)
    ranks = average_ranks(np.abs(d))
    w_plus = float(ranks[d > 0].sum())
    mean = k * (k + 1) / 4
    if k <= EXACT_LIMIT:
        return SignedRankResult(k, w_plus, mean, exact_p_value(ranks, w_plus), True)
    _, tie_counts = np.unique(np.abs(d), return_counts=True)
    variance = k * (k + 1) * (2 * k + 1) / 24 - float((tie_counts ** 3 - tie_counts).sum()) / 48
    excess = abs(w_plus - mean) - 0.5
    z = max(excess, 0.0) / math.sqrt(variance) if variance > 0 else 0.0
    return SignedRankResult(k, w_plus, mean, math.erfc(z / math.sqrt(2)), False)
