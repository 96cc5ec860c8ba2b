"""Load on ``/plan_orientation``: several client processes calling it in a loop, calls counted.

Part of the service-load benchmark (``bench/service_load.py``), not a benchmark of its own; the
load test (``test/test_service_load.py``) loads it by its path. Each client is its own process
(own DDS participant, as separate cell programs are), started as
``python bench/load_clients.py --worker``. It waits until the service is visible, reports
ready, and on ``go <duration>`` calls the service with a fresh small random part for that many
seconds, one call at a time; a call not answered within the per-call timeout is *lost* (a late
answer to it is never counted). At the end it prints one JSON line: its latencies and the send
time of every lost call. ``run_load`` starts the clients, releases them together and collects
the lines; the benchmark and the load test are built on it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import json
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np

SERVICE = '/plan_orientation'
VERTICES = (5, 12)
"""Vertex count range of the random convex parts (small parts: the service is fast)."""
PART_RADIUS = 0.03
"""Circumradius (m) of the random parts."""
READY_TIMEOUT = 60.0
"""s a client waits for the service to appear (8 processes starting at once on 2 busy cores)."""
EXIT_GRACE = 10.0
"""s a client may take to exit after its report before it is killed."""


@dataclass
class LoadResult:
    """What the clients of one run saw."""

    clients: int
    duration: float                                      # s, measured from the common start
    latencies: list[float] = field(default_factory=list)  # s, answered calls
    lost: list[tuple[int, int, float]] = field(default_factory=list)  # (client, call, sent at)

    @property
    def calls(self) -> int:
        return len(self.latencies) + len(self.lost)

    def percentile_ms(self, q: float) -> float:
        return float(np.percentile(np.asarray(self.latencies) * 1e3, q)) \
            if self.latencies else float('nan')

    def row(self) -> tuple:
        """(clients, calls, calls/s, p50 ms, p99 ms, lost)."""
        return (self.clients, self.calls, self.calls / self.duration,
                self.percentile_ms(50), self.percentile_ms(99), len(self.lost))


def _worker(index: int, timeout: float, seed: int, default_qos: bool) -> int:
    """One client process: ready, wait for ``go <duration>``, call in a loop, print JSON."""
    import rclpy
    from orienter_interfaces.srv import PlanOrientation

    from orienter_nodes.geometry.shapes import random_convex_polygon
    from orienter_nodes.nodes.conversions import part_msg
    from orienter_nodes.orchestrator.ros_client import (
        call_service, CallTimeout, ServerGone, service_client)

    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[])
    node = rclpy.create_node(f'load_client_{index}')
    client = node.create_client(PlanOrientation, SERVICE) if default_qos else \
        service_client(node, PlanOrientation, SERVICE)
    rng = np.random.default_rng([seed, index])
    try:
        if not client.wait_for_service(timeout_sec=READY_TIMEOUT):
            print(json.dumps({'error': f'{SERVICE} is not available'}), flush=True)
            return 1
        print('ready', flush=True)
        word, duration = sys.stdin.readline().split()
        assert word == 'go', word
        start = time.monotonic()
        end = start + float(duration)
        latencies, lost = [], []
        while time.monotonic() < end:
            call = len(latencies) + len(lost)
            n = int(rng.integers(VERTICES[0], VERTICES[1] + 1))
            # The call number in the part name finds the call in the planner's debug log.
            request = PlanOrientation.Request(part=part_msg(
                f'load_{index}_{call}', random_convex_polygon(n, rng, PART_RADIUS)))
            sent = time.monotonic()
            try:
                response = call_service(node, client, request, timeout=timeout)
            except ServerGone as exc:
                print(json.dumps({'error': str(exc)}), flush=True)
                return 1
            except CallTimeout:
                lost.append((call, sent - start))
                continue
            if not response.success:
                print(json.dumps({'error': response.message}), flush=True)
                return 1
            latencies.append(time.monotonic() - sent)
        print(json.dumps({'latencies': latencies, 'lost': lost,
                          'duration': time.monotonic() - start}), flush=True)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def run_load(clients: int, duration: float, timeout: float = 10.0, seed: int = 0,
             default_qos: bool = False) -> LoadResult:
    """Start ``clients`` client processes on this process's ROS_DOMAIN_ID, release them
    together for ``duration`` s and collect what they saw.

    The clients use ``SERVICE_QOS``; ``default_qos`` gives them rmw's default service QoS
    instead (KEEP_LAST 10), which loses calls under load (see ``nodes.qos``).
    """
    argv = [sys.executable, str(pathlib.Path(__file__).resolve()), '--worker',
            '--timeout', str(timeout),
            '--seed', str(seed)] + (['--default-qos'] if default_qos else [])
    procs = [subprocess.Popen(argv + ['--index', str(i)], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
             for i in range(clients)]
    try:
        for proc in procs:    # a client gives up after READY_TIMEOUT without the service
            line = proc.stdout.readline().strip()
            if line != 'ready':
                raise RuntimeError(f'a load client did not get ready: {line!r}')
        for proc in procs:
            proc.stdin.write(f'go {duration}\n')
            proc.stdin.flush()
        result = LoadResult(clients, duration)
        for i, proc in enumerate(procs):
            report = json.loads(_report_line(proc, duration + timeout + 60.0) or '{}')
            if 'latencies' not in report:
                raise RuntimeError(f'load client {i}: {report.get("error", "no report")}')
            result.latencies += report['latencies']
            result.lost += [(i, *t) for t in report['lost']]
            result.duration = max(result.duration, report['duration'])
        return result
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()


def _report_line(proc: subprocess.Popen, timeout: float) -> str:
    """The client's report (its JSON line), waiting at most ``timeout`` s for it; then its exit,
    at most ``EXIT_GRACE`` s: a client stuck in rclpy's shutdown after its report is killed (and
    said so on stderr), it does not hold up the run."""
    watchdog = threading.Timer(timeout, proc.kill)
    watchdog.start()
    try:
        line = proc.stdout.readline()
        while line and not line.startswith('{'):
            line = proc.stdout.readline()
    finally:
        watchdog.cancel()
    try:
        proc.wait(timeout=EXIT_GRACE)
    except subprocess.TimeoutExpired:
        print(f'load client pid {proc.pid} did not exit {EXIT_GRACE:g} s after its report; '
              'killed', file=sys.stderr)
        proc.kill()
        proc.wait()
    return line.strip()


def main(argv=None) -> int:
    import argparse
    parser = argparse.ArgumentParser(
        description='One load client of /plan_orientation, started by run_load (the service '
        'load benchmark, bench/service_load.py): prints ready, waits for "go <seconds>" on '
        'stdin, calls in a loop and prints its latencies and lost calls as one JSON line.')
    parser.add_argument('--worker', action='store_true', required=True,
                        help='run as a client process (the only mode)')
    parser.add_argument('--index', type=int, required=True, help='client number (node name)')
    parser.add_argument('--timeout', type=float, required=True,
                        help='s before an unanswered call counts as lost')
    parser.add_argument('--seed', type=int, default=0, help='seed of the random parts')
    parser.add_argument('--default-qos', action='store_true',
                        help="rmw's default service QoS instead of SERVICE_QOS")
    args = parser.parse_args(argv)
    return _worker(args.index, args.timeout, args.seed, args.default_qos)


if __name__ == '__main__':
    sys.exit(main())
