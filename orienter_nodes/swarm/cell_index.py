"""A compact numbering of the lattice cells a run can reach, with their neighbour table.

The fast engine (``fast_engine``) keeps occupancy and goal membership in flat arrays indexed by
cell number instead of dictionaries keyed by cell, so one round is a few array operations.
Memory stays linear in n: only the chain, the goal and the cells within ``margin`` of them
(and of any cell added later) are numbered, never their bounding box.

Number ``size`` is a sentinel standing for every cell outside the index: its neighbours are
itself, so neighbour look-ups never leave the arrays, and callers keep it empty.  ``interior``
says which cells have all six neighbours in the index; a module must be in an interior cell
before it may rotate (its C1, C2 and pivot are neighbours), and ``grown`` adds the
``GROWTH_RINGS`` rings around the ones that are not.
"""

from __future__ import annotations

import numpy as np

from orienter_nodes.swarm.lattice import OFFSETS

#: Rings of cells numbered around the chain and the goal at the start.
DEFAULT_MARGIN = 2
#: Rings numbered around a cell that needs more room.
GROWTH_RINGS = 2
_OFFSETS = np.array(OFFSETS, dtype=np.int64)
#: Cells are packed into one int64 key: (x + _BIAS) * _STRIDE + (y + _BIAS).
_BIAS = 1 << 30
_STRIDE = 1 << 31


_KEY_STEPS = _OFFSETS[:, 0] * _STRIDE + _OFFSETS[:, 1]


def _keys(xy: np.ndarray) -> np.ndarray:
    return (xy[:, 0] + _BIAS) * _STRIDE + (xy[:, 1] + _BIAS)


def _dilated(xy: np.ndarray, rings: int) -> np.ndarray:
    """The cells of ``xy`` and every cell within ``rings`` steps of one, each once, by key."""
    keys = np.unique(_keys(np.asarray(xy, dtype=np.int64).reshape(-1, 2)))
    for _ in range(rings):
        keys = np.unique(np.concatenate([keys, (keys[:, None] + _KEY_STEPS).ravel()]))
    return np.stack([keys // _STRIDE - _BIAS, keys % _STRIDE - _BIAS], axis=1)


class CellIndex:
    """Cells numbered 0..size-1 (sorted by key), plus the sentinel ``size``."""

    def __init__(self, xy, margin: int = DEFAULT_MARGIN) -> None:
        self.xy = _dilated(xy, margin)
        self.size = len(self.xy)
        self._sorted_keys = _keys(self.xy)
        nbr = self.lookup((self.xy[:, None, :] + _OFFSETS[None, :, :]).reshape(-1, 2))
        self.neighbours = np.vstack([nbr.reshape(-1, 6),
                                     np.full((1, 6), self.size, dtype=np.int64)])
        self.interior = np.append((self.neighbours[:-1] < self.size).all(axis=1), False)

    def lookup(self, xy) -> np.ndarray:
        """Numbers of the cells ``xy`` (an (k, 2) array); the sentinel for unknown cells."""
        xy = np.asarray(xy, dtype=np.int64).reshape(-1, 2)
        keys = _keys(xy)
        at = np.searchsorted(self._sorted_keys, keys)
        at = np.minimum(at, self.size - 1)
        return np.where(self._sorted_keys[at] == keys, at, self.size)

    def grown(self, around) -> 'CellIndex':
        """A larger index: these cells and every cell within ``GROWTH_RINGS`` of ``around``."""
        return CellIndex(np.concatenate([self.xy, _dilated(around, GROWTH_RINGS)]), 0)
