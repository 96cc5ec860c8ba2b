"""Executable recognition plan: a decision tree of grasps keyed by jaw-width ranges (Fig. 2.10).

How a user runs it (our convention, see ``sensor``): start at node 0 with the gripper at any angle.
At a node with branches, *rotate the gripper by* ``rotate_by`` (rad, counter-clockwise, relative to
the gripper angle of the previous grasp; the root's 0 means "grasp where you are"), squeeze, read
the jaw width w and follow the branch with ``lo <= w < hi``.  A node without branches is a leaf:
its ``candidates`` name the part (or the indistinguishable parts) and the part's orientation
relative to the gripper *at the last grasp*, phi = psi - beta, known modulo that part's period.
Any rotation within ``rotate_by +- margin`` gives the same outcomes.

The tree serialises to plain lists (a flat node array with child indices) for a ROS message.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Candidate:
    """A state the part can be in: which part, and its orientation modulo ``period``."""

    part: str
    orientation: float
    period: float


@dataclass
class TreeNode:
    """One grasp of the plan, or a leaf when ``branch_child`` is empty."""

    rotate_by: float
    margin: float
    candidates: list[Candidate]
    branch_lo: list[float] = field(default_factory=list)
    branch_hi: list[float] = field(default_factory=list)
    branch_child: list[int] = field(default_factory=list)
    reason: str = ''

    @property
    def is_leaf(self) -> bool:
        """True for a node that ends the plan."""
        return not self.branch_child

    @property
    def parts(self) -> list[str]:
        """Distinct part names among the candidates, in order of appearance."""
        return list(dict.fromkeys(c.part for c in self.candidates))

    def branch_for(self, width: float) -> int | None:
        """Index of the child whose range holds ``width``, or None."""
        for lo, hi, child in zip(self.branch_lo, self.branch_hi, self.branch_child):
            if lo <= width < hi:
                return child
        return None


@dataclass
class RecognitionTree:
    """Flat array of nodes; node 0 is the root."""

    nodes: list[TreeNode]

    def depth(self, index: int = 0) -> int:
        """Largest number of grasps from ``index`` to a leaf."""
        node = self.nodes[index]
        if node.is_leaf:
            return 0
        return 1 + max(self.depth(c) for c in node.branch_child)

    def leaves(self) -> list[int]:
        """Indices of the leaves."""
        return [i for i, n in enumerate(self.nodes) if n.is_leaf]

    def to_plain(self) -> list[dict[str, Any]]:
        """Plain lists and numbers only, one dict per node (``from_plain`` inverts it)."""
        return [{
            'rotate_by': float(n.rotate_by), 'margin': float(n.margin),
            'branch_lo': [float(x) for x in n.branch_lo],
            'branch_hi': [float(x) for x in n.branch_hi],
            'branch_child': [int(x) for x in n.branch_child],
            'parts': [c.part for c in n.candidates],
            'orientations': [float(c.orientation) for c in n.candidates],
            'periods': [float(c.period) for c in n.candidates],
            'reason': n.reason,
        } for n in self.nodes]

    @classmethod
    def from_plain(cls, nodes: list[dict[str, Any]]) -> 'RecognitionTree':
        """Rebuild a tree from ``to_plain`` output."""
        return cls([TreeNode(
            rotate_by=float(d['rotate_by']), margin=float(d['margin']),
            candidates=[Candidate(p, float(o), float(t))
                        for p, o, t in zip(d['parts'], d['orientations'], d['periods'])],
            branch_lo=list(d['branch_lo']), branch_hi=list(d['branch_hi']),
            branch_child=[int(c) for c in d['branch_child']], reason=d.get('reason', ''))
            for d in nodes])

    def describe(self) -> str:
        """Human-readable listing, one node per line."""
        lines = []
        for i, n in enumerate(self.nodes):
            names = ', '.join(f'{c.part}@{c.orientation:.4f}' for c in n.candidates)
            if n.is_leaf:
                lines.append(f'[{i}] leaf: {names}' + (f' ({n.reason})' if n.reason else ''))
            else:
                br = '; '.join(f'[{lo:.6g}, {hi:.6g}) -> {c}' for lo, hi, c in
                               zip(n.branch_lo, n.branch_hi, n.branch_child))
                lines.append(f'[{i}] rotate {n.rotate_by:+.4f} rad (+-{n.margin:.4f}), '
                             f'grasp: {br}')
        return '\n'.join(lines)
