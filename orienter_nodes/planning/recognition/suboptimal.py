"""SUBOPTIMAL off-line planner, O(n^2 log n) (Rao 1993, Sec. 2.2.4), with R2 (Sec. 2.2.6).

Each candidate set is split by one grasp at a cutting orientation taken from R(e) of a cutting
edge found at a single vertex (Lemma 8); Lemma 7 guarantees a split.  When every R(e) in the set
is empty (pseudo-twins at their witnesses) the modified algorithm of Sec. 2.2.6 looks for a
two-grasp pair in R2; a set nothing shrinks becomes a leaf.  The dissertation processes sets from
a FIFO queue and stores lists A_v, D_v per vertex; the recursion here visits the same sets and
writes the tree directly (the on-line strategy then walks it, ``online``).

Plan length: at most q grasps per part (q = the largest component of G_eps) when no R2 pair is
needed, at most 2q - 1 otherwise.

Cost: the dissertation's O(n^2 log n) assumes every R(e) is precomputed (Theorem 8).  Here R(e) is
evaluated on demand on the elementary arcs of the set being split (so the cutting orientation is
the middle of an arc on which *every* candidate's outcome is constant, which the tree reports as
its rotation margin): O(p * s log(p * s)) per split of a p-set whose parts have s steps each.
"""

from __future__ import annotations

from orienter_nodes.planning.recognition.moves import (
    Candidates, Move, lemma7_move, two_grasp_moves)
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph


def suboptimal_policy(graph: StableDiameterGraph):
    """The move SUBOPTIMAL makes on each candidate set (None: the set is a leaf)."""

    def policy(state: Candidates) -> Move | None:
        move = lemma7_move(graph, state)
        if move is None:
            move = next(iter(two_grasp_moves(graph, state, first_only=True)), None)
        return move

    return policy
