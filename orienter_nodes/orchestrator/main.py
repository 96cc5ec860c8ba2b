"""``orienter_cell``: run the whole cell from one command (no launch files).

Starts every node process listed in the cell configuration on one ROS domain, waits until their
services are up, runs the scenarios through the real interfaces, prints a report and stops
everything. Ctrl-C stops the cell cleanly at any point. With ``--keep-running`` the cell stays up
after the scenarios so that other software can call its services, until Ctrl-C.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import pathlib
import signal
import sys
import time
import zlib

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.dds_profile import use_project_profile
from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator import scenarios as scenario_registry
from orienter_nodes.orchestrator.health import CellHealth
from orienter_nodes.orchestrator.recorder_watch import wait_for_recorder
from orienter_nodes.orchestrator.supervisor import Cell, ChildDied, wait_until_ready

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]

VIEW_NODE = 'cell_view'
"""The node of cell.yaml that draws the scene (and serves Foxglove with ``--foxglove``)."""

FOXGLOVE_PORT = 8765
"""Foxglove's usual WebSocket port, the default of ``--foxglove``."""

RECORDER_CATCH_UP = 30.0
"""s the recorder gets, once the nodes are ready, to subscribe to every topic they publish."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog='orienter_cell', description=__doc__.split('\n\n')[0],
                                     epilog=__doc__.split('\n\n', 1)[1])
    parser.add_argument('--config', default=str(REPO_ROOT / 'config' / 'cell.yaml'),
                        help='cell configuration (default: config/cell.yaml)')
    parser.add_argument('--scenario', action='append', metavar='NAME',
                        help="run only this scenario (repeatable; default: those in the config; "
                        "'none' runs none, with --keep-running the cell is up in seconds)")
    parser.add_argument('--list-scenarios', action='store_true', help='list scenarios and exit')
    parser.add_argument('--domain-id', type=int, default=None,
                        help="ROS_DOMAIN_ID for the cell (default: $ROS_DOMAIN_ID, else the "
                        "config's domain_id, 42)")
    parser.add_argument('--discovery-range', choices=('localhost', 'subnet'), default='localhost',
                        help='ROS_AUTOMATIC_DISCOVERY_RANGE of the cell: localhost (default) keeps '
                        'it on this machine; subnet lets nodes on other machines of the subnet '
                        'join (start them there with the same domain and range)')
    parser.add_argument('--nodes', default=None, metavar='NAME,...',
                        help="start only these node processes of the config ('none': none), "
                        'e.g. when the others run on another machine')
    parser.add_argument('--output-dir', default=None,
                        help='where logs and plots go (default: the config\'s output_dir)')
    parser.add_argument('--seed', type=int, default=None, help='override the config\'s seed')
    parser.add_argument('--no-plots', action='store_true', help='do not write plots')
    parser.add_argument('--record', nargs='?', const='', default=None, metavar='DIR',
                        help='record every topic to a rosbag2 bag (MCAP) in DIR (default: '
                        'OUTPUT_DIR/bag_<date>_<time>); orienter bag info/play read it')
    parser.add_argument('--foxglove', nargs='?', type=int, const=FOXGLOVE_PORT, default=None,
                        metavar='PORT',
                        help='stream the scene and key topics to Foxglove: the cell_view node '
                        f'serves a Foxglove WebSocket on ws://localhost:PORT (default '
                        f'{FOXGLOVE_PORT}; in Foxglove: Open connection -> that address)')
    parser.add_argument('--keep-running', action='store_true',
                        help='keep the cell up after the scenarios until Ctrl-C')
    return parser


def with_foxglove(specs, port: int | None, viewer: str = VIEW_NODE):
    """The node specs with the ``viewer`` node serving Foxglove on ``port`` (unchanged for
    None); InputError when the viewer node is not among them or the port is out of range."""
    if port is None:
        return list(specs)
    if not 0 < port < 65536:
        raise InputError(f'--foxglove: port {port} is not in 1..65535')
    if viewer not in {s.name for s in specs}:
        raise InputError(f"--foxglove needs the node '{viewer}' (it serves the stream); it is "
                         'not among the nodes started')
    return [dataclasses.replace(s, ros_args=(*s.ros_args, '-p', f'foxglove_port:={port}'))
            if s.name == viewer else s for s in specs]


def selected_nodes(specs, wanted: str | None):
    """The node specs ``--nodes`` asks for (all when None, none for 'none'), in config order."""
    if wanted is None:
        return list(specs)
    names = [] if wanted.strip() == 'none' else [n.strip() for n in wanted.split(',') if n.strip()]
    unknown = sorted(set(names) - {s.name for s in specs})
    if unknown:
        raise InputError(f"--nodes: no node {', '.join(unknown)} in the config (it has "
                         f"{', '.join(s.name for s in specs)})")
    return [s for s in specs if s.name in names]


def cell_domain(option: int | None, configured: int) -> int:
    """The cell's ROS_DOMAIN_ID: ``--domain-id``, else $ROS_DOMAIN_ID, else the config's."""
    if option is not None:
        domain_id = option
    elif os.environ.get('ROS_DOMAIN_ID', '').strip():
        try:
            domain_id = int(os.environ['ROS_DOMAIN_ID'])
        except ValueError:
            raise InputError(f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']!r} is not a "
                             'number') from None
    else:
        domain_id = configured
    if not 0 <= domain_id <= 232:
        raise InputError(f'domain id {domain_id} is outside 0..232')
    return domain_id


def run_log_dir(out_dir: pathlib.Path) -> pathlib.Path:
    """This run's own log directory, ``OUT/logs/<date>_<time>``, with ``OUT/latest`` pointing
    at it, so a run never overwrites the logs of an earlier one."""
    stamp = time.strftime('%Y-%m-%d_%H-%M-%S')
    log_dir = out_dir / 'logs' / stamp
    for n in range(2, 100):
        if not log_dir.exists():
            break
        log_dir = out_dir / 'logs' / f'{stamp}_{n}'
    log_dir.mkdir(parents=True)
    latest = out_dir / 'latest'
    if latest.is_symlink() or latest.exists():
        latest.unlink()
    latest.symlink_to(log_dir.relative_to(out_dir))
    return log_dir


def _raise_keyboard_interrupt(signum, frame):
    raise KeyboardInterrupt


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    if args.list_scenarios:
        for name in scenario_registry.SCENARIOS:
            print(f'{name:<14} {scenario_registry.load(name).DESCRIPTION}')
        return 0
    try:
        cfg = cell_config.load(args.config)
        names = [] if args.scenario == ['none'] else args.scenario or cfg.scenarios
        modules = [scenario_registry.load(n) for n in names]
        nodes = with_foxglove(selected_nodes(cfg.nodes, args.nodes), args.foxglove)
        domain_id = cell_domain(args.domain_id, cfg.domain_id)
    except (InputError, KeyError) as exc:
        print(f'orienter_cell: {exc}', file=sys.stderr)
        return 2
    discovery = args.discovery_range.upper()
    out_dir = pathlib.Path(args.output_dir or (REPO_ROOT / cfg.output_dir))
    log_dir = run_log_dir(out_dir)
    seed = cfg.seed if args.seed is None else args.seed
    # Ctrl-C and SIGTERM stop the cell cleanly, also when the cell was started in the background
    # of a non-interactive shell, which starts it with SIGINT ignored.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)

    os.environ['ROS_DOMAIN_ID'] = str(domain_id)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = discovery
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    print(f'orienter cell: {len(nodes)} node process(es) on ROS_DOMAIN_ID={domain_id} '
          f'({args.discovery_range}); logs in {log_dir} ({out_dir / "latest"})')
    t0 = time.monotonic()
    cell = Cell(REPO_ROOT, domain_id, log_dir, discovery_range=discovery)
    results = []
    code = 0
    use_project_profile()
    rclpy.init(args=[], domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('orienter_cell')
    health = CellHealth(node)
    health_lines = []
    bag_dir = None
    if args.record is not None:
        bag_dir = pathlib.Path(args.record or out_dir / time.strftime('bag_%Y_%m_%d-%H_%M_%S'))
    try:
        if bag_dir is not None:
            recorder_pid = cell.start_recorder(bag_dir).pid
            print(f'  recording to {bag_dir} (pid {recorder_pid})')
            wait_for_recorder(rclpy, node, recorder_pid, cfg.ready_timeout, topics=['/rosout'])
        for spec in nodes:
            proc = cell.start(spec)
            print(f'  started {spec.name:<14} pid {proc.pid}')
        wait_until_ready(node, cell, nodes, cfg.ready_timeout,
                         progress=lambda m: print(f'  {m} after {time.monotonic() - t0:.1f} s'))
        if bag_dir is not None:
            wait_for_recorder(rclpy, node, recorder_pid, RECORDER_CATCH_UP)
        ctx = scenario_registry.ScenarioContext(
            node=node, cell=cell, config=cfg, rng=np.random.default_rng(seed), out_dir=out_dir,
            log=lambda m: print(f'    {m}', flush=True), plots=not args.no_plots)
        for name, module in zip(names, modules):
            print(f'\n== scenario {name}: {module.DESCRIPTION}', flush=True)
            # Each scenario draws from its own stream: adding or dropping one leaves the others'
            # random parts and orientations as they were.
            ctx.rng = np.random.default_rng([seed, zlib.crc32(name.encode())])
            started = time.monotonic()
            try:
                result = module.run(ctx)
            except (ChildDied, KeyboardInterrupt):
                raise
            except Exception as exc:  # noqa: B902 - one broken scenario must not hide the rest
                result = scenario_registry.ScenarioResult(
                    name, False, [f'scenario raised {type(exc).__name__}: {exc}'],
                    'the scenario did not finish')
            cell.check()              # a dead node explains a failure better than its symptom
            results.append(result)
            for line in result.lines:
                print(f'  {line}')
            print(f"  -> {'PASS' if result.ok else 'FAIL'} in {time.monotonic() - started:.1f} s:"
                  f' {result.summary}', flush=True)
        health.settle()
        health_lines = health.lines()
        if args.keep_running:
            print('\ncell running; call its services from another shell with '
                  f'ROS_DOMAIN_ID={domain_id} ROS_AUTOMATIC_DISCOVERY_RANGE={discovery}; '
                  'Ctrl-C stops it')
            while True:
                cell.check()
                rclpy.spin_once(node, timeout_sec=0.5)
    except KeyboardInterrupt:
        print('\ninterrupted: stopping the cell')
        code = 130
    except ChildDied as exc:
        print(f'\nerror: {exc}', file=sys.stderr)
        code = 1
    except TimeoutError as exc:
        print(f'\nerror: {exc}', file=sys.stderr)
        for died in cell.died:
            print(f'error: {died}', file=sys.stderr)
        code = 1
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        exit_codes = cell.shutdown()
    for line in cell.restart_report():
        print(f'restarted: {line}')
    bad = {n: c for n, c in exit_codes.items() if c not in (0, None, -signal.SIGINT)}
    print(f'\nstopped {len(exit_codes)} node process(es)'
          + (f'; unclean exits: {bad}' if bad else ' cleanly'))
    if health_lines:
        print('health (/diagnostics):\n' + '\n'.join(f'  {line}' for line in health_lines))
    if bag_dir is not None:
        print(f'recorded the run to {bag_dir} (orienter bag info {bag_dir})')
    if results:
        passed = sum(r.ok for r in results)
        print(f'report: {passed}/{len(results)} scenario(s) passed in '
              f'{time.monotonic() - t0:.1f} s')
        if passed < len(results) and code == 0:
            code = 1
    return code


if __name__ == '__main__':
    sys.exit(main())
