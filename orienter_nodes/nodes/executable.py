"""The node executables' entry point: ``--help`` with every parameter, then spin until stopped."""

from __future__ import annotations

import argparse
import pathlib
import sys
import textwrap
from typing import Callable, Iterable

import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from orienter_nodes.nodes.parameters import Param, unknown_parameters


def parameters_help(params: Iterable[Param]) -> str | None:
    """The parameters section of a ``--help``: one ``Param.help_line`` each (name, type,
    default, range, read-only or dynamic, description)."""
    lines = [p.help_line() for p in params]
    if not lines:
        return None
    return ('parameters (config/*.yaml as "node_name: ros__parameters:", or --ros-args -p '
            'name:=value; read-only ones are fixed at start, dynamic ones may be set while the '
            'node runs):\n'
            + '\n'.join(textwrap.fill(line, 99, subsequent_indent='      ') for line in lines))


def parse_node_args(argv, prog: str, doc: str | None, params: Iterable[Param] = ()):
    """``--help`` for a node executable: its docstring and parameters; ROS arguments pass through.

    Anything after ``--ros-args`` goes to rclpy; any other argument than ``-h/--help`` is an
    error with a usage line, so a typo does not start a node that ignores it.
    """
    summary = (doc or '').strip().split('\n\n')[0]
    parser = argparse.ArgumentParser(
        prog=prog, description=summary, epilog=parameters_help(params),
        usage=f'{prog} [-h] [--ros-args ROS_ARGS ...]',
        formatter_class=argparse.RawDescriptionHelpFormatter)
    return parser.parse_args(remove_ros_args(list(argv))[1:])


def spin_node(node_factory: Callable[[], Node], args=None, executor_factory=None, *,
              doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """Create a node, spin it until Ctrl-C / SIGTERM, then shut down cleanly. Returns an exit code.

    ``executor_factory`` (e.g. ``lambda: MultiThreadedExecutor(num_threads=4)``) is for nodes whose
    callbacks wait on other callbacks; the default is a single-threaded executor. ``doc`` and
    ``params`` make the executable's ``--help``.
    """
    argv = args if args is not None else sys.argv
    parse_node_args(argv, pathlib.Path(argv[0]).name if argv else 'node', doc, params)
    rclpy.init(args=argv)
    node = None
    executor = executor_factory() if executor_factory is not None else \
        rclpy.executors.SingleThreadedExecutor()
    try:
        node = node_factory()
        unknown = unknown_parameters(node)
        if unknown:
            node.get_logger().fatal(
                f"unknown parameter(s) {', '.join(unknown)}: node '{node.get_name()}' has no "
                f'such parameter (misspelt? `{pathlib.Path(argv[0]).name} --help` lists them); '
                'not starting')
            return 2
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # rclpy's RCLError (a RuntimeError): SIGINT shut the context down while the executor
        # was building its wait set, the same clean shutdown reported late. Anything raised
        # while the context is still valid is a real error.
        if rclpy.ok():
            raise
    finally:
        executor.shutdown()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
