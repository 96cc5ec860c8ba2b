"""Where ``orienter interface`` finds message definitions: the ``.msg``, ``.srv`` and
``.action`` files installed under ``share/<package>/`` of this environment's prefixes (the venv
and ``AMENT_PREFIX_PATH``) and the project's own ``msg_schemas/`` (package
``orienter_interfaces``, read from the source tree first, so an edit shows before a rebuild).
"""

from __future__ import annotations

import os
from pathlib import Path
import re
import sys

KINDS = ('msg', 'srv', 'action')
SCHEMAS = Path(__file__).resolve().parents[2] / 'msg_schemas'
SCHEMAS_PACKAGE = 'orienter_interfaces'
PRIMITIVES = frozenset(
    'bool byte char float32 float64 int8 uint8 int16 uint16 int32 uint32 int64 uint64 '
    'string wstring'.split())


def _prefixes() -> list[Path]:
    found = [Path(sys.prefix)]
    found += [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    return found


def interface_files() -> dict[str, Path]:
    """{'pkg/kind/Name': definition file} of every interface found."""
    found: dict[str, Path] = {}
    for kind in KINDS:
        for path in sorted((SCHEMAS / kind).glob(f'*.{kind}')):
            found[f'{SCHEMAS_PACKAGE}/{kind}/{path.stem}'] = path
    for prefix in _prefixes():
        for path in sorted((prefix / 'share').glob('*/*/*')):
            kind = path.parent.name
            if kind in KINDS and path.suffix == f'.{kind}':
                found.setdefault(f'{path.parent.parent.name}/{kind}/{path.stem}', path)
    return found


def nested_type(field_type: str, package: str) -> str | None:
    """The ``pkg/msg/Name`` a field type of a definition in ``package`` refers to, or None for a
    primitive: ``Point32[]`` -> ``<package>/msg/Point32``, ``Header`` -> ``std_msgs/msg/Header``."""
    base = re.split(r'[\[<]', field_type, maxsplit=1)[0]
    if base in PRIMITIVES or not base:
        return None
    if '/' in base:
        pkg, name = base.split('/')[0], base.split('/')[-1]
        return f'{pkg}/msg/{name}'
    return 'std_msgs/msg/Header' if base == 'Header' else f'{package}/msg/{base}'


def definition_lines(type_name: str, comments: bool, nested_comments: bool,
                     files: dict[str, Path], indent: int = 0) -> list[str]:
    """The lines ``ros2 interface show`` prints for ``type_name``: the definition, each nested
    message type expanded below its field one tab further in (without its comments unless
    ``nested_comments``)."""
    if type_name not in files:
        raise LookupError(f"unknown interface '{type_name}'; 'orienter interface list' "
                          'lists the known ones')
    package = type_name.split('/')[0]
    out = []
    for line in files[type_name].read_text().splitlines():
        code = line.split('#', 1)[0].strip()
        if not comments and not code:
            continue
        out.append('\t' * indent + (line if comments else code))
        words = code.split()
        if len(words) >= 2 and code != '---' and '=' not in words[1]:
            inner = nested_type(words[0], package)
            if inner:
                out += definition_lines(inner, nested_comments, nested_comments, files,
                                        indent + 1)
    return out
