"""Turn a planner's choice of moves into the executable tree (TREE(T) of Sec. 2.2.5)."""

from __future__ import annotations

from typing import Callable, Sequence

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.planning.recognition.moves import Candidates, Move
from orienter_nodes.planning.recognition.sensor import HALF_TURN
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph
from orienter_nodes.planning.recognition.tree import Candidate, RecognitionTree, TreeNode

Policy = Callable[[Candidates], Move | None]


def shortest_rotation(delta: float) -> float:
    """The rotation in [-pi/2, pi/2) equivalent to ``delta`` (grasp outcomes repeat every pi)."""
    return float(wrap_signed(delta, HALF_TURN))


def branch_ranges(graph: StableDiameterGraph, groups: Sequence[Candidates]
                  ) -> list[tuple[float, float]]:
    """Width range [lo, hi) of each group (sorted by width): cut halfway across each gap.

    Groups are single-linkage clusters, so neighbouring groups are at least eps apart and a reading
    whose error is below eps / 2 always lands in the right range; the outer ends also extend
    eps / 2.
    """
    half = graph.resolution / 2
    spans = [(min(graph.width[list(g)]), max(graph.width[list(g)])) for g in groups]
    out = []
    for k, (lo, hi) in enumerate(spans):
        left = lo - half if k == 0 else (spans[k - 1][1] + lo) / 2
        right = hi + half if k == len(spans) - 1 else (hi + spans[k + 1][0]) / 2
        out.append((float(left), float(right)))
    return out


class TreeBuilder:
    """Emit nodes for candidate sets, following ``policy`` until it returns None (a leaf)."""

    def __init__(self, graph: StableDiameterGraph, names: Sequence[str], policy: Policy,
                 leaf_reason: Callable[[Candidates], str]) -> None:
        self.graph = graph
        self.names = list(names)
        self.policy = policy
        self.leaf_reason = leaf_reason
        self.nodes: list[TreeNode] = []

    def candidates(self, state: Sequence[int]) -> list[Candidate]:
        """Part name, orientation and period of each vertex."""
        g = self.graph
        return [Candidate(self.names[g.part[v]], float(g.orientation[v]),
                          float(g.sensors[g.part[v]].period)) for v in state]

    def build(self) -> RecognitionTree:
        """Root = the first, arbitrary grasp; its readings select the components of G_eps."""
        root = self._new(0.0, HALF_TURN / 2, range(self.graph.n_vertices))
        self._branch(root, self.graph.components)
        return RecognitionTree(self.nodes)

    def _new(self, rotate_by: float, margin: float, state: Sequence[int]) -> int:
        self.nodes.append(TreeNode(rotate_by=rotate_by, margin=margin,
                                   candidates=self.candidates(state)))
        return len(self.nodes) - 1

    def _branch(self, index: int, groups: Sequence[Candidates]) -> None:
        for (lo, hi), group in zip(branch_ranges(self.graph, groups), groups):
            self._add_branch(index, lo, hi, self._subtree(group))

    def _add_branch(self, index: int, lo: float, hi: float, child: int) -> None:
        """Give node ``index`` the branch [lo, hi) -> ``child``."""
        node = self.nodes[index]
        node.branch_lo.append(lo)
        node.branch_hi.append(hi)
        node.branch_child.append(child)

    def _subtree(self, state: Candidates) -> int:
        move = self.policy(state) if len(state) > 1 else None
        if move is None:
            index = self._new(0.0, 0.0, state)
            self.nodes[index].reason = self.leaf_reason(state)
            return index
        index = self._new(shortest_rotation(move.rotations[0]), move.margins[0], state)
        if move.via is not None:
            second = self._new(shortest_rotation(move.rotations[1]), move.margins[1], move.via)
            (lo, hi), = branch_ranges(self.graph, [move.via])
            self._add_branch(index, lo, hi, second)
            index_last = second
        else:
            index_last = index
        self._branch(index_last, move.groups)
        return index

