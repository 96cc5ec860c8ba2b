"""The node executables' entry point: ``--help`` with every parameter, then spin until stopped."""

from __future__ import annotations

import argparse
import pathlib
import signal
import sys
import threading
import textwrap
import time
from typing import Callable, Iterable

import rclpy
import rclpy.executors
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.dds_profile import use_project_profile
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
"""s between two looks of the main thread at the executor's thread while it waits for a stop."""
STOP_TIMEOUT = 10.0
"""s the executor's thread gets to end its callbacks after the context is shut down."""


def _spin(executor) -> None:
    """The executor's thread: spin until the context is shut down; an error ends the node."""
    thread = threading.current_thread()
    thread.error = None
    try:
        executor.spin()
    except ExternalShutdownException:
        pass
    except RuntimeError as exc:
        # rclpy's RCLError (a RuntimeError): the context was shut down while the executor was
        # building its wait set, the same clean stop reported late. Raised while the context
        # is still valid, it is a real error.
        if rclpy.ok():
            thread.error = exc
    except BaseException as exc:  # noqa: B902 - handed to the main thread, which raises it
        thread.error = exc


def spin_node(node_factory: Callable[[], Node], args=None, executor_factory=None, *,
              doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """Create a node, spin it until Ctrl-C / SIGTERM, then shut down cleanly. Returns an exit code.

    ``executor_factory`` (e.g. ``lambda: MultiThreadedExecutor(num_threads=4)``) is for nodes whose
    callbacks wait on other callbacks; the default is a single-threaded executor. ``doc`` and
    ``params`` make the executable's ``--help``.

    The executor spins in a thread of its own. SIGINT and SIGTERM are handled here, not by
    rclpy's signal handler: the main thread sees them within ``SPIN_PERIOD``, shuts the context
    down (the executor's spin ends and running callbacks see it), waits for the executor's
    thread, then shuts down the executor and destroys the node, in that order. With rclpy's handler, its own
    thread shut the context down while the executor was tearing down, and the planner (a
    multi-threaded executor and a worker process) died of a segmentation fault in about one
    stop in twenty.

    Every node spun here publishes its ``/diagnostics`` (``diagnostics.publish_diagnostics``).
    """
    argv = args if args is not None else sys.argv
    parse_node_args(argv, pathlib.Path(argv[0]).name if argv else 'node', doc, params)
    use_project_profile()
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    # The handler only appends to a list. It runs in the main thread between two bytecodes,
    # possibly while the main thread holds a lock: a threading.Event's set() there takes the
    # event's lock, which the main thread holds inside Event.wait, and deadlocks the node for
    # good (no later signal can stop it).
    stops: list[int] = []
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda received, _frame: stops.append(received))
    node = spinner = None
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
        spinner = threading.Thread(target=_spin, args=(executor,), name='executor', daemon=True)
        spinner.start()
        while not stops and spinner.is_alive():
            time.sleep(SPIN_PERIOD)
    finally:
        rclpy.try_shutdown()            # the executor's spin ends, running callbacks see it
        if spinner is not None:
            spinner.join(STOP_TIMEOUT)
        executor.shutdown()
        if node is not None:
            node.destroy_node()
    error = getattr(spinner, 'error', None)
    if error is not None:
        raise error
    return 0


def main_of(name: str, node_factory: Callable[[], Node], args=None, executor_factory=None, *,
            doc: str | None = None, params: Iterable[Param] = ()) -> int:
    """``spin_node`` for an executable whose node refuses bad parameters with ``InputError``:
    the reason goes to stderr as '<name>: cannot start: ...' and the exit code is 2."""
    try:
        return spin_node(node_factory, args, executor_factory, doc=doc, params=params)
    except InputError as exc:
        print(f'{name}: cannot start: {exc}', file=sys.stderr)
        return 2


def queued_messages(subscription):
    """Take the messages already queued on ``subscription``, one by one, without waiting.

    For a callback that handles a burst (one message from each of many publishers) in one
    wake-up of its executor: rclpy's ``SingleThreadedExecutor`` otherwise takes one message per
    wait, rebuilding its wait set each time. Uses the subscription's handle as the executor
    itself does (``Executor._take_subscription``).
    """
    with subscription.handle:
        while True:
            taken = subscription.handle.take_message(subscription.msg_type, subscription.raw)
            if taken is None:
                return
            yield taken[0]
