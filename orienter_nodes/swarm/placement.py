"""Placement normalisation by a lattice symmetry (Walter-Welch-Amato Sec. V-A, WLOG assumptions).

The paper assumes the chain I runs north-south, the goal G lies east of it and the two touch only
at the chain's southernmost cell c11; a differently oriented chain is handled by the authors'
earlier chain-to-chain algorithm [12], which is outside this project.
**Design choice:** a placement that some symmetry of the lattice maps onto the assumed one is
accepted: the 12 point symmetries (rotations by 60 degrees, optionally after the mirror
(x, y) -> (x, -x-y) in axial coordinates) composed with a translation of the touching cell to
(0, 0).
The chain must be straight (any of the three axes), must touch the goal in exactly one cell, and
that cell must be an end of the chain; the rotation takes the chain's direction from that end to
N, and the mirror is used only when the goal lies west of the chain otherwise (a goal entirely
on the chain's line keeps the unmirrored frame).  Anything else is refused with the reason.

Controllers and the world run in the canonical frame; ``Placement`` maps cells, directions and
moves back to the user's frame (a mirror swaps CW and CCW, which ``Move`` does not carry).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.canonical import MAX_LISTED, check_size
from orienter_nodes.swarm.lattice import DIRECTION_COUNT, N, OFFSETS, Cell, neighbour


def _rotate(cell: Cell, turns: int) -> Cell:
    x, y = cell
    for _ in range(turns % DIRECTION_COUNT):
        x, y = -y, x + y          # 60 degrees counter-clockwise (axial)
    return (x, y)


def _mirror(cell: Cell) -> Cell:
    return (cell[0], -cell[0] - cell[1])      # reflection across a horizontal line


@dataclass(frozen=True)
class Placement:
    """canonical = rotate(mirror?(user - origin), turns); ``origin`` is the user-frame c11."""

    origin: Cell
    turns: int
    mirrored: bool

    def to_canonical(self, cell: Cell) -> Cell:
        """Map a user-frame cell to the canonical frame."""
        c = (cell[0] - self.origin[0], cell[1] - self.origin[1])
        return _rotate(_mirror(c) if self.mirrored else c, self.turns)

    def to_user(self, cell: Cell) -> Cell:
        """Map a canonical cell back to the user frame."""
        c = _rotate(cell, -self.turns)
        c = _mirror(c) if self.mirrored else c
        return (c[0] + self.origin[0], c[1] + self.origin[1])

    def direction_to_user(self, direction: int) -> int:
        """Map a canonical direction index to the user frame."""
        offset = _rotate(OFFSETS[direction], -self.turns)
        return OFFSETS.index(_mirror(offset) if self.mirrored else offset)

    def move_to_user(self, move: Move) -> Move:
        """Map a canonical move (module id unchanged) to the user frame."""
        return Move(move.module_id, self.direction_to_user(move.direction),
                    self.to_user(tuple(move.pivot)))


def _is_east(cell: Cell) -> bool:
    return cell[0] > 0 or (cell[0] == 0 and cell[1] <= 0)


def normalise(chain: Iterable[Cell], goal: Iterable[Cell]) -> tuple[Placement, tuple[Cell, ...]]:
    """Find the placement of ``chain`` and ``goal`` and return it with the canonical goal.

    Raises InputError with the reason when no lattice symmetry gives the paper's placement.
    """
    chain_cells = [tuple(c) for c in chain]
    goal_cells = [tuple(c) for c in goal]
    n = check_size(len(chain_cells))
    chain_set = set(chain_cells)
    if len(chain_set) != n:
        raise InputError('the chain lists a cell twice')
    touching = chain_set.intersection(goal_cells)
    if len(touching) != 1:
        what = 'does not touch' if not touching else f'overlaps in {len(touching)} cells'
        raise InputError(f'the goal {what} the chain; it must share exactly one cell, an end '
                         'of the chain')
    end = touching.pop()
    inward = [k for k in range(DIRECTION_COUNT) if neighbour(end, k) in chain_set]
    if len(inward) != 1:
        raise InputError(f'the goal touches the chain at {end}, which is not an end of the chain')
    k = inward[0]
    dx, dy = OFFSETS[k]
    if any((end[0] + j * dx, end[1] + j * dy) not in chain_set for j in range(n)):
        raise InputError('the chain is not straight: its cells must lie in one line of '
                         'consecutive cells along a lattice axis')
    unmirrored = Placement(end, (N - k) % DIRECTION_COUNT, False)
    unmirrored_cells = tuple(unmirrored.to_canonical(c) for c in goal_cells)
    beyond = [u for u, (x, y) in zip(goal_cells, unmirrored_cells) if x == 0 and y > 0]
    if beyond:
        raise InputError(f'goal cells {beyond[:MAX_LISTED]} lie on the line of the chain beyond '
                         'its far end; the goal must lie to one side of the chain')
    sides = []
    mirrored = Placement(end, (N - (5 - k) % DIRECTION_COUNT) % DIRECTION_COUNT, True)
    for placement, canonical in ((unmirrored, unmirrored_cells),
                                 (mirrored, tuple(mirrored.to_canonical(c) for c in goal_cells))):
        west = [u for u, c in zip(goal_cells, canonical) if not _is_east(c)]
        if not west:
            return placement, canonical
        sides.append(west)
    raise InputError(
        'the goal lies on both sides of the chain, so no lattice symmetry places it east of '
        f'the chain: e.g. goal cells {sides[1][:MAX_LISTED]} are on one side and '
        f'{sides[0][:MAX_LISTED]} on the other')
