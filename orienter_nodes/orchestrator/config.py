"""Read and check ``config/cell.yaml``: the processes to start, the scenarios, the parts.

``parts`` are polygons; ``curved_parts`` are parts with circular arcs (``GPPart``): a pie slice
(Rao 1993, Figs. 1.3, 3.6), a filleted rectangle, an explicit outline with bulges, or the one
closed contour of a DXF drawing (``geometry.cad_outline``, path relative to the config file).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import pathlib
from typing import Any

import numpy as np
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.cell.catalogue import parts_map
from orienter_nodes.geometry import gp_shapes
from orienter_nodes.geometry.cad_outline import read_dxf_outline
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.orchestrator.supervisor import NodeSpec, RestartPolicy


@dataclass
class CellConfig:
    """The parsed cell configuration."""

    path: pathlib.Path
    nodes: list[NodeSpec]
    scenarios: list[str]
    parts: dict[str, np.ndarray]
    curved_parts: dict[str, GPPart] = field(default_factory=dict)
    seed: int = 2026
    ready_timeout: float = 30.0
    output_dir: str = 'out'
    domain_id: int = 42
    sections: dict[str, Any] = field(default_factory=dict)   # per-scenario settings


def curved_part(name: str, spec: dict, base: pathlib.Path) -> GPPart:
    """One part of the ``curved_parts:`` map (metres, radians; ``base``: the config's folder)."""
    kinds = 'pie, filleted_rectangle, outline, dxf'
    if not isinstance(spec, dict) or len(spec) != 1:
        raise InputError(f"curved part '{name}': give exactly one of {kinds}")
    (kind, value), = spec.items()
    try:
        if kind == 'pie':
            return gp_shapes.pie(float(value['radius']), float(value['half_angle']))
        if kind == 'filleted_rectangle':
            return gp_shapes.filleted_rectangle(float(value['width']), float(value['height']),
                                                float(value['radius']))
        if kind == 'outline':
            return GPPart.from_bulges(value['points'], value.get('bulges'))
        if kind == 'dxf':
            points, bulges, _ = read_dxf_outline(base / str(value))
            return GPPart.from_bulges(points, bulges)
    except (KeyError, TypeError) as exc:
        raise InputError(f"curved part '{name}': {kind} needs {exc}") from None
    except InputError as exc:
        raise InputError(f"curved part '{name}': {exc}") from None
    raise InputError(f"curved part '{name}': unknown kind '{kind}' ({kinds})")


def load(path: str | pathlib.Path) -> CellConfig:
    """Parse cell.yaml; raises InputError naming the bad entry."""
    path = pathlib.Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f'cannot read the cell configuration {path}: {exc}') from None
    cell = data.get('cell', {})
    nodes = []
    for entry in data.get('nodes', []):
        try:
            nodes.append(NodeSpec(
                name=entry['name'], module=entry['module'],
                params_file=entry.get('params_file'),
                args=tuple(str(a) for a in entry.get('args', ())),
                ros_args=tuple(str(a) for a in entry.get('ros_args', ())),
                ready_services=tuple(entry.get('ready_services', ())),
                ready_topics=tuple(entry.get('ready_topics', ())),
                ready_actions=tuple(entry.get('ready_actions', ())),
                restart=RestartPolicy(**(entry.get('restart') or {}))))
        except (KeyError, TypeError) as exc:
            raise InputError(f'{path}: node entry {entry!r} is missing {exc}') from None
        except ValueError as exc:
            raise InputError(f"{path}: node {entry.get('name')!r}: {exc}") from None
    parts = parts_map(data.get('parts') or {})
    curved = {name: curved_part(name, spec, path.parent)
              for name, spec in (data.get('curved_parts') or {}).items()}
    known = {'cell', 'nodes', 'scenarios', 'parts', 'curved_parts'}
    return CellConfig(
        path=path, nodes=nodes, scenarios=list(data.get('scenarios', [])), parts=parts,
        curved_parts=curved,
        seed=int(cell.get('seed', 2026)), ready_timeout=float(cell.get('ready_timeout', 30.0)),
        output_dir=str(cell.get('output_dir', 'out')),
        domain_id=int(cell.get('domain_id', 42)),
        sections={k: v for k, v in data.items() if k not in known})
