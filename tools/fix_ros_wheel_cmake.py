#!/usr/bin/env python3
"""Rewrite the build machine's Python/numpy include paths in the ROS wheels' CMake exports.

The ROS 2 wheels on PyPI export CMake targets whose INTERFACE_INCLUDE_DIRECTORIES name the Python
and numpy include directories of the machine that built them (``/opt/python/cp311-cp311/...``).
CMake refuses to configure a package against a target with non-existent include paths, so before
building ``orienter_interfaces`` we point those entries at this interpreter's directories.

Idempotent: files already pointing at this interpreter are left untouched.
"""

import argparse
import pathlib
import re
import sys
import sysconfig

# A foreign CPython include dir and a foreign numpy include dir, as they appear in the exports.
_PY_INCLUDE = re.compile(r'/[^;"\s]*?/include/python3\.\d+')
_NUMPY_INCLUDE = re.compile(r'/[^;"\s]*?/site-packages/numpy/(?:_core|core)/include')


def this_interpreter_includes() -> tuple[str, str]:
    """Return (python include dir, numpy include dir) of the running interpreter."""
    import numpy
    return sysconfig.get_paths()['include'], numpy.get_include()


def fix_file(path: pathlib.Path, py_inc: str, np_inc: str) -> bool:
    """Rewrite one CMake file in place; return True when it changed."""
    text = path.read_text()
    new = _NUMPY_INCLUDE.sub(np_inc, text)
    new = _PY_INCLUDE.sub(py_inc, new)
    if new == text:
        return False
    path.write_text(new)
    return True


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('prefix', type=pathlib.Path,
                        help='install prefix of the ROS wheels (the virtualenv root)')
    args = parser.parse_args(argv)
    py_inc, np_inc = this_interpreter_includes()
    changed = 0
    for path in sorted((args.prefix / 'share').glob('*/cmake/*.cmake')):
        if fix_file(path, py_inc, np_inc):
            changed += 1
    print(f'fix_ros_wheel_cmake: {changed} CMake file(s) now use {py_inc} and {np_inc}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
