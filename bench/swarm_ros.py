#!/usr/bin/env python3
"""The hex swarm through ROS: where a round's time goes, and rounds/s end to end.

``profile`` (no DDS between processes): the cost per round of each part of a round for n
modules, measured one at a time --

* the world's own work: ``GatheredRun.step`` (apply the moves, check them) and the sensing of
  every module (``ReconfigurationRun.sensing``), from a real run of the core;
* the modules' decisions (``ModuleController.decide``), which the host processes share;
* building the messages (``sensing_msg``, ``intent_to_msg``, ``move_from_intent``) and
  serialising them (``rclpy.serialization``);
* the executor: n module nodes in one process, each with its own subscription, one message to
  each per round, with the ``SingleThreadedExecutor`` and the ``EventsExecutor``.

``run`` (real processes, one DDS domain): ``hex_world`` and the module host processes, one
``hex/reconfigure`` goal on a seeded band goal; prints rounds/s, violations, and whether the
accepted moves are identical, round by round and module by module, to the core's
(``swarm.fast_engine.simulate_fast``).  Acceptance (issue): 100 module nodes at >= 25 rounds/s;
500 module nodes complete with 0 violations and the core's moves.  Results go to
``bench/results/swarm_ros.md`` by hand (the numbers depend on the machine's load).
"""

from __future__ import annotations

import argparse
import math
import os
import random
import tempfile
import time
from pathlib import Path

from orienter_nodes.swarm.controller import ModuleController
from orienter_nodes.swarm.fast_engine import simulate_fast
from orienter_nodes.swarm.gathering import GatheredRun
from orienter_nodes.swarm.goals import band_goal
from orienter_nodes.swarm.run import ReconfigurationRun

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_DOMAIN = 62


def _ms(seconds: float, rounds: int) -> str:
    return f'{1000 * seconds / max(rounds, 1):7.2f} ms/round'


def profile_core(n: int, seed: int, rounds: int) -> dict[str, float]:
    """Seconds per round of the world's work, the decisions and the messages, for n modules."""
    from rclpy.serialization import serialize_message
    from orienter_nodes.nodes.conversions import intent_to_msg, move_from_intent, sensing_msg
    goal = band_goal(n, random.Random(seed))
    run = ReconfigurationRun(goal)
    g = GatheredRun(1, run, 1e9, 1e9)
    controllers = [ModuleController(i, c, run.goal, n) for i, c in enumerate(run.start)]
    spent = dict.fromkeys(('world: step', 'world: sensing', 'modules: decide',
                           'messages: build', 'messages: serialise'), 0.0)
    for i in range(n):
        g.round.add(i, None)
    g.close_round(lambda: True)
    done = 0
    while g.ending is None and done < rounds:
        r = g.next_round()
        t0 = time.perf_counter()
        sensed = [run.sensing(i) for i in range(n)]
        t1 = time.perf_counter()
        msgs = [sensing_msg(1, r, *s) for s in sensed]
        t2 = time.perf_counter()
        wire = [serialize_message(m) for m in msgs]
        t3 = time.perf_counter()
        moves = [ctrl.decide(r, *s) for ctrl, s in zip(controllers, sensed)]
        t4 = time.perf_counter()
        intents = [intent_to_msg(1, r, i, m) for i, m in enumerate(moves)]
        t4b = time.perf_counter()
        wire += [serialize_message(m) for m in intents]
        t5 = time.perf_counter()
        for i, m in enumerate(intents):
            g.round.add(i, m)
        _, gathered = g.close_round(lambda: True)
        t6 = time.perf_counter()
        g.step(gathered, move_from_intent)
        t7 = time.perf_counter()
        spent['world: sensing'] += t1 - t0
        spent['messages: build'] += (t2 - t1) + (t4b - t4)
        spent['messages: serialise'] += (t3 - t2) + (t5 - t4b)
        spent['modules: decide'] += t4 - t3
        spent['world: step'] += t7 - t5
        del wire
        done += 1
    return {k: v / max(done, 1) for k, v in spent.items()}


def profile_executor(n: int, rounds: int) -> dict[str, float]:
    """Seconds per round to deliver one message to each of n nodes of one process."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental import EventsExecutor
    from orienter_interfaces.msg import ModuleSensing
    from orienter_nodes.nodes import qos
    out = {}
    for kind in (SingleThreadedExecutor, EventsExecutor):
        executor = kind()
        source = rclpy.create_node('bench_source')
        executor.add_node(source)
        got = [0]
        nodes, pubs = [], []
        for i in range(n):
            node = rclpy.create_node(f'bench_module_{i}', start_parameter_services=False,
                                     enable_rosout=False)
            node.create_subscription(ModuleSensing, f'bench/module_{i}/sensing',
                                     lambda m: got.__setitem__(0, got[0] + 1), qos.SWARM_SENSING)
            pubs.append(source.create_publisher(ModuleSensing, f'bench/module_{i}/sensing',
                                                qos.SWARM_SENSING))
            executor.add_node(node)
            nodes.append(node)
        deadline = time.monotonic() + 30.0
        while any(p.get_subscription_count() == 0 for p in pubs) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        start = time.perf_counter()
        for r in range(rounds):
            got[0] = 0
            for p in pubs:
                p.publish(ModuleSensing(run=1, round=r + 1))
            while got[0] < n:
                executor.spin_once(timeout_sec=1.0)
        out[f'executor: {kind.__name__}'] = (time.perf_counter() - start) / rounds
        for node in nodes + [source]:
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
    return out


def profile(n: int, seed: int, rounds: int, domain: int) -> None:
    import rclpy
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    print(f'where a round goes, n = {n} (mean over up to {rounds} rounds; one core each)')
    for part, seconds in profile_core(n, seed, rounds).items():
        print(f'  {part:<40} {_ms(seconds, 1)}')
    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[], domain_id=domain)
    try:
        for part, seconds in profile_executor(n, rounds).items():
            print(f'  {part:<40} {_ms(seconds, 1)}  (publish + deliver + callbacks, in process)')
    finally:
        rclpy.try_shutdown()


def ros_run(node, n: int, processes: int, goal, timeout: float, domain: int,
            world_args: tuple = ()) -> dict:
    """Start hex_world and ``processes`` module hosts, reconfigure once; the totals."""
    from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs, reconfigure
    from orienter_nodes.orchestrator.supervisor import Cell, NodeSpec, wait_until_ready
    world = NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                     ros_args=tuple(world_args), ready_actions=('/hex/reconfigure',))
    specs = [world] + module_host_specs(n, processes)
    with Cell(ROOT, domain, Path(tempfile.mkdtemp(prefix='bench_swarm_ros_'))) as cell:
        t0 = time.perf_counter()
        pids = [cell.start(spec).pid for spec in specs]
        wait_until_ready(node, cell, specs[:1], 60.0, progress=lambda m: None)
        startup = time.perf_counter() - t0
        before = [cpu_seconds(pid) for pid in pids]
        start = time.perf_counter()
        accepted, result = reconfigure(node, goal, '', timeout)
        elapsed = time.perf_counter() - start
        cpu = [cpu_seconds(pid) - b for pid, b in zip(pids, before)]
    wait_graph(node, lambda: '/hex/reconfigure/_action/send_goal' not in
               {name for name, _ in node.get_service_names_and_types()})
    return dict(accepted=accepted, result=result, seconds=elapsed, startup=startup,
                world_cpu=cpu[0], hosts_cpu=sum(cpu[1:]))


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of a process so far (Linux /proc)."""
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def wait_graph(node, condition, timeout: float = 60.0) -> None:
    """Spin ``node`` until ``condition()`` holds on its view of the ROS graph (or the timeout)."""
    import rclpy
    deadline = time.perf_counter() + timeout
    while not condition() and time.perf_counter() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)


def same_moves_as_core(goal, result) -> bool:
    """The accepted moves over ROS equal the core's, round by round and module by module."""
    core = simulate_fast(goal, record=True)
    ros = sorted((m.round, m.module_id, m.direction, (m.pivot.x, m.pivot.y))
                 for m in result.accepted_moves)           # the world logs in arrival order
    return ros == sorted((r, m.module_id, m.direction, tuple(m.pivot))
                         for r, m in core.accepted_moves)


def run(sizes: list[int], per_process: int, seed: int, timeout: float, domain: int) -> None:
    import rclpy
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[], domain_id=domain)
    node = rclpy.create_node('bench_swarm_ros')
    print('| n | host processes | outcome | rounds | moves | violations | wall time (s) | '
          'rounds/s | CPU ms/round: world | CPU ms/round: all hosts | moves identical to the '
          'core | start-up (s) |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|')
    try:
        for n in sizes:
            goal = sorted(band_goal(n, random.Random(seed)))
            processes = max(1, math.ceil(n / per_process))
            got = ros_run(node, n, processes, goal, timeout, domain)
            result = got['result']
            ok = got['accepted'] and result.success
            outcome = 'complete' if ok else f'failed: {result.message}'
            same = same_moves_as_core(goal, result) if ok else False
            print(f"| {n} | {processes} | {outcome} | {result.rounds} | {result.moves} | "
                  f"{result.violations} | {got['seconds']:.2f} | "
                  f"{result.rounds / got['seconds']:.1f} | "
                  f"{1000 * got['world_cpu'] / max(result.rounds, 1):.1f} | "
                  f"{1000 * got['hosts_cpu'] / max(result.rounds, 1):.1f} | "
                  f"{'yes' if same else 'NO'} | "
                  f"{got['startup']:.1f} |", flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('what', choices=('profile', 'run'), help='profile the parts of a round, '
                        'or run reconfigurations end to end')
    parser.add_argument('--sizes', type=int, nargs='+', default=[100, 500],
                        help='module counts (default 100 500; profile uses the first)')
    parser.add_argument('--modules-per-process', type=int, default=50,
                        help='module nodes per host process (default 50)')
    parser.add_argument('--rounds', type=int, default=100,
                        help='rounds measured by profile (default 100)')
    parser.add_argument('--seed', type=int, default=1, help='seed of the band goals')
    parser.add_argument('--timeout', type=float, default=1800.0,
                        help='seconds one reconfiguration may take (default 1800)')
    parser.add_argument('--domain', type=int, default=DEFAULT_DOMAIN,
                        help=f'ROS domain id (default {DEFAULT_DOMAIN})')
    args = parser.parse_args()
    print(f'load average {", ".join(f"{v:.1f}" for v in os.getloadavg())}')
    if args.what == 'profile':
        profile(args.sizes[0], args.seed, args.rounds, args.domain)
    else:
        run(args.sizes, args.modules_per_process, args.seed, args.timeout, args.domain)


if __name__ == '__main__':
    main()
