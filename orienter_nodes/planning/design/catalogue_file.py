"""A catalogue file: the parts of a cell as ``PartShape``s, in the YAML ``orienter service call``
takes, or as DXF drawings.

    sensor_tolerance: 0.0001        # m (optional; the CheckCatalogue request's fields)
    angular_tolerance: 0.0          # rad (optional)
    parts:
      - {name: bracket, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.05, y: 0.0}, ...]}}
      - {name: plate, outline: {points: [...]}, bulges: [0.0, 0.414, ...]}
      - {name: cover, dxf: drawings/cover.dxf}    # one closed contour, relative to the file

A whole ``CheckCatalogue`` request is exactly this mapping.  Lengths in metres, part frame.
Every refusal is an ``InputError`` naming the entry.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.cad_outline import read_dxf_outline
from orienter_nodes.planning.design.catalogue import (
    CataloguePart, MAX_OUTLINE_POINTS, MAX_PARTS)

MAX_FILE_BYTES = 64_000_000
"""Largest catalogue file read (1,000 parts of 1,000 points are about 50 MB of YAML)."""


def read_catalogue(path) -> tuple[list[CataloguePart], dict[str, float]]:
    """(the parts of the catalogue file at ``path``, its optional ``sensor_tolerance`` and
    ``angular_tolerance``); ``InputError`` naming what is wrong."""
    path = pathlib.Path(path)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise InputError(f'{path} is larger than {MAX_FILE_BYTES} bytes')
        data = yaml.load(path.read_text(), Loader=getattr(yaml, 'CSafeLoader', yaml.SafeLoader))
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f'cannot read the catalogue {path}: {exc}') from None
    return catalogue_from_data(data, path.parent)


def catalogue_from_data(data, base: pathlib.Path = pathlib.Path('.')
                        ) -> tuple[list[CataloguePart], dict[str, float]]:
    """``read_catalogue`` on data already parsed from YAML (``base``: where DXF paths start)."""
    if isinstance(data, list):
        data = {'parts': data}
    if not isinstance(data, dict) or not isinstance(data.get('parts'), list):
        raise InputError('a catalogue is a mapping with a list parts: [{name: ..., outline: '
                         '{points: [{x: ..., y: ...}, ...]}}, ...]')
    unknown = set(data) - {'parts', 'sensor_tolerance', 'angular_tolerance'}
    if unknown:
        raise InputError(f"unknown catalogue key(s): {', '.join(sorted(map(str, unknown)))}")
    entries = data['parts']
    if not 1 <= len(entries) <= MAX_PARTS:
        raise InputError(f'a catalogue holds 1 to {MAX_PARTS} parts; got {len(entries)}')
    options = {}
    for key in ('sensor_tolerance', 'angular_tolerance'):
        if key in data:
            options[key] = _number(data[key], key)
    return [part_from_entry(e, i, base) for i, e in enumerate(entries)], options


def part_from_entry(entry, index: int, base: pathlib.Path) -> CataloguePart:
    """One ``PartShape`` mapping (or ``{name, dxf}``) of the ``parts:`` list."""
    if not isinstance(entry, dict):
        raise InputError(f'parts[{index}] must be a mapping {{name: ..., outline: ...}}')
    name = str(entry.get('name') or '')
    what = f"parts[{index}] ('{name}')" if name else f'parts[{index}]'
    if not name:
        raise InputError(f'{what} needs a name')
    unknown = set(entry) - {'name', 'outline', 'bulges', 'dxf'}
    if unknown:
        raise InputError(f"{what}: unknown key(s) {', '.join(sorted(map(str, unknown)))}")
    if ('dxf' in entry) == ('outline' in entry):
        raise InputError(f'{what}: give exactly one of outline and dxf')
    if 'dxf' in entry:
        try:
            points, bulges, _ = read_dxf_outline(base / str(entry['dxf']))
        except InputError as exc:
            raise InputError(f'{what}: {exc}') from None
        return CataloguePart(name, np.asarray(points, dtype=np.float64),
                             tuple(float(b) for b in bulges))
    outline = entry['outline']
    points = outline.get('points') if isinstance(outline, dict) else None
    if not isinstance(points, list) or not 3 <= len(points) <= MAX_OUTLINE_POINTS:
        raise InputError(f'{what}: outline.points must list 3 to {MAX_OUTLINE_POINTS} points')
    try:
        xy = np.array([[float(p.get('x', 0.0)), float(p.get('y', 0.0))] for p in points])
    except (AttributeError, TypeError, ValueError):
        raise InputError(f'{what}: every point is a mapping {{x: ..., y: ...}} of numbers') \
            from None
    bulges = entry.get('bulges') or []
    if not isinstance(bulges, list):
        raise InputError(f'{what}: bulges must be a list of numbers')
    return CataloguePart(name, xy, tuple(_number(b, f'{what} bulge') for b in bulges))


def part_entry(part: CataloguePart) -> dict:
    """The ``PartShape`` mapping of ``part`` (what ``part_from_entry`` reads back)."""
    entry = {'name': part.name,
             'outline': {'points': [{'x': float(x), 'y': float(y)} for x, y in part.points]}}
    if part.curved:
        entry['bulges'] = [float(b) for b in part.bulges]
    return entry


def write_catalogue(path, parts, **options) -> pathlib.Path:
    """Write ``parts`` as a catalogue file (``options``: sensor_tolerance, angular_tolerance)."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = dict(options, parts=[part_entry(p) for p in parts])
    path.write_text(yaml.dump(data, Dumper=getattr(yaml, 'CSafeDumper', yaml.SafeDumper),
                              default_flow_style=None, sort_keys=False))
    return path


def _number(value, what: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f'{what} must be a number; got {value!r}') from None
    if not math.isfinite(number):
        raise InputError(f'{what} must be finite; got {value!r}')
    return number
