"""Message definitions and type hashes of ROS types, from their packages' ``share`` directories.

A bag in MCAP storage embeds, for every type it holds, the complete definition in the ``ros2msg``
encoding of rosbag2 (``docs/message_definition_encoding.md`` of rosbag2): the type's ``.msg`` text
first, then each type it uses, directly or not, after a line of 80 ``=`` and a line
``MSG: pkg/msg/Name``.  A reader that has never seen the type (Foxglove, ``mcap`` with
``mcap-ros2-support``) decodes the messages from that text alone.

The text is read where ``ros2 bag record`` reads it: ``<prefix>/share/<pkg>/msg/<Name>.msg`` of
the installed package.  The list of nested types and the type hash (``RIHS01_...``, what
``metadata.yaml`` stores as ``type_description_hash``) come from the ``<Name>.json`` type
description that rosidl installs beside it, so no ``.msg`` parsing is needed here.
"""

from __future__ import annotations

from dataclasses import dataclass
import json
import os
import pathlib
import re
import sys

from orienter_nodes.errors import InputError

DELIMITER = '=' * 80
"""The line before each nested definition (rosbag2's ros2msg encoding)."""

_TYPE_NAME = re.compile(r'^([A-Za-z][A-Za-z0-9_]*)/(?:(msg)/)?([A-Za-z][A-Za-z0-9_]*)$')


@dataclass(frozen=True)
class MessageDefinition:
    """What a bag stores about a message type."""

    type_name: str        # pkg/msg/Name
    text: str             # complete ros2msg definition, nested types included
    type_hash: str        # RIHS01_<sha256>
    nested: tuple[str, ...]   # the nested types' names, in the order of ``text``


def normalize_type(type_name: str) -> str:
    """``pkg/msg/Name`` for ``pkg/msg/Name`` or ``pkg/Name``; InputError for anything else
    (services and actions are not topics' types)."""
    match = _TYPE_NAME.match(type_name.strip())
    if not match:
        raise InputError(f"'{type_name}' is not a message type name; expected pkg/msg/Name")
    return f'{match.group(1)}/msg/{match.group(3)}'


def share_prefixes() -> list[pathlib.Path]:
    """Install prefixes to search, in order: ``AMENT_PREFIX_PATH``, then this Python's prefix
    (where the ROS wheels and ``orienter_interfaces`` install their ``share/``)."""
    prefixes = [pathlib.Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
                if p]
    for prefix in (sys.prefix, sys.base_prefix):
        if pathlib.Path(prefix) not in prefixes:
            prefixes.append(pathlib.Path(prefix))
    return prefixes


def _find_file(type_name: str, suffix: str, prefixes) -> pathlib.Path | None:
    package, _, name = type_name.split('/')
    for prefix in prefixes:
        path = prefix / 'share' / package / 'msg' / f'{name}{suffix}'
        if path.is_file():
            return path
    return None


def _msg_text(type_name: str, prefixes) -> str:
    path = _find_file(type_name, '.msg', prefixes)
    if path is None:
        raise InputError(f"no definition of '{type_name}' found: looked for "
                         f"share/{type_name}.msg under {', '.join(map(str, prefixes))}")
    return path.read_text(encoding='utf-8')


def _description(type_name: str, prefixes) -> tuple[str, list[str]]:
    """(type hash, nested type names) from the installed type description (ROS 2 Iron and
    later install one for every type)."""
    path = _find_file(type_name, '.json', prefixes)
    if path is None:
        raise InputError(f"no type description of '{type_name}' found (share/{type_name}.json): "
                         'its package predates ROS 2 Iron or was built without it')
    data = json.loads(path.read_text(encoding='utf-8'))
    hashes = {h['type_name']: h['hash_string'] for h in data.get('type_hashes', [])}
    nested = [r['type_name'] for r in
              data.get('type_description_msg', {}).get('referenced_type_descriptions', [])]
    if type_name not in hashes:
        raise InputError(f'{path} holds no type hash of {type_name}')
    return hashes[type_name], nested


def message_definition(type_name: str, prefixes=None) -> MessageDefinition:
    """The complete ros2msg definition and type hash of ``type_name`` (``pkg/msg/Name``)."""
    type_name = normalize_type(type_name)
    prefixes = share_prefixes() if prefixes is None else [pathlib.Path(p) for p in prefixes]
    text = _msg_text(type_name, prefixes)
    type_hash, nested = _description(type_name, prefixes)
    parts = [text if text.endswith('\n') or not nested else text + '\n']
    for dependency in nested:
        body = _msg_text(dependency, prefixes)
        parts.append(f'{DELIMITER}\nMSG: {dependency}\n{body}')
        if not body.endswith('\n'):
            parts.append('\n')
    return MessageDefinition(type_name, ''.join(parts).rstrip('\n') + '\n', type_hash,
                             tuple(nested))
