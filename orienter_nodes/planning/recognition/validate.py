"""Validation of a recognition request; every refusal is an InputError a person can act on."""

from __future__ import annotations

import math
from typing import Mapping, Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull

#: Default bound on the number of parts in one request.
MAX_PARTS = 50
#: Default bound on the number of hull edges (faces) of one part.
MAX_FACES = 64
#: Default bound on the hull edges F of all parts of one request together.  A split of a set of
#: q candidates scans q rows of q s elementary arcs (s breaks per candidate), so time and memory
#: grow like F^2 s in the worst case (every stable width within the sensor tolerance of every
#: other): 10 round 64-gons (640 faces) plan in about 2 s and 200 MB at most
#: (bench/results/recognition.md).
MAX_TOTAL_FACES = 640
PLANNERS = ('suboptimal', 'optimal')

PartsArg = Mapping[str, object] | Sequence[tuple[str, object]]


def _pairs(parts: PartsArg) -> list[tuple[object, object]]:
    if isinstance(parts, Mapping):
        return list(parts.items())
    try:
        pairs = [tuple(p) for p in parts]
    except TypeError:
        raise InputError('parts must be a mapping name -> outline or a list of '
                         '(name, outline) pairs') from None
    if any(len(p) != 2 for p in pairs):
        raise InputError('each part must be a (name, outline) pair')
    return pairs


def validate_outline(name: str, outline: object, max_faces: int,
                     min_width: float = 0.0) -> np.ndarray:
    """The outline's convex hull, or InputError naming the part and what is wrong with it
    (``min_width``: the thinnest part accepted, ``convex_hull``)."""
    try:
        hull = convex_hull(outline, min_width=min_width)
    except InputError as err:
        raise InputError(f'part {name!r}: {err}') from None
    if hull.shape[0] > max_faces:
        raise InputError(f'part {name!r}: its convex hull has {hull.shape[0]} faces; the limit '
                         f'is max_faces={max_faces}')
    return hull


def validate_request(parts: PartsArg, tolerance: float, planner: str, max_parts: int = MAX_PARTS,
                     max_faces: int = MAX_FACES, max_total_faces: int = MAX_TOTAL_FACES,
                     min_width: float = 0.0) -> tuple[list[str], list[np.ndarray]]:
    """Check the whole request; return names and outlines (convex hulls) in request order."""
    pairs = _pairs(parts)
    if not pairs:
        raise InputError('the part set is empty; give at least one part to recognise')
    if len(pairs) > max_parts:
        raise InputError(f'{len(pairs)} parts requested; the limit is max_parts={max_parts}')
    if not isinstance(tolerance, (int, float)) or not math.isfinite(tolerance) or tolerance < 0:
        raise InputError(f'the sensor tolerance must be a finite width >= 0, got {tolerance!r}')
    if planner not in PLANNERS:
        raise InputError(f'unknown planner {planner!r}; choose one of {", ".join(PLANNERS)}')
    names: list[str] = []
    seen: set[str] = set()
    dupes: list[str] = []
    for name, _ in pairs:
        if not isinstance(name, str) or not name.strip():
            raise InputError(f'every part needs a non-empty name, got {name!r}')
        if name in seen:
            dupes.append(name)
        seen.add(name)
        names.append(name)
    if dupes:
        raise InputError('duplicate part names: ' + ', '.join(sorted(set(dupes)))
                         + '; every part needs its own name')
    outlines = [validate_outline(n, o, max_faces, min_width) for n, o in pairs]
    total = sum(len(h) for h in outlines)
    if total > max_total_faces:
        raise InputError(f'the {len(outlines)} parts have {total} convex-hull faces in all; the '
                         f'limit is max_total_faces={max_total_faces} (the planning work grows '
                         'with it): give fewer parts or simpler outlines')
    return names, outlines


def check_positive(**limits: int) -> None:
    """InputError unless every named limit is a positive integer."""
    for key, value in limits.items():
        if not isinstance(value, int) or value < 1:
            raise InputError(f'{key} must be a positive integer, got {value!r}')
