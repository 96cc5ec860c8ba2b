"""Centralized admissibility check (Walter-Welch-Amato Sec. V-B): Direct Edges, IsAdmissible,
Find Path.

Frame (``canonical``, Sec. V-A): the chain I is (0,0)..(0,n-1), c11 = (0,0) is the only cell
shared with the goal G and c10 = (0,1).  Columns C_1..C_m of the paper are the goal cells with
x = 0..m-1; within a column c_(i,1) is the northernmost cell.

* Condition 1 (Sec. V-B): every column must be contiguous (checked in this fixed frame; the
  paper's re-orientation of I is the job of ``placement``).
* Direct Edges (Fig. 8) builds the directed graph H east to west, with line 7 read as x := j-1
  (otherwise line 31 would give the first central cell an S edge, against Observation 3) and c10
  treated as a north-section node of C_1.
* IsAdmissible (Fig. 9) with the label geometry of the lost Fig. 10 as we read it from the
  proofs of Lemma 1 and Theorem 2 (``_LABELS``).
* Find Path (Fig. 11); the remove set applied at line 8 is the one of the tail of the
  vertical edge (Lemma 2), and the NE/SE choice is made by a named heuristic.

A refusal says which case rejected the goal and at which cell (``Refusal``).
``definition3_violation`` is a direct checker of Definition 3 used to validate returned paths.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from orienter_nodes.swarm.canonical import C10, C11, validate_goal
from orienter_nodes.swarm.heuristics import (DEFAULT_HEURISTIC, LOOKAHEAD_BASE, ChoiceContext,
                                             Heuristic, get_heuristic)
from orienter_nodes.swarm.lattice import N, NE, S, SE, Cell, direction_between

#: Offsets of the IsAdmissible labels from the tail u of a candidate vertical edge (Fig. 10).
#: Key = direction of the candidate edge; 'q_edge' = direction of Q's edge that triggers Case 2/3.
_LABELS = {
    N: {'A': (1, 1), 'P': (2, 1), 'B': (2, 0), 'Q': (3, 0), 'C': (3, -1),
        'xyz': ((1, 0), (2, -1), (3, -2)), 'q_edge': S},
    S: {'A': (1, -2), 'P': (2, -3), 'B': (2, -2), 'Q': (3, -3), 'C': (3, -2),
        'xyz': ((1, -1), (2, -1), (3, -1)), 'q_edge': N},
}
#: Definition 3: the x, y, z diagonal of the head c_i of a north / south segment (Fig. 5).
_XYZ_OF_HEAD = {N: ((1, -1), (2, -2), (3, -3)), S: ((1, 0), (2, 0), (3, 0))}
#: Definition 3 looks this many segments past a vertical segment for an opposite one.
OPPOSITE_SEGMENT_GAP = 3

CASES = {
    'condition1': 'a goal column is not contiguous (Condition 1, Section V-B)',
    'case1': 'a goal cell lies on the x, y, z diagonal of a vertical edge (IsAdmissible Case 1)',
    'case2': 'the only way east passes an opposite vertical edge too closely and cell B is '
             'missing (IsAdmissible Case 2)',
    'unmarked': 'Direct Edges left c10 unmarked: no admissible substrate path reaches the '
                'easternmost column',
    'stuck': 'Find Path found no usable directed edge out of a cell',
}


def _add(cell: Cell, offset: Cell) -> Cell:
    return (cell[0] + offset[0], cell[1] + offset[1])


@dataclass(frozen=True)
class Refusal:
    """Why a goal is inadmissible: the case (a key of ``CASES``), where, and the details."""

    case: str
    cell: Cell
    detail: str

    def message(self) -> str:
        """A sentence a person understands."""
        return f'goal is not admissible: {CASES[self.case]}, at cell {self.cell}: {self.detail}'


@dataclass(frozen=True)
class Admissibility:
    """Result of the check: the H path c10, c11, ..., (ends in C_m) or a refusal."""

    admissible: bool
    path: tuple[Cell, ...] = ()
    refusal: Refusal | None = None

    @property
    def substrate(self) -> tuple[Cell, ...]:
        """The substrate-path list p of Sec. VI-A (c10 and c11 excluded)."""
        return self.path[2:]


def goal_columns(goal: frozenset[Cell]) -> dict[int, tuple[int, int]] | Refusal:
    """Return {x: (top y, bottom y)} for every column of ``goal``, or a Condition-1 refusal."""
    by_x: dict[int, list[int]] = {}
    for x, y in goal:
        by_x.setdefault(x, []).append(y)
    columns = {}
    for x in sorted(by_x):
        ys = by_x[x]
        top, bottom = max(ys), min(ys)
        if top - bottom + 1 != len(ys):
            gap = next(y for y in range(top, bottom, -1) if y not in set(ys))
            return Refusal('condition1', (x, gap),
                           f'column x={x} spans y={bottom}..{top} but cell {(x, gap)} is '
                           'not a goal cell')
        columns[x] = (top, bottom)
    return columns


@dataclass
class SubstrateGraph:
    """The directed graph H of Sec. V-B after Direct Edges."""

    goal: frozenset[Cell]
    columns: dict[int, tuple[int, int]]
    onpath: dict[Cell, bool] = field(default_factory=dict)
    edges: dict[Cell, list[int]] = field(default_factory=dict)
    remove: dict[Cell, Cell] = field(default_factory=dict)
    rejections: list[Refusal] = field(default_factory=list)

    @property
    def last_column(self) -> int:
        """x of the easternmost column C_m."""
        return max(self.columns)

    def has_edge(self, cell: Cell, direction: int) -> bool:
        """True when H has an edge directed from ``cell`` in ``direction``."""
        return direction in self.edges.get(cell, ())

    def direct(self, cell: Cell, direction: int) -> None:
        """Mark ``cell`` and direct an edge from it (Direct Edges lines 11-12, 17-18, 25-26)."""
        self.onpath[cell] = True
        self.edges.setdefault(cell, []).append(direction)

    def is_admissible(self, direction: int, tail: Cell) -> bool:
        """IsAdmissible(d, i, j) of Fig. 9 for the candidate edge from ``tail`` in ``direction``.

        ``direction`` N is the paper's d = s (a south-section cell), S is d = n.  Case 1 and
        Case 2 record a ``Refusal``; Case 3 stores P in the remove set of the tail.
        """
        labels = _LABELS[direction]
        goal = self.goal
        for offset in labels['xyz']:
            cell = _add(tail, offset)
            if cell in goal:
                self.rejections.append(Refusal(
                    'case1', tail, f'the {"north" if direction == N else "south"} edge from '
                    f'{tail} has goal cell {cell} on its x, y, z diagonal'))
                return False
        a, c, q = (_add(tail, labels[k]) for k in ('A', 'C', 'Q'))
        if a in goal and c in goal and self.has_edge(q, labels['q_edge']):
            b = _add(tail, labels['B'])
            if b not in goal:
                self.rejections.append(Refusal(
                    'case2', tail, f'A={a} and C={c} are goal cells, Q={q} has the opposite '
                    f'vertical edge and B={b} is not a goal cell'))
                return False
            self.remove[tail] = _add(tail, labels['P'])
        return True


def direct_edges(goal: frozenset[Cell], columns: dict[int, tuple[int, int]]) -> SubstrateGraph:
    """Algorithm Direct Edges (Sec. V-B, Fig. 8) over contiguous columns."""
    graph = SubstrateGraph(goal, columns)
    m = graph.last_column
    for cell in goal:
        graph.onpath[cell] = cell[0] == m
    onpath = graph.onpath
    for x in range(m - 1, min(columns) - 1, -1):
        top, bottom = columns[x]
        east_top, east_bottom = columns[x + 1]
        # A cell (x, y) has an east neighbour iff y lies in [east_bottom, east_top + 1].
        central_top = min(top, east_top + 1)
        central_bottom = max(bottom, east_bottom)
        for y in range(central_top, central_bottom - 1, -1):            # lines 8-22
            cell = (x, y)
            ne, se = (x + 1, y), (x + 1, y - 1)
            if onpath.get(ne) and not graph.has_edge(ne, S):
                graph.direct(cell, NE)
            if onpath.get(se) and not graph.has_edge(se, N):
                graph.direct(cell, SE)
        for y in range(min(top, central_bottom - 1), bottom - 1, -1):     # lines 23-29
            cell = (x, y)
            if onpath.get((x, y + 1)) and graph.is_admissible(N, cell):
                graph.direct(cell, N)
        for y in range(max(bottom, central_top + 1), top + 1):            # lines 30-36
            cell = (x, y)
            if onpath.get((x, y - 1)) and graph.is_admissible(S, cell):
                graph.direct(cell, S)
    # c10 is a north-section node of C_1: the column loop never reaches it, Find Path starts at it.
    if onpath.get(C11) and graph.is_admissible(S, C10):
        graph.direct(C10, S)
    return graph


def _unmarked_refusal(graph: SubstrateGraph) -> Refusal:
    at_c10 = [r for r in graph.rejections if r.cell == C10]
    if at_c10:
        return at_c10[0]
    others = '; '.join(f'{r.case} at {r.cell}' for r in graph.rejections[:3])
    detail = 'c11 has no directed path to the easternmost column'
    if others:
        detail += f' (IsAdmissible rejected: {others})'
    return Refusal('unmarked', C11, detail)


class _PathWalk:
    """Find Path's state (Fig. 11) after some steps: the marks left after the remove sets applied
    so far, the path, the north-minus-south balance of the columns it has left and the y extent
    of its run in the current column.  ``copy`` lets a look-ahead heuristic finish the path from
    a choice without disturbing the walk that asked."""

    def __init__(self, graph: SubstrateGraph, onpath: dict[Cell, bool], path: list[Cell],
                 balance: int, run: tuple[int, int]):
        self.graph, self.onpath, self.path = graph, onpath, path
        self.balance, self.run = balance, run

    def copy(self) -> '_PathWalk':
        """An independent walk in the same state."""
        return _PathWalk(self.graph, dict(self.onpath), list(self.path), self.balance, self.run)

    def east_options(self) -> list[Cell]:
        """The marked NE/SE neighbours the tail has directed edges to (Find Path line 2)."""
        x, y = cell = self.path[-1]
        return [h for h in ((x + 1, y) if d == NE else (x + 1, y - 1)
                            for d in self.graph.edges.get(cell, ()) if d in (NE, SE))
                if self.onpath.get(h)]

    def step_east(self, nxt: Cell) -> None:
        """Append the east neighbour ``nxt`` (lines 3-4); the tail's column is left behind."""
        self.balance = self._balance_at_east_step()
        self.run = (nxt[1], nxt[1])
        self.path.append(nxt)

    def step_vertical(self) -> Refusal | None:
        """Follow the tail's N or S edge (lines 5-9), or say why the walk is stuck."""
        graph, cell = self.graph, self.path[-1]
        x, y = cell
        vertical = [h for h in ((x, y + 1) if d == N else (x, y - 1)
                                for d in graph.edges.get(cell, ()) if d in (N, S))
                    if self.onpath.get(h)]
        if not vertical:
            return Refusal('stuck', cell, f'Find Path reached {cell} and no marked neighbour '
                           'is reachable along a directed edge')
        nxt = vertical[0]
        if cell in graph.remove:                                       # lines 8-9, Lemma 2
            self.onpath[graph.remove[cell]] = False
        self.run = (max(self.run[0], nxt[1]), min(self.run[1], nxt[1]))
        self.path.append(nxt)
        return None

    def finish(self, choose: Heuristic) -> Refusal | None:
        """Walk on until the path enters C_m (the loop of line 1), choosing NE/SE by ``choose``."""
        m = self.graph.last_column
        while self.path[-1][0] < m:
            east = self.east_options()
            if not east:
                refusal = self.step_vertical()
                if refusal is not None:
                    return refusal
                continue
            nxt = east[0]
            if len(east) == 2:
                nxt = choose(east[0], east[1], ChoiceContext(
                    self.graph.columns, self.path, self._balance_at_east_step(),
                    self._completion))
            self.step_east(nxt)
        return None

    def _balance_at_east_step(self) -> int:
        """The balance once the tail's column is left: its goal cells above the run count as
        north, those below as south."""
        top, bottom = self.graph.columns[self.path[-1][0]]
        return self.balance + (top - self.run[0]) - (self.run[1] - bottom)

    def _completion(self, option: Cell) -> tuple[Cell, ...] | None:
        """The path Find Path returns if it takes ``option`` now and LOOKAHEAD_BASE after."""
        walk = self.copy()
        walk.step_east(option)
        if walk.finish(get_heuristic(LOOKAHEAD_BASE)) is not None:
            return None
        return tuple(walk.path)


def find_path(graph: SubstrateGraph, heuristic: str = DEFAULT_HEURISTIC) -> Admissibility:
    """Algorithm Find Path (Sec. V-B, Fig. 11) on a graph built by ``direct_edges``."""
    choose = get_heuristic(heuristic)
    if not graph.onpath.get(C10):
        return Admissibility(False, refusal=_unmarked_refusal(graph))
    onpath = dict(graph.onpath)
    if C10 in graph.remove:
        onpath[graph.remove[C10]] = False
    # The path only moves N, S or east, so its cells in the current column are its tail: their
    # y extent is kept as it grows instead of being read off the whole path at every east step.
    walk = _PathWalk(graph, onpath, [C10, C11], 0, (C10[1], C11[1]))
    refusal = walk.finish(choose)
    if refusal is not None:
        return Admissibility(False, refusal=refusal)
    return Admissibility(True, path=tuple(walk.path))


def check_admissible(goal, n: int | None = None,
                     heuristic: str = DEFAULT_HEURISTIC) -> Admissibility:
    """Validate ``goal`` (canonical frame, see ``canonical.validate_goal``) and run the check.

    Raises InputError for malformed input (duplicates, wrong size, disconnected, overlap with the
    chain); returns an ``Admissibility`` with a ``Refusal`` for a well-formed inadmissible goal.
    """
    cells = validate_goal(goal, n)
    columns = goal_columns(cells)
    if isinstance(columns, Refusal):
        return Admissibility(False, refusal=columns)
    return find_path(direct_edges(cells, columns), heuristic)


def definition3_violation(path, goal, n: int) -> str | None:
    """Check Definitions 1 and 3 (Sec. V-A) for an H path c10, c11, ... ; None if admissible.

    The chain cells (0, n-1)..(0, 2) are prepended so the path begins with I from north to south.
    Vertical segments need their x, y, z cells free of goal cells and no opposite vertical segment
    among the next ``OPPOSITE_SEGMENT_GAP`` segments starting after their head.
    """
    goal = frozenset(goal)
    path = tuple(path)
    if path[:2] != (C10, C11):
        return 'the path must start c10, c11'
    cells = [(0, y) for y in range(n - 1, 1, -1)] + list(path)
    if len(set(cells)) != len(cells):
        return 'the path revisits a cell'
    if any(c not in goal for c in path[1:]):
        return 'a cell after c10 is not a goal cell'
    if path[-1][0] != max(x for x, _ in goal):
        return 'the path does not end in the easternmost column'
    steps = []
    for a, b in zip(cells, cells[1:]):
        step = direction_between(a, b)
        if step not in (N, S, NE, SE):
            return f'step {a} -> {b} is not to an adjacent N, S, NE or SE cell'
        steps.append(step)
    for i, step in enumerate(steps):
        if step not in (N, S):
            continue
        head = cells[i + 1]
        for offset in _XYZ_OF_HEAD[step]:
            if _add(head, offset) in goal:
                return f'vertical segment into {head} has goal cell {_add(head, offset)} at x/y/z'
        opposite = S if step == N else N
        if opposite in steps[i + 2:i + 2 + OPPOSITE_SEGMENT_GAP]:
            return f'vertical segment into {head} is followed too closely by an opposite one'
    return None


__all__ = ['Admissibility', 'CASES', 'C10', 'C11', 'Refusal', 'SubstrateGraph',
           'check_admissible', 'definition3_violation', 'direct_edges', 'find_path',
           'goal_columns']
