"""``orienter diagnostics``: every node's ``/diagnostics`` status, live.

Like ``rqt_runtime_monitor`` in a terminal: the latest status of each node (level, message and
every key-value: rates against targets, requests served and refused, last error), printed again
every ``--period`` seconds; a status older than three periods shows as STALE.  ``--once`` prints
the statuses heard within ``--wait`` seconds and exits (status 2 if none, or a ``--node`` named
did not report, within ``--timeout``).
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_TIMEOUT
from orienter_nodes.cli.graph import hidden_node

HELP = "show the nodes' /diagnostics live"
DESCRIPTION = __doc__.split('\n\n')[1]
LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}
STALE_PERIODS = 3


def add_arguments(parser) -> None:
    parser.add_argument('--once', action='store_true', help='print the statuses once and exit')
    parser.add_argument('--node', action='append', default=[], metavar='NAME',
                        help='only this status name, e.g. /gripper (repeatable; with --once: '
                        'wait until each has reported)')
    parser.add_argument('--wait', type=float, default=2.0,
                        help='with --once: seconds to collect statuses after the first '
                        '(default 2)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='with --once: seconds to wait for the statuses (default 10)')
    parser.add_argument('--period', type=float, default=1.0,
                        help='live: seconds between printouts (default 1)')


def level_name(level) -> str:
    value = level[0] if isinstance(level, (bytes, bytearray)) else int(level)
    return LEVELS.get(value, str(value))


def format_status(status, age: float | None = None, stale: bool = False) -> str:
    """One status as a block: ``/gripper [OK] ok``, then its key-values indented."""
    level = 'STALE' if stale else level_name(status.level)
    when = '' if age is None else f' ({age:.1f} s ago)'
    lines = [f'{status.name} [{level}] {status.message}{when}']
    lines += [f'    {kv.key}: {kv.value}' for kv in status.values]
    return '\n'.join(lines)


def main(args) -> int:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import ExternalShutdownException
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    latest = {}

    def on_array(msg) -> None:
        now = time.monotonic()
        for status in msg.status:
            if not args.node or status.name in args.node:
                latest[status.name] = (status, now)

    with hidden_node('diagnostics') as node:
        node.create_subscription(DiagnosticArray, '/diagnostics', on_array,
                                 QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
        try:
            return _once(rclpy, node, latest, args) if args.once else \
                _live(rclpy, node, latest, args)
        except (KeyboardInterrupt, ExternalShutdownException):     # Ctrl-C, SIGTERM
            return 0


def _once(rclpy, node, latest, args) -> int:
    start = time.monotonic()
    first = None
    while time.monotonic() - start < args.timeout:
        rclpy.spin_once(node, timeout_sec=0.05)
        if latest and first is None:
            first = time.monotonic()
        if args.node and all(n in latest for n in args.node):
            break
        if not args.node and first is not None and time.monotonic() - first >= args.wait:
            break
    missing = [n for n in args.node if n not in latest]
    if not latest or missing:
        print('error: no /diagnostics ' + (f"from {', '.join(missing)} " if missing else '')
              + f'within {args.timeout:g} s', file=sys.stderr)
        return EXIT_TIMEOUT
    for name in sorted(latest):
        print(format_status(latest[name][0]))
    return 0


def _live(rclpy, node, latest, args) -> int:
    next_print = time.monotonic() + args.period
    while rclpy.ok():
        rclpy.spin_once(node, timeout_sec=0.05)
        now = time.monotonic()
        if now < next_print:
            continue
        next_print = now + args.period
        blocks = [format_status(status, now - seen, now - seen > STALE_PERIODS * args.period)
                  for name, (status, seen) in sorted(latest.items())]
        print('\n'.join(blocks) if blocks else '(no /diagnostics yet)')
        print('---', flush=True)
    return 0
