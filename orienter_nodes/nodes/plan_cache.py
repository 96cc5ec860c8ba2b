"""A plan cache bounded in entries and in bytes, keyed by a digest of the request's numbers.

A feeding cell asks for the same part types over and over, so a service keeps the plans it
made.  Keying them by the request's coordinates themselves would keep every outline alive (an
outline of 10^5 points is 6 MB of Python floats), so the key is a 16-byte BLAKE2b digest of the
coordinates' float32 bytes (what ``geometry_msgs/Point32`` carries, exactly) and of the other
numbers the plan depends on.  Entries go least recently used first, whenever there are more
than ``max_entries`` or their accounted size (``deep_size`` of key and value, plus the table's
own per-entry overhead) exceeds ``max_bytes``.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, fields, is_dataclass
import hashlib
import struct
import sys
from typing import Any, Hashable

import numpy as np

ENTRY_OVERHEAD = 120
"""Bytes an entry costs the table itself (an ordered-dict node and its hash slot, CPython)."""


@dataclass(frozen=True)
class CacheInfo:
    """Counters of a ``PlanCache``: lookups answered and not, entries and their bytes."""

    hits: int
    misses: int
    currsize: int
    nbytes: int
    max_entries: int
    max_bytes: int


def digest(coordinates, *numbers: float) -> bytes:
    """16-byte key of ``coordinates`` (an array of any shape, taken as float32: exact for what
    a ``geometry_msgs/Point32`` carries) and further float64 ``numbers``."""
    values = np.ascontiguousarray(coordinates, dtype=np.float32)
    h = hashlib.blake2b(digest_size=16)
    h.update(struct.pack(f'<{values.ndim}q', *values.shape))
    h.update(values.tobytes())
    h.update(struct.pack(f'<{len(numbers)}d', *numbers))
    return h.digest()


LEAF_TYPES = frozenset((float, int, bool, str, bytes, type(None)))
"""Types that hold no other objects: counted at every occurrence (a number shared by two
places is counted twice, which only overstates the bytes), without the bookkeeping of
containers; a plan is mostly floats."""


def deep_size(value: Any) -> int:
    """Bytes held by ``value``: ``sys.getsizeof`` of it and of everything it contains (tuples,
    lists, dicts, dataclass fields, numpy arrays' buffers), each container counted once, each
    leaf (``LEAF_TYPES``) wherever it occurs."""
    seen: set[int] = set()
    total = 0
    stack = [value]
    while stack:
        item = stack.pop()
        if type(item) in LEAF_TYPES:
            total += sys.getsizeof(item)
            continue
        if id(item) in seen:
            continue
        seen.add(id(item))
        total += sys.getsizeof(item)
        if isinstance(item, (tuple, list, set, frozenset)):
            stack.extend(item)
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif is_dataclass(item) and not isinstance(item, type):
            stack.extend(getattr(item, f.name) for f in fields(item))
    return total


class PlanCache:
    """Least-recently-used map from a digest (``digest``) to a plan; ``get`` counts hits and
    misses, ``put`` stores a value unless it alone is over ``max_bytes`` (0 entries or 0 bytes
    disable the cache)."""

    def __init__(self, max_entries: int, max_bytes: int) -> None:
        self.max_entries = int(max_entries)
        self.max_bytes = int(max_bytes)
        self._entries: OrderedDict[Hashable, tuple[Any, int]] = OrderedDict()
        self.nbytes = 0
        self.hits = 0
        self.misses = 0

    def get(self, key: Hashable) -> Any | None:
        """The value stored under ``key`` (now the most recently used), or None."""
        entry = self._entries.get(key)
        if entry is None:
            self.misses += 1
            return None
        self.hits += 1
        self._entries.move_to_end(key)
        return entry[0]

    def put(self, key: Hashable, value: Any) -> None:
        """Store ``value`` under ``key``, then drop the least recently used beyond the bounds."""
        if self.max_entries < 1:
            return
        size = deep_size(key) + deep_size(value) + ENTRY_OVERHEAD
        if size > self.max_bytes:
            return
        old = self._entries.pop(key, None)
        if old is not None:
            self.nbytes -= old[1]
        self._entries[key] = (value, size)
        self.nbytes += size
        while len(self._entries) > self.max_entries or self.nbytes > self.max_bytes:
            _, (_, dropped) = self._entries.popitem(last=False)
            self.nbytes -= dropped

    def __len__(self) -> int:
        return len(self._entries)

    def cache_info(self) -> CacheInfo:
        """Hits, misses, entries and accounted bytes, with the two bounds."""
        return CacheInfo(self.hits, self.misses, len(self._entries), self.nbytes,
                         self.max_entries, self.max_bytes)
