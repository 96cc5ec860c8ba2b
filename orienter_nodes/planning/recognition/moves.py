"""Sensing moves that shrink a candidate set: one grasp (Lemma 7) or two grasps (R2, Sec. 2.2.6).

A *candidate set* is a sorted tuple of vertices of the graph of stable diameters that one width
history cannot tell apart.  A move rotates the gripper (once or twice), squeezes, reads the width
and partitions the migrated candidates by width cluster (Sec. 2.2.4, steps 4-6).  A move is
*useful* when every resulting set is smaller than the one it started from: either a proper split
(a good partition, Sec. 2.2.5) or a migration that merges vertices of one part (the orientation
becomes known without a split).  Rao's planners only use splits; merges are the same bookkeeping
("merge duplicate vertices", Sec. 2.2.4 analysis) turned into progress.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from orienter_nodes.planning.recognition.stable_graph import (
    ElementaryIntervals, StableDiameterGraph)

Candidates = tuple[int, ...]


@dataclass(frozen=True)
class Move:
    """One or two gripper rotations and the candidate sets the last reading can leave."""

    rotations: tuple[float, ...]
    margins: tuple[float, ...]
    groups: tuple[Candidates, ...]
    via: Candidates | None = None

    @property
    def grasps(self) -> int:
        """Number of grasps the move costs."""
        return len(self.rotations)


def partition_at(graph: StableDiameterGraph, ei: ElementaryIntervals, j: int
                 ) -> tuple[Candidates, ...]:
    """Width clusters of the migrated candidates for the middle of arc ``j`` (sorted by width)."""
    moved = np.unique(ei.outcome[:, j])
    return tuple(tuple(g) for g in graph.clusters(moved))


def _useful(groups: tuple[Candidates, ...], size: int) -> bool:
    return max(len(g) for g in groups) < size


def single_moves(graph: StableDiameterGraph, state: Candidates) -> list[Move]:
    """Every distinct useful one-grasp partition of ``state`` with its widest generator.

    Corollary to Lemma 9: a partition is good iff some elementary arc generates it.
    """
    ei = graph.elementary_intervals(state)
    best: dict[tuple[Candidates, ...], int] = {}
    for j in range(ei.lo.size):
        groups = partition_at(graph, ei, j)
        if not _useful(groups, len(state)):
            continue
        k = best.get(groups)
        if k is None or ei.half_width[j] > ei.half_width[k]:
            best[groups] = j
    return [Move((float(ei.mid[j]),), (float(ei.half_width[j]),), g) for g, j in best.items()]


def lemma7_move(graph: StableDiameterGraph, state: Candidates,
                ei: ElementaryIntervals | None = None) -> Move | None:
    """SUBOPTIMAL steps 2-6: a cutting edge at one vertex (Lemma 8), the middle of its R(e).

    The cutting orientation is the middle of the widest elementary arc of the whole set inside
    R(e), so every candidate's outcome is constant within the returned margin.  With eps > 0 the
    guarantee of Lemma 7 can fail (width chains within eps); then the widest useful arc is used.
    """
    ei = graph.elementary_intervals(state) if ei is None else ei
    order = np.argsort(-ei.half_width, kind='stable')
    first = graph.width[ei.outcome[0]]
    for k in range(1, len(state)):
        graph.budget.check()
        cut = np.abs(first - graph.width[ei.outcome[k]]) >= graph.resolution  # R((v, w_k))
        if not np.any(cut):
            continue
        for j in order[cut[order]]:
            groups = partition_at(graph, ei, int(j))
            if _useful(groups, len(state)):
                return Move((float(ei.mid[j]),), (float(ei.half_width[j]),), groups)
        break
    for j in order:
        groups = partition_at(graph, ei, int(j))
        if _useful(groups, len(state)):
            return Move((float(ei.mid[j]),), (float(ei.half_width[j]),), groups)
    return None


def two_grasp_moves(graph: StableDiameterGraph, state: Candidates, first_only: bool
                    ) -> Iterable[Move]:
    """Moves (phi_1, phi_2) in R2 (Sec. 2.2.6) for a set no single grasp shrinks.

    The first grasp's elementary arcs are the edge-migration ranges M(u, w, v, x) of all pairs at
    once; after it the set has migrated to ``via`` (one width cluster, else one grasp would have
    done) and a second grasp from ``via`` must be useful.  Lemma 10 makes any such pair split.
    """
    ei = graph.elementary_intervals(state)
    seen: set[Candidates] = set()
    for j in np.argsort(-ei.half_width, kind='stable'):
        via = tuple(int(x) for x in np.unique(ei.outcome[:, j]))
        if via in seen:
            continue
        seen.add(via)
        seconds = [lemma7_move(graph, via)] if first_only else single_moves(graph, via)
        for m in seconds:
            if m is None or not _useful(m.groups, len(state)):
                continue
            yield Move((float(ei.mid[j]),) + m.rotations,
                       (float(ei.half_width[j]),) + m.margins, m.groups, via=via)
            if first_only:
                return
