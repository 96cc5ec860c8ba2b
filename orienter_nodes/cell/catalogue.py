"""Part outlines from a ``parts:`` map (``config/cell.yaml``): polygons or named generators.

One entry is ``name: {polygon: [[x, y], ...]}``, ``name: {regular_polygon: {sides, circumradius,
phase}}`` or ``name: {random_convex: {vertices, radius, seed}}``, in metres in the part frame.
"""

from __future__ import annotations

import pathlib

import numpy as np
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes


def part_outline(name: str, spec: dict) -> np.ndarray:
    """One part of the ``parts:`` map: an explicit polygon or a named generator (metres)."""
    if not isinstance(spec, dict) or len(spec) != 1:
        raise InputError(f"part '{name}': give exactly one of polygon, regular_polygon, "
                         'random_convex')
    (kind, value), = spec.items()
    try:
        if kind == 'polygon':
            return np.asarray(value, dtype=float).reshape(-1, 2)
        if kind == 'regular_polygon':
            return shapes.regular_polygon(int(value['sides']), float(value['circumradius']),
                                          float(value.get('phase', 0.0)))
        if kind == 'random_convex':
            rng = np.random.default_rng(int(value['seed']))
            return shapes.random_convex_polygon(int(value['vertices']), rng,
                                                float(value['radius']))
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"part '{name}': bad {kind} entry ({exc})") from None
    raise InputError(f"part '{name}': unknown kind '{kind}' "
                     '(polygon, regular_polygon, random_convex)')


def parts_map(data) -> dict[str, np.ndarray]:
    """Every outline of a ``parts:`` map, in its order."""
    if not isinstance(data, dict):
        raise InputError('the parts map must be a mapping of part names to outlines')
    return {str(name): part_outline(str(name), spec) for name, spec in data.items()}


def load_parts(path: str | pathlib.Path) -> dict[str, np.ndarray]:
    """The ``parts:`` map of the YAML file at ``path``; InputError naming what is wrong."""
    path = pathlib.Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f'cannot read the parts file {path}: {exc}') from None
    if not data.get('parts'):
        raise InputError(f'{path} has no parts: map')
    return parts_map(data['parts'])


def select(parts: dict[str, np.ndarray], names) -> dict[str, np.ndarray]:
    """The named subset of ``parts`` in the given order (all of them when ``names`` is empty)."""
    names = list(names) or list(parts)
    unknown = [n for n in names if n not in parts]
    if unknown:
        raise InputError(f"unknown part(s) {', '.join(unknown)}; known: {', '.join(parts)}")
    return {n: parts[n] for n in names}
