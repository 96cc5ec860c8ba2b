"""Convert ROS messages to and from plain data, the way ``rosidl_runtime_py`` does.

``rosidl_runtime_py`` (behind ``ros2 service call`` and ``ros2 topic echo``) is not on PyPI, so
the two conversions the CLI needs live here: ``set_message_fields`` fills a message from the dict
that ``values_from_yaml`` makes of a request string, and ``message_to_ordered_dict`` /
``message_to_yaml`` print a message as block YAML.
"""

from __future__ import annotations

import array
from collections import OrderedDict
import importlib
from typing import Any

import numpy as np
import yaml

_PRIMITIVE = {
    'bool': bool, 'byte': bytes, 'char': int, 'float': float, 'double': float,
    'float32': float, 'float64': float, 'int8': int, 'uint8': int, 'int16': int, 'uint16': int,
    'int32': int, 'uint32': int, 'int64': int, 'uint64': int, 'octet': bytes,
    'string': str, 'wstring': str,
}


class FieldError(ValueError):
    """A value in the YAML does not fit the message."""


def import_type(type_name: str, kind: str):
    """Import ``pkg/kind/Name`` (also accepts ``pkg/Name``); ``kind`` is msg, srv or action."""
    parts = type_name.strip('/').split('/')
    if len(parts) == 2:
        parts = [parts[0], kind, parts[1]]
    if len(parts) != 3 or parts[1] != kind:
        raise FieldError(f"'{type_name}' is not a {kind} type; expected pkg/{kind}/Name")
    try:
        module = importlib.import_module(f'{parts[0]}.{parts[1]}')
        return getattr(module, parts[2])
    except (ImportError, AttributeError) as exc:
        raise FieldError(f"unknown {kind} type '{type_name}': {exc}") from None


def values_from_yaml(text: str | None) -> Any:
    """The field values of a request string such as ``"{part: {name: a}}"`` (empty: none)."""
    try:
        values = yaml.safe_load(text) if text else {}
    except yaml.YAMLError as exc:
        raise FieldError(f'the values are not valid YAML: {exc}') from None
    return values or {}


def add_message_arguments(parser, kind: str, examples: tuple[str, str, str],
                          dest: str = 'values') -> None:
    """ros2cli's positional ``<kind>_name``, ``<kind>_type`` (``message_type`` for a topic) and
    the YAML ``dest`` (default ``{}``), then ``--stdin``, as call, pub and send_goal take them;
    ``examples``: a name, a type and the YAML."""
    name, type_name, values = examples
    parser.add_argument(f'{kind}_name', help=f'e.g. {name}')
    parser.add_argument('message_type' if kind == 'topic' else f'{kind}_type',
                        help=f'e.g. {type_name}')
    parser.add_argument(dest, nargs='?', default='{}',
                        help=f'fields as YAML, e.g. "{values}" (default \'{{}}\')')
    parser.add_argument('--stdin', action='store_true',
                        help='read the fields from standard input')


def filled(msg, args, dest: str):
    """``msg`` filled from ``args.<dest>`` (or standard input with ``--stdin``)."""
    import sys
    set_message_fields(msg, values_from_yaml(sys.stdin.read() if args.stdin
                                             else getattr(args, dest)))
    return msg


def _base_type(ros_type: str) -> tuple[str, bool]:
    """Strip array / bound decorations: 'sequence<float64, 8>' -> ('float64', True)."""
    t = ros_type
    is_seq = False
    if t.startswith('sequence<'):
        t = t[len('sequence<'):-1].split(',')[0].strip()
        is_seq = True
    if '[' in t:
        t = t[:t.index('[')]
        is_seq = True
    if t.startswith('string<') or t.startswith('wstring<'):
        t = t.split('<')[0]
    return t, is_seq


def _convert(value: Any, base: str, msg_class: type | None, path: str):
    """``value`` as the field type ``base``: a primitive, or a ``msg_class`` message."""
    if base in _PRIMITIVE:
        py = _PRIMITIVE[base]
        if py is float and isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
        if py is int and isinstance(value, int) and not isinstance(value, bool):
            return value
        if py is bool and isinstance(value, bool):
            return value
        if py is str and isinstance(value, str):
            return value
        if py is bytes:
            return bytes([value]) if isinstance(value, int) else bytes(value)
        raise FieldError(f"field '{path}' expects {base}, got {value!r}")
    if not isinstance(value, dict):
        raise FieldError(f"field '{path}' is a message ({base}); give a mapping, got {value!r}")
    msg = msg_class()
    set_message_fields(msg, value, path)
    return msg


def _nested_class(base: str):
    """The Python class of a nested field type like 'geometry_msgs/Point32'."""
    pkg, name = base.split('/')
    module = importlib.import_module(f'{pkg}.msg')
    return getattr(module, name)


def set_message_fields(msg, values: dict | None, path: str = '') -> None:
    """Fill ``msg`` from a dict (the YAML request); unknown fields raise ``FieldError``."""
    if values is None:
        return
    if not isinstance(values, dict):
        raise FieldError(f"expected a mapping for '{path or type(msg).__name__}', got {values!r}")
    types = msg.get_fields_and_field_types()
    for key, value in values.items():
        where = f'{path}.{key}' if path else key
        if key not in types:
            raise FieldError(f"'{type(msg).__name__}' has no field '{where}'; fields: "
                             + ', '.join(types))
        base, is_seq = _base_type(types[key])
        if is_seq:
            if not isinstance(value, (list, tuple)):
                raise FieldError(f"field '{where}' is a sequence; give a list, got {value!r}")
            if base in _PRIMITIVE:
                items = [_convert(v, base, None, f'{where}[{i}]') for i, v in enumerate(value)]
            else:
                cls = _nested_class(base)
                items = [_convert(v, base, cls, f'{where}[{i}]') for i, v in enumerate(value)]
            try:
                setattr(msg, key, items)
            except (TypeError, ValueError, AssertionError) as exc:
                raise FieldError(f"field '{where}': {exc}") from None
        else:
            converted = _convert(value, base, type(getattr(msg, key)), where)
            try:
                setattr(msg, key, converted)
            except (TypeError, ValueError, AssertionError) as exc:
                raise FieldError(f"field '{where}': {exc}") from None


def message_to_ordered_dict(msg, truncate: int | None = 128, no_arr: bool = False) -> OrderedDict:
    """Plain nested data of a message, arrays cut to ``truncate`` items (None = full); with
    ``no_arr`` each array or sequence field is replaced by its type and length, as
    ``ros2 topic echo --no-arr`` prints it."""
    out = OrderedDict()
    for field, ros_type in msg.get_fields_and_field_types().items():
        value = getattr(msg, field)
        out[field] = (_array_summary(ros_type, value) if no_arr and _base_type(ros_type)[1]
                      else _to_plain(value, truncate, no_arr))
    return out


def _array_summary(ros_type: str, value) -> str:
    """``'<array type: double[36]>'`` or ``'<sequence type: double, length: 2>'``."""
    if ros_type.startswith('sequence<'):
        inner = ros_type[len('sequence<'):-1].split(',')
        bound = f'[{inner[1].strip()}]' if len(inner) > 1 else ''
        return f'<sequence type: {inner[0].strip()}{bound}, length: {len(value)}>'
    return f'<array type: {ros_type}>'


def _to_plain(value, truncate, no_arr=False):
    if hasattr(value, 'get_fields_and_field_types'):
        return message_to_ordered_dict(value, truncate, no_arr)
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        cut = truncate is not None and len(value) > truncate
        items = [_to_plain(v, truncate, no_arr) for v in (value[:truncate] if cut else value)]
        return items + ['...'] if cut else items
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, bytes):
        return list(value)
    return value


def _csv_items(value):
    if isinstance(value, dict):
        for item in value.values():
            yield from _csv_items(item)
    elif isinstance(value, list):
        for item in value:
            yield from _csv_items(item)
    else:
        yield str(value)


def message_to_csv(msg, truncate: int | None = 128, no_arr: bool = False) -> str:
    """One line of comma-separated values, every field flattened in order
    (``ros2 topic echo --csv``)."""
    return ','.join(_csv_items(message_to_ordered_dict(msg, truncate, no_arr)))


def field_value(msg, field: str | None):
    """The value at the dotted ``field`` path of ``msg`` (the message itself for None)."""
    value = msg
    for name in field.split('.') if field else []:
        if not hasattr(value, 'get_fields_and_field_types') or \
                name not in value.get_fields_and_field_types():
            raise FieldError(f"invalid field '{field}': '{type(value).__name__}' has no field "
                             f"'{name}'")
        value = getattr(value, name)
    return value


def value_to_yaml(value, truncate: int | None = 128, no_arr: bool = False) -> str:
    """A message, or a field's value, as ``ros2 topic echo`` prints it: block YAML for a message
    or an array (a YAML list, never ``array('d', ...)``), the plain value otherwise."""
    if hasattr(value, 'get_fields_and_field_types'):
        return message_to_yaml(value, truncate, no_arr)
    plain = _to_plain(value, truncate)
    if isinstance(plain, list):
        return yaml.dump(plain, Dumper=_Dumper, default_flow_style=False, sort_keys=False)
    return f'{plain}\n'


class _Dumper(yaml.SafeDumper):
    pass


_Dumper.add_representer(
    OrderedDict, lambda dumper, data: dumper.represent_mapping(
        'tag:yaml.org,2002:map', data.items()))


def message_to_yaml(msg, truncate: int | None = 128, no_arr: bool = False) -> str:
    """Block YAML of a message, as ``ros2 topic echo`` prints it."""
    return yaml.dump(message_to_ordered_dict(msg, truncate, no_arr), Dumper=_Dumper,
                     default_flow_style=False, allow_unicode=True, sort_keys=False)
