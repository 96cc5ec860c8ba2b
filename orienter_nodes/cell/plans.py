"""Plans per part type, and a plan spread over the stations of the pipeline.

The feeder plans each part type once (Rao 1993, Sec. 3.1, Fig. 3.2: the plan is made on-line,
and a cell feeds few types): a catalogue part by its name, a sensed one by ``shape_key``, its
hull's cyclic sequence of edge lengths and turning angles, quantised so that two readings of one
part agree.  ``split_plan`` gives each station a consecutive chunk of the squeezes.
"""

from __future__ import annotations

import math
import threading
from typing import Callable

import numpy as np


def split_plan(gripper_angles, stations: list[int]) -> list[tuple[int, list[float]]]:
    """Consecutive chunks of the plan over the stations, as even as possible, none empty."""
    angles = [float(a) for a in gripper_angles]
    if not angles:
        return []
    k = min(len(stations), len(angles))
    base, extra = divmod(len(angles), k)
    chunks, start = [], 0
    for i in range(k):
        size = base + (i < extra)
        chunks.append((stations[i], angles[start:start + size]))
        start += size
    return chunks


def shape_key(outline: np.ndarray, quantum: float) -> tuple:
    """A key equal for two hulls whose edge lengths agree to ``quantum`` (m) and turning angles
    to ``quantum`` / the mean edge length, whatever their position and orientation."""
    pts = np.asarray(outline, dtype=float)
    edges = np.roll(pts, -1, axis=0) - pts
    lengths = np.hypot(edges[:, 0], edges[:, 1])
    heading = np.arctan2(edges[:, 1], edges[:, 0])
    turns = np.mod(np.roll(heading, -1) - heading, 2 * math.pi)
    scale = quantum / max(float(lengths.mean()), quantum)
    seq = [(int(round(length / quantum)), int(round(turn / scale)))
           for length, turn in zip(lengths, turns)]
    return min(tuple(seq[i:] + seq[:i]) for i in range(len(seq)))


class PlanCache:
    """Plans per part type (name or shape key), thread-safe."""

    def __init__(self) -> None:
        self._plans: dict = {}
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key, make: Callable[[], object]):
        with self._lock:
            plan = self._plans.get(key)
            self.hits += plan is not None
            self.misses += plan is None
        if plan is None:
            plan = make()
            with self._lock:
                self._plans.setdefault(key, plan)
        return plan
