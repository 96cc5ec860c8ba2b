#!/usr/bin/env python3
"""Service round-trip latency through DDS: a real plan service beside a trivial one.

Starts the planner node in its own process (as the orchestrator does), then times, in the same
run and interleaved, ``/plan_orientation`` for parts of several sizes and ``/planner/ping``
(std_srvs/Trigger, answered at once by the same node), so the planner's own share of the round
trip is visible. Two cases per size: *new part* (every call a different random part, so the
planner computes every plan: the cold path) and *same part* (one part asked for again and again,
as a cell does with its part types: the plan cache answers). Used by bench/plan_orientation.py;
runnable alone.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def percentile_ms(samples, q):
    return float(np.percentile(np.asarray(samples) * 1e3, q))


def measure(sizes=(8, 32, 128), calls=300, domain_id=None, progress=print):
    """Return rows (label, p50 ms, p99 ms, ratio of p50 to the trivial service's p50)."""
    domain_id = domain_id if domain_id is not None else 150 + os.getpid() % 80
    os.environ['ROS_DOMAIN_ID'] = str(domain_id)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import rclpy
    from orienter_interfaces.srv import PlanOrientation
    from std_srvs.srv import Trigger

    from orienter_nodes.geometry.shapes import random_convex_polygon
    from orienter_nodes.nodes.common import part_msg
    from orienter_nodes.orchestrator.ros_client import call_service
    from orienter_nodes.orchestrator.supervisor import Cell, NodeSpec, wait_until_ready

    spec = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                    ros_args=('--log-level', 'warn'),
                    ready_services=('/plan_orientation', '/planner/ping'))
    rclpy.init(args=[], domain_id=domain_id)
    node = rclpy.create_node('bench_dds_latency')
    cell = Cell(ROOT, domain_id, pathlib.Path(tempfile.mkdtemp()) / 'logs')
    try:
        cell.start(spec)
        wait_until_ready(node, cell, [spec], 30.0, progress=lambda m: None)
        plan_client = node.create_client(PlanOrientation, '/plan_orientation')
        ping_client = node.create_client(Trigger, '/planner/ping')
        rng = np.random.default_rng(1)

        def request(n):
            return PlanOrientation.Request(part=part_msg(f'{n}-gon', random_convex_polygon(
                n, rng, 0.03)))

        warmup = 20
        fresh = {n: [request(n) for _ in range(calls + warmup)] for n in sizes}
        same = {n: request(n) for n in sizes}
        trivial = 'trivial (std_srvs/Trigger)'
        samples = {trivial: []}
        for n in sizes:
            samples[f'plan_orientation {n}-gon, new part'] = []
            samples[f'plan_orientation {n}-gon, same part'] = []
        for i in range(calls + warmup):   # the first rounds warm up discovery and allocation
            timed = i >= warmup
            t = time.perf_counter()
            call_service(node, ping_client, Trigger.Request())
            if timed:
                samples[trivial].append(time.perf_counter() - t)
            for n in sizes:
                for label, req in ((f'plan_orientation {n}-gon, new part', fresh[n][i]),
                                   (f'plan_orientation {n}-gon, same part', same[n])):
                    t = time.perf_counter()
                    response = call_service(node, plan_client, req)
                    if timed:
                        samples[label].append(time.perf_counter() - t)
                    assert response.success, response.message
            if progress and (i + 1) % 100 == 0:
                progress(f'  {i + 1}/{calls + warmup} rounds')
        base = percentile_ms(samples[trivial], 50)
        return [(label, percentile_ms(s, 50), percentile_ms(s, 99),
                 percentile_ms(s, 50) / base) for label, s in samples.items()]
    finally:
        cell.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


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
    parser.add_argument('--out', default=str(ROOT / 'bench' / 'results' / 'dds_latency.md'))
    args = parser.parse_args(argv)
    text = table(measure(tuple(args.sizes), args.calls))
    print(text)
    pathlib.Path(args.out).write_text(text + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
