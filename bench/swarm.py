#!/usr/bin/env python3
"""Swarm benchmark: the core simulation and the ROS cell, time against n.

Core section (``core_section``): wall time to completion, rounds and moves of the ROS-free
simulation for n = 10 ... 100,000 on constructive admissible ``band_goal`` goals (moves grow as
n^2), with the fast engine (``swarm.fast_engine``) for every n and the reference
(``swarm.simulate``) up to ``--reference-max``; each run stops at ``--time-limit`` seconds and
reports how far it got (modules in goal cells). The fast rows give the speed-up over the
reference run of the same goal. Acceptance: 10,000 modules complete in under 60 s with the fast
engine, 0 violations; the 100,000-module row says how far that size gets in 10 minutes.
ROS section (``ros_section``): wall time end to end through ROS for n = 12, 50, 100: the
``hex_world`` node and ceil(n / MODULES_PER_PROCESS)
module host processes (one node per module), one ``hex/reconfigure`` goal (12: the default goal;
otherwise a seeded band goal). "wall time" is the action (handshake + rounds); "start-up" the
processes until the action server and every module's sensing subscription are visible (the next
size waits until the previous world has left the graph). Acceptance: 100 module nodes complete a
reconfiguration. Prints a markdown table and writes bench/results/swarm.md; a section that is not
run keeps its rows from the existing file, and so does a core size that is not run.
"""

from __future__ import annotations

import argparse
import os
import random
import time
from pathlib import Path

from orienter_nodes.swarm.fast_engine import simulate_fast
from orienter_nodes.swarm.goals import band_goal
from orienter_nodes.swarm.simulate import simulate

RESULTS = Path(__file__).resolve().parent / 'results' / 'swarm.md'
DEFAULT_SIZES = [10, 30, 100, 300, 1000, 3000, 10000, 100000]
REFERENCE_MAX = 1000
ROS_SIZES = [12, 50, 100]
ROS_ACCEPTANCE_N = 100
MODULES_PER_PROCESS = 25
ROS_DOMAIN = 61
ACCEPTANCE_N = 10000
ACCEPTANCE_SECONDS = 60.0
HEADER = ['section', 'n', 'outcome', 'rounds', 'moves', 'violations', 'wall time (s)',
          'rounds/s', 'time ratio to previous n', 'speed-up over reference']
CORE_FAST, CORE_REFERENCE = 'core fast', 'core reference'


def timed_run(engine: str, goal, time_limit: float) -> tuple[dict, float, bool]:
    """Run one engine on ``goal`` for at most ``time_limit`` s: (totals, seconds, finished)."""
    reached = {}
    start = time.perf_counter()

    def record(world):
        reached.update(rounds=world.round, moves=world.moves, violations=world.violations,
                       on_goal=world.on_goal)
        if time.perf_counter() - start > time_limit:
            raise TimeoutError
    try:
        if engine == CORE_FAST:
            result = simulate_fast(goal, progress=record)
        else:
            result = simulate(goal, progress=lambda report, world: record(world))
    except TimeoutError:
        return reached, time.perf_counter() - start, False
    reached['outcome'] = result.outcome
    return reached, time.perf_counter() - start, True


def core_section(sizes: list[int], time_limit: float, seed: int,
                 reference_max: int = REFERENCE_MAX) -> list[list]:
    """Both engines on one band goal per size (the reference up to ``reference_max``)."""
    rows, previous = [], {}
    rng = random.Random(seed)
    for n in sizes:
        goal = band_goal(n, rng)
        seconds = {}
        for engine in (CORE_REFERENCE, CORE_FAST):
            if engine == CORE_REFERENCE and n > reference_max:
                continue
            reached, elapsed, finished = timed_run(engine, goal, time_limit)
            outcome = reached['outcome'] if finished else (
                f"stopped at the time limit {time_limit:g} s with {reached['on_goal']} of {n} "
                'modules in goal cells')
            ratio = f'{elapsed / previous[engine]:.1f}' if finished and previous.get(engine) \
                else ''
            speed_up = f'{seconds[CORE_REFERENCE] / elapsed:.1f}' if finished and \
                CORE_REFERENCE in seconds and engine == CORE_FAST else ''
            if finished:
                previous[engine] = seconds[engine] = elapsed
            rows.append([engine, n, outcome, reached['rounds'], reached['moves'],
                         reached['violations'], f'{elapsed:.2f}',
                         f"{reached['rounds'] / elapsed:.0f}", ratio, speed_up])
            print(' | '.join(str(v) for v in rows[-1]), flush=True)
    return rows


def ros_section(sizes: list[int], seed: int, per_process: int = MODULES_PER_PROCESS,
                timeout: float = 600.0) -> list[list]:
    """Reconfigure through ROS for each size: real node processes, one DDS domain."""
    import math
    import tempfile
    os.environ['ROS_DOMAIN_ID'] = str(ROS_DOMAIN)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import rclpy
    from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs, reconfigure
    from orienter_nodes.orchestrator.supervisor import Cell, NodeSpec, wait_until_ready
    from orienter_nodes.swarm.goals import default_goal
    world = NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                     ready_actions=('/hex/reconfigure',))
    root = Path(__file__).resolve().parents[1]
    from orienter_nodes.nodes.dds_profile import use_project_profile
    use_project_profile()       # as every process of the product does
    rclpy.init(args=[], domain_id=ROS_DOMAIN)
    node = rclpy.create_node('bench_swarm')
    rows, previous, rng = [], None, random.Random(seed)
    try:
        for n in sizes:
            goal = default_goal() if n == 12 else sorted(band_goal(n, rng))
            specs = [world] + module_host_specs(n, max(1, math.ceil(n / per_process)))
            with Cell(root, ROS_DOMAIN, Path(tempfile.mkdtemp(prefix='bench_swarm_'))) as cell:
                t0 = time.perf_counter()
                for spec in specs:
                    cell.start(spec)
                wait_until_ready(node, cell, specs[:1], 60.0, progress=lambda m: None)
                _wait_graph(node, lambda: all(node.count_subscribers(
                    f'/hex/module_{i}/sensing') > 0 for i in range(n)))
                startup = time.perf_counter() - t0
                start = time.perf_counter()
                accepted, result = reconfigure(node, goal, '', timeout)
                elapsed = time.perf_counter() - start
            _wait_graph(node, lambda: '/hex/reconfigure/_action/send_goal' not in
                        {name for name, _ in node.get_service_names_and_types()})
            outcome = 'complete' if accepted and result.success else \
                f'failed: {result.message if accepted else "goal rejected"}'
            ratio = f'{elapsed / previous:.1f}' if previous else ''
            previous = elapsed
            rows.append([f'ros ({len(specs) - 1} host processes, start-up {startup:.1f} s)', n,
                         outcome, result.rounds, result.moves, result.violations,
                         f'{elapsed:.2f}', f'{result.rounds / elapsed:.0f}', ratio, ''])
            print(' | '.join(str(v) for v in rows[-1]), flush=True)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return rows


def _wait_graph(node, condition, timeout: float = 60.0) -> None:
    """Spin ``node`` until ``condition()`` holds on its view of the ROS graph (or the timeout)."""
    import rclpy
    deadline = time.perf_counter() + timeout
    while not condition() and time.perf_counter() < deadline:
        rclpy.spin_once(node, timeout_sec=0.1)


def ros_acceptance(rows: list[list]) -> str:
    """Verdict on the ROS acceptance criterion."""
    for row in rows:
        if str(row[0]).startswith('ros') and row[1] == ROS_ACCEPTANCE_N:
            ok = row[2] == 'complete' and row[5] == 0
            return (f'Acceptance (ROS, {ROS_ACCEPTANCE_N} module nodes complete a '
                    f'reconfiguration, 0 violations): {"PASS" if ok else "FAIL"} ({row[6]} s)')
    return f'Acceptance (ROS, n = {ROS_ACCEPTANCE_N}): not run'


def previous_rows(path: Path, section: str) -> list[list]:
    """Rows of ``section`` ('core' or 'ros') from an earlier results file, as strings."""
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if len(cells) == len(HEADER) - 1:           # a file from before the speed-up column
            cells.append('')
        if line.startswith('|') and cells[0].startswith(section) and len(cells) == len(HEADER):
            cells[1] = int(cells[1])
            if cells[5].isdigit():
                cells[5] = int(cells[5])
            rows.append(cells)
    return rows


def table(rows: list[list]) -> str:
    """Markdown table."""
    lines = ['| ' + ' | '.join(HEADER) + ' |', '|' + '---|' * len(HEADER)]
    lines += ['| ' + ' | '.join(str(v) for v in row) + ' |' for row in rows]
    return '\n'.join(lines)


def acceptance(rows: list[list]) -> str:
    """Verdict on the core acceptance criterion."""
    for row in rows:
        if row[0] == CORE_FAST and row[1] == ACCEPTANCE_N and row[2] == 'complete':
            ok = float(row[6]) < ACCEPTANCE_SECONDS and row[5] == 0
            return (f'Acceptance (core, n = {ACCEPTANCE_N} in < {ACCEPTANCE_SECONDS:g} s, '
                    f'0 violations): {"PASS" if ok else "FAIL"} ({row[6]} s)')
    return f'Acceptance (core, n = {ACCEPTANCE_N}): not run to completion'


def main() -> None:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--sizes', type=int, nargs='+', default=DEFAULT_SIZES,
                        help='module counts (default: 10 30 100 300 1000 3000 10000 100000)')
    parser.add_argument('--time-limit', type=float, default=600.0,
                        help='seconds each core run may take before it is stopped and its '
                        'progress reported (default 600)')
    parser.add_argument('--reference-max', type=int, default=REFERENCE_MAX,
                        help='largest n the reference engine runs for (default 1000)')
    parser.add_argument('--seed', type=int, default=1, help='random seed of the goals')
    parser.add_argument('--output', type=Path, default=RESULTS, help='markdown output file')
    parser.add_argument('--sections', nargs='+', choices=('core', 'ros'), default=['core', 'ros'],
                        help='sections to run (default both); the others keep their rows from '
                        'the existing output file, and so do the core sizes not run')
    parser.add_argument('--ros-sizes', type=int, nargs='+', default=ROS_SIZES,
                        help='module counts of the ROS section (default: 12 50 100)')
    parser.add_argument('--modules-per-process', type=int, default=MODULES_PER_PROCESS,
                        help='module nodes per host process in the ROS section (default 25)')
    args = parser.parse_args()
    load_average = ', '.join(f'{v:.1f}' for v in os.getloadavg())
    core = previous_rows(args.output, 'core')
    if 'core' in args.sections:
        fresh = core_section(args.sizes, args.time_limit, args.seed, args.reference_max)
        core = sorted([row for row in core if row[1] not in args.sizes] + fresh,
                      key=lambda row: (row[1], row[0] != CORE_REFERENCE))
    ros = ros_section(args.ros_sizes, args.seed, args.modules_per_process) \
        if 'ros' in args.sections else previous_rows(args.output, 'ros')
    rows = core + ros
    text = ('# Swarm benchmark\n\nCore: ROS-free simulation, band goals (NE/SE substrate path '
            'with runs of up to 3 cells above and below), the fast engine and the reference '
            'on the same goal; the load average of the shared machine when the latest core run '
            f'(n = {", ".join(map(str, args.sizes))}) started was {load_average}. ROS: hex_world + one node per module, '
            f'{args.modules_per_process} module nodes per host process, wall time of the '
            'Reconfigure action (handshake + rounds) on this 2-core machine.\n\n'
            + table(rows) + '\n\n' + acceptance(rows) + '\n\n' + ros_acceptance(rows) + '\n')
    print(text)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(text)


if __name__ == '__main__':
    main()
