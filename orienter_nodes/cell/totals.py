"""What a feeding run adds up to: parts fed, delivered, rejected by reason, rate, stage latency."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from orienter_nodes.cell.flow import Stage, TIMED_STAGES


@dataclass(frozen=True)
class FeedTotals:
    """The totals of one run (seconds of wall clock)."""

    fed: int
    delivered: int
    rejected: int
    reasons: dict[str, int] = field(default_factory=dict)
    wall_time: float = 0.0
    parts_per_minute: float = 0.0
    stage_p50: dict[str, float] = field(default_factory=dict)
    stage_p99: dict[str, float] = field(default_factory=dict)

    @property
    def delivered_rate(self) -> float:
        """Share of the parts fed that were delivered (0 when none were fed)."""
        return self.delivered / self.fed if self.fed else 0.0

    def summary(self) -> str:
        """One line for a person."""
        why = ', '.join(f'{n} {r}' for r, n in sorted(self.reasons.items())) or 'none'
        return (f'{self.fed} fed, {self.delivered} delivered ({100 * self.delivered_rate:.1f} %), '
                f'{self.rejected} rejected ({why}); {self.parts_per_minute:.1f} parts/min over '
                f'{self.wall_time:.1f} s')


def feed_totals(reports, wall_time: float) -> FeedTotals:
    """Add up ``PartReport``s (one per part) of a run that took ``wall_time`` s."""
    delivered = sum(r.outcome == Stage.DELIVERED.value for r in reports)
    reasons = Counter(r.reason for r in reports if r.outcome != Stage.DELIVERED.value)
    p50, p99 = {}, {}
    for stage in TIMED_STAGES:
        times = [r.stage_times[stage.value] for r in reports if stage.value in r.stage_times]
        if times:
            p50[stage.value] = float(np.percentile(times, 50))
            p99[stage.value] = float(np.percentile(times, 99))
    return FeedTotals(len(reports), delivered, len(reports) - delivered, dict(reasons),
                      float(wall_time), 60.0 * delivered / wall_time if wall_time > 0 else 0.0,
                      p50, p99)


def progress_line(done: int, delivered: int, target: int, last) -> str:
    """The live line of a run: how far, how many delivered, the last part's outcome."""
    total = f'/{target}' if target else ''
    what = last.outcome + (f' ({last.reason})' if last.reason else '')
    return (f'part {done}{total}: {delivered} delivered, {done - delivered} rejected; '
            f'#{last.part_id} {last.true_name or "?"}: {what}')
