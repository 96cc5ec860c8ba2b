#!/usr/bin/env python3
"""Service load benchmark: 1, 4, 8 and 16 client processes calling ``/plan_orientation``.

The planner node runs in its own process as the cell starts it; each client is its own process
(``bench/load_clients.py``) calling the service in a loop with a fresh small
random convex part (5 to 12 vertices), one call at a time, for a fixed duration (60 s with 8
clients, 20 s otherwise, or ``--duration``). A call not answered within ``--timeout`` is lost.
Prints a table (clients, calls, calls/s, p50 ms, p99 ms, lost) and writes it to
``bench/results/service_load.md``. The clients use the cell's service QoS
(``orienter_nodes.nodes.qos``); ``--default-qos`` gives them rmw's default instead
(KEEP_LAST 10), which reproduces the lost calls.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import platform
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dds_latency import _with_server  # noqa: E402  (bench/ is the script's directory)
from load_clients import run_load  # noqa: E402

RESULTS = ROOT / 'bench' / 'results' / 'service_load.md'
CLIENTS = (1, 4, 8, 16)
DURATIONS = {8: 60.0}
"""s per client count; the others run ``SHORT_DURATION``."""
SHORT_DURATION = 20.0
HEADER = ('| clients | calls | calls/s | p50 (ms) | p99 (ms) | lost |\n'
          '|---:|---:|---:|---:|---:|---:|')


def measure(clients, duration, timeout, default_qos, seed, domain_id=None, progress=print):
    """One planner process; one run per client count: rows (clients, calls, calls/s, p50, p99,
    lost) and the lost calls as (clients, client, call, sent at s)."""
    def body(node):
        rows, lost = [], []
        for n in clients:
            seconds = duration or DURATIONS.get(n, SHORT_DURATION)
            progress(f'  {n} client(s) for {seconds:g} s ...')
            result = run_load(n, seconds, timeout=timeout, seed=seed, default_qos=default_qos)
            rows.append(result.row())
            lost += [(n, *item) for item in result.lost]
            progress('  ' + format_row(result.row()))
        return rows, lost
    return _with_server(('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml'),
                        domain_id, body)


def format_row(row) -> str:
    clients, calls, rate, p50, p99, lost = row
    return f'| {clients} | {calls} | {rate:.1f} | {p50:.2f} | {p99:.2f} | {lost} |'


def report(rows, lost, args) -> str:
    qos = "rmw's default service QoS (KEEP_LAST 10)" if args.default_qos else \
        'the cell\'s service QoS (SERVICE_QOS: KEEP_LAST 1000, client and server)'
    load = ', '.join(f'{x:.1f}' for x in os.getloadavg())
    lines = ['# /plan_orientation under load (bench/service_load.py)', '',
             f'Python {platform.python_version()}, {platform.machine()}, '
             f'{len(os.sched_getaffinity(0))} CPU(s) (load average at the end {load}: '
             'the machine is shared, so rates vary between runs); planner node in its own '
             'process, every client a process of its own calling in a loop (one call at a '
             'time, a fresh random 5- to 12-vertex part each), clients on ' + qos + '. '
             f'A call not answered within {args.timeout:g} s is lost. '
             'calls/s is the total of all clients; p50 and p99 are per answered call.', '',
             HEADER, *[format_row(r) for r in rows]]
    if lost:
        lines += ['', 'Lost calls (clients in the run, client, call number, sent at s):', '',
                  ', '.join(f'({n}, {c}, {k}, {t:.1f})' for n, c, k, t in lost)]
    return '\n'.join(lines) + '\n'


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0],
                                     epilog=__doc__.split('\n\n', 1)[1])
    parser.add_argument('--clients', type=int, nargs='+', default=list(CLIENTS),
                        help='client counts to run (default: 1 4 8 16)')
    parser.add_argument('--duration', type=float, default=None,
                        help='s per client count (default: 60 with 8 clients, 20 otherwise)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='s a call may take before it counts as lost (default 10)')
    parser.add_argument('--default-qos', action='store_true',
                        help="clients with rmw's default service QoS (reproduces the losses)")
    parser.add_argument('--seed', type=int, default=0, help='seed of the random parts')
    parser.add_argument('--domain-id', type=int, default=None,
                        help='ROS_DOMAIN_ID of the run (default: one from the process id)')
    parser.add_argument('--out', default=str(RESULTS), help='results file')
    args = parser.parse_args(argv)
    rows, lost = measure(args.clients, args.duration, args.timeout, args.default_qos, args.seed,
                         args.domain_id)
    text = report(rows, lost, args)
    print(text)
    pathlib.Path(args.out).write_text(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
