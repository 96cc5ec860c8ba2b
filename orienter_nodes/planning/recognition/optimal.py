"""OPT_GRASP: the shortest plan over good partitions (Rao 1993, Sec. 2.2.5, Lemma 9, Eq. 2.4).

h(T) = 0 for a set nothing shrinks, else h(T) = min over good partitions T_1..T_l of
1 + max_r h(T_r), where a partition is good iff one grasp generates it, i.e. some elementary arc of
the merged break lists generates it (Corollary to Lemma 9).  The children are the *migrated* sets
(the vertices move with the grasp), memoised by content, so each sub-clique is solved once, as in
the bottom-up table of Fig. 2.8.  Sets no single grasp shrinks fall back to R2 pairs (costing two
grasps), exactly when SUBOPTIMAL does, so h_opt <= h_sub on every set.

Time grows like n^4 2^q (Eq. 2.4); ``max_clique`` bounds q and ``max_states`` the memo.
"""

from __future__ import annotations

from orienter_nodes.errors import InputError
from orienter_nodes.planning.recognition.moves import (
    Candidates, Move, single_moves, two_grasp_moves)
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph

#: Default bound on the largest set of equal stable widths the optimal planner accepts.
OPTIMAL_MAX_CLIQUE = 12
#: Default bound on the number of distinct candidate sets the optimal planner may solve.
OPTIMAL_MAX_STATES = 20000


class OptimalPlanner:
    """Memoised OPT_GRASP; ``policy`` is the argmin move of every set."""

    def __init__(self, graph: StableDiameterGraph, max_clique: int = OPTIMAL_MAX_CLIQUE,
                 max_states: int = OPTIMAL_MAX_STATES) -> None:
        q = max(len(c) for c in graph.components)
        if q > max_clique:
            raise InputError(
                f'the optimal planner is exponential in the largest set of stable orientations '
                f'with equal widths; this part set has {q}, the limit is max_clique={max_clique}. '
                f"Use planner='suboptimal' or raise the limit")
        self.graph = graph
        self.max_states = max_states
        self.memo: dict[Candidates, tuple[int, Move | None]] = {}

    def height(self, state: Candidates) -> int:
        """h(T): grasps the best plan needs after reaching ``state``."""
        if len(state) <= 1:
            return 0
        if state in self.memo:
            return self.memo[state][0]
        if len(self.memo) >= self.max_states:
            raise InputError(
                f'the optimal planner explored max_states={self.max_states} candidate sets '
                f"without finishing; use planner='suboptimal' or raise the limit")
        moves = single_moves(self.graph, state)
        if not moves:
            moves = list(two_grasp_moves(self.graph, state, first_only=False))
        best: tuple[int, float] | None = None
        choice = None
        for m in moves:
            h = m.grasps + max(self.height(g) for g in m.groups)
            key = (h, -min(m.margins))
            if best is None or key < best:
                best, choice = key, m
        self.memo[state] = (0 if best is None else best[0], choice)
        return self.memo[state][0]

    def policy(self, state: Candidates) -> Move | None:
        """The argmin move for ``state`` (None: a leaf)."""
        if len(state) <= 1:
            return None
        self.height(state)
        return self.memo[state][1]
