"""Read and check ``config/cell.yaml``: the processes to start, the scenarios, the parts."""

from __future__ import annotations

from dataclasses import dataclass, field
import pathlib
from typing import Any

import numpy as np
import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.cell.catalogue import parts_map
from orienter_nodes.orchestrator.supervisor import NodeSpec, RestartPolicy


@dataclass
class CellConfig:
    """The parsed cell configuration."""

    path: pathlib.Path
    nodes: list[NodeSpec]
    scenarios: list[str]
    parts: dict[str, np.ndarray]
    seed: int = 2026
    ready_timeout: float = 30.0
    output_dir: str = 'out'
    domain_id: int = 42
    sections: dict[str, Any] = field(default_factory=dict)   # per-scenario settings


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
    known = {'cell', 'nodes', 'scenarios', 'parts'}
    return CellConfig(
        path=path, nodes=nodes, scenarios=list(data.get('scenarios', [])), parts=parts,
        seed=int(cell.get('seed', 2026)), ready_timeout=float(cell.get('ready_timeout', 30.0)),
        output_dir=str(cell.get('output_dir', 'out')),
        domain_id=int(cell.get('domain_id', 42)),
        sections={k: v for k, v in data.items() if k not in known})
