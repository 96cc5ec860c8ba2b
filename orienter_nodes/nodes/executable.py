"""The node executables' entry point: ``--help`` with every parameter, then spin until stopped."""

from __future__ import annotations

import argparse
import pathlib
import signal
import sys
import threading
import textwrap
from typing import Callable, Iterable

import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from orienter_nodes.nodes.parameters import Param, unknown_parameters
from orienter_nodes.nodes.diagnostics import publish_diagnostics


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


SPIN_PERIOD = 0.1
"""s: longest the main thread waits in the executor before it looks for a stop request."""


def spin_node(node_factory: Callable[[], Node], args=None, executor_factory=None, *,
              doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """Create a node, spin it until Ctrl-C / SIGTERM, then shut down cleanly. Returns an exit code.

    ``executor_factory`` (e.g. ``lambda: MultiThreadedExecutor(num_threads=4)``) is for nodes whose
    callbacks wait on other callbacks; the default is a single-threaded executor. ``doc`` and
    ``params`` make the executable's ``--help``.

    SIGINT and SIGTERM are handled here, not by rclpy's signal handler: they only ask the main
    thread to stop, and the main thread then shuts the context down (which ends the waits of
    running callbacks), the executor and the node, in that order. rclpy's handler shuts the
    context down from its own thread while the executor is still tearing down, and the planner
    node (a multi-threaded executor and a worker process) then died of a segmentation fault in
    about one stop in twenty.

    Every node spun here publishes its ``/diagnostics`` (``diagnostics.publish_diagnostics``).
    """
    argv = args if args is not None else sys.argv
    parse_node_args(argv, pathlib.Path(argv[0]).name if argv else 'node', doc, params)
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = threading.Event()
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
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
        publish_diagnostics(node)
        executor.add_node(node)
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=SPIN_PERIOD)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
        executor.shutdown()
        if node is not None:
            node.destroy_node()
    return 0
