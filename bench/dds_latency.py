#!/usr/bin/env python3
"""Service round-trip latency through DDS: a real plan service beside a trivial one.

Starts the planner node in its own process (as the orchestrator does), then times, in the same
run and interleaved, ``/plan_orientation`` for parts of several sizes and ``/planner/ping``
(std_srvs/Trigger, answered at once by the same node), so the planner's own share of the round
trip is visible. Each round calls every case once, in an order shuffled by a seeded RNG: a call
costs more after a bigger one (colder caches), and a fixed order would favour whichever case
follows the smallest. Two cases per size: *new part* (every call a different random part, so the
planner computes every plan: the cold path) and *same part* (one part asked for again and again,
as a cell does with its part types: the plan cache answers). Used by bench/plan_orientation.py;
runnable alone.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import random
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def percentile_ms(samples, q):
    return float(np.percentile(np.asarray(samples) * 1e3, q))


TRIVIAL = 'trivial (std_srvs/Trigger)'
WARMUP = 20
"""Untimed first rounds: they warm up discovery and allocation."""


def plan_label(n: int, kind: str) -> str:
    """Row label of /plan_orientation for an n-gon; ``kind`` is 'new part' or 'same part'."""
    return f'plan_orientation {n}-gon, {kind}'


def time_rounds(node, cases, calls: int, seed: int, progress) -> list[tuple]:
    """Round trips of every case, one call per case and round, in a seeded shuffled order.

    ``cases`` maps a label to (client, request for round i); the first label is the trivial
    service the others are compared with. Returns rows (label, p50 ms, p99 ms, p50 ratio).
    """
    from orienter_nodes.orchestrator.ros_client import call_service
    samples = {label: [] for label in cases}
    order = random.Random(seed)
    for i in range(calls + WARMUP):
        jobs = list(cases.items())
        order.shuffle(jobs)   # no case always follows the same one (caches, allocator)
        for label, (client, request) in jobs:
            t = time.perf_counter()
            response = call_service(node, client, request(i))
            if i >= WARMUP:
                samples[label].append(time.perf_counter() - t)
            assert response.success, response.message
        if progress and (i + 1) % 100 == 0:
            progress(f'  {i + 1}/{calls + WARMUP} rounds')
    base = percentile_ms(samples[next(iter(cases))], 50)
    return [(label, percentile_ms(s, 50), percentile_ms(s, 99), percentile_ms(s, 50) / base)
            for label, s in samples.items()]


def _with_server(spec_args, domain_id, body):
    """Start one server process (NodeSpec arguments), wait for it, run ``body(node)``, stop."""
    domain_id = domain_id if domain_id is not None else 150 + os.getpid() % 80
    os.environ['ROS_DOMAIN_ID'] = str(domain_id)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import rclpy

    from orienter_nodes.orchestrator.supervisor import Cell, NodeSpec, wait_until_ready
    spec = NodeSpec(*spec_args, ros_args=('--log-level', 'warn'),
                    ready_services=('/plan_orientation',))
    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[], domain_id=domain_id)
    node = rclpy.create_node('bench_dds_latency')
    cell = Cell(ROOT, domain_id, pathlib.Path(tempfile.mkdtemp()) / 'logs')
    try:
        cell.start(spec)
        wait_until_ready(node, cell, [spec], 30.0, progress=lambda m: None)
        return body(node)
    finally:
        cell.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


def _random_requests(n, count, rng):
    from orienter_interfaces.srv import PlanOrientation

    from orienter_nodes.geometry.shapes import random_convex_polygon
    from orienter_nodes.nodes.conversions import part_msg
    return [PlanOrientation.Request(part=part_msg(f'{n}-gon', random_convex_polygon(n, rng, 0.03)))
            for _ in range(count)]


def measure(sizes=(8, 32, 128), calls=300, domain_id=None, progress=print, seed=0):
    """The planner node (as the cell starts it): rows (label, p50 ms, p99 ms, p50 ratio)."""
    def body(node):
        from orienter_interfaces.srv import PlanOrientation
        from std_srvs.srv import Trigger
        from orienter_nodes.orchestrator.ros_client import service_client
        plan = service_client(node, PlanOrientation, '/plan_orientation')
        ping = service_client(node, Trigger, '/planner/ping')
        rng = np.random.default_rng(1)
        cases = {TRIVIAL: (ping, lambda i: Trigger.Request())}
        for n in sizes:
            fresh = _random_requests(n, calls + WARMUP, rng)
            same = _random_requests(n, 1, rng)[0]
            cases[plan_label(n, 'new part')] = (plan, fresh.__getitem__)
            cases[plan_label(n, 'same part')] = (plan, lambda i, r=same: r)
        return time_rounds(node, cases, calls, seed, progress)
    return _with_server(('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml'),
                        domain_id, body)


def measure_message_floor(n=32, calls=300, domain_id=None, progress=print, seed=0):
    """Trivial, a PlanOrientation handler that does nothing, and the real service, in one
    planner node (bench/message_floor_server.py): rows as ``measure``. The second row is what
    rclpy's message conversion costs; the third minus the second is the planner's share."""
    def body(node):
        from orienter_interfaces.srv import PlanOrientation
        from std_srvs.srv import Trigger
        from orienter_nodes.orchestrator.ros_client import service_client
        fresh = _random_requests(n, calls + WARMUP, np.random.default_rng(2))
        cases = {
            TRIVIAL: (service_client(node, Trigger, '/planner/ping'), lambda i: Trigger.Request()),
            f'PlanOrientation {n}-gon, handler does nothing': (
                service_client(node, PlanOrientation, '/null_plan_orientation'),
                fresh.__getitem__),
            plan_label(n, 'new part'): (
                service_client(node, PlanOrientation, '/plan_orientation'), fresh.__getitem__),
        }
        return time_rounds(node, cases, calls, seed, progress)
    return _with_server(('planner', 'bench.message_floor_server', 'config/planner.yaml'),
                        domain_id, body)


def table(rows) -> str:
    lines = ['| service | p50 (ms) | p99 (ms) | p50 ratio to trivial |', '|---|---:|---:|---:|']
    lines += [f'| {label} | {p50:.3f} | {p99:.3f} | {ratio:.2f} |'
              for label, p50, p99, ratio in rows]
    return '\n'.join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--calls', type=int, default=300, help='timed calls per service')
    parser.add_argument('--sizes', type=int, nargs='+', default=[8, 32, 128],
                        help='part sizes (hull vertices) to time')
    parser.add_argument('--seed', type=int, default=0, help='seed of the call order')
    parser.add_argument('--out', default=str(ROOT / 'bench' / 'results' / 'dds_latency.md'))
    args = parser.parse_args(argv)
    text = (table(measure(tuple(args.sizes), args.calls, seed=args.seed)) + '\n\n'
            + table(measure_message_floor(32, args.calls, seed=args.seed)))
    print(text)
    pathlib.Path(args.out).write_text(text + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
