#!/usr/bin/env python3
"""Benchmark the feeding cell (Rao 1993, Fig. 3.2) in one process: delivered rate and throughput.

The whole cell runs in-process (``orienter_nodes.cell.simulated``: belt, hull sensor, planner,
one pymunk gripper per station, recognition on station 0 in SHAPE+POSE mode), so the numbers are
the cell's own, not DDS's; the ROS cell adds the message round trips that ``make demo`` shows.

* Delivered rate as each kind of noise grows, POSE mode, 2 stations: hull-sensor pixel noise
  (grey levels, contrast 100), the gripper's angle error (uniform within +-, the plans absorb
  ``angular_tolerance`` = 0.03 rad) and the jaw-width sensor noise (m, sigma).
* Throughput for 1 to 6 stations and both modes: delivered parts per minute of simulated time
  (the busiest station's simulated seconds bound the pipeline's cycle) and of wall time, with
  the stage latencies (p50, p99, wall clock) and the stage that limits the throughput.

Writes the tables to bench/results/cell.md and the simulated-time throughput against stations
to out/cell_throughput.png (``--plot``).
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orienter_nodes.cell.belt import Belt, in_line  # noqa: E402
from orienter_nodes.cell.catalogue import load_parts  # noqa: E402
from orienter_nodes.cell.feeder import Feeder, FeedSettings, POSE, SHAPE_POSE  # noqa: E402
from orienter_nodes.cell.hull_sensing import HullSensor  # noqa: E402
from orienter_nodes.cell.simulated import SimulatedPorts  # noqa: E402
from orienter_nodes.cell.totals import feed_totals  # noqa: E402
from orienter_nodes.sim import GripperConfig  # noqa: E402
from orienter_nodes.vision.render import RenderSettings  # noqa: E402

DELTA = math.radians(0.1)           # the cell's modified grasp (config/station.yaml)


def run_cell(parts, n_parts: int, mode: str, stations: int, *, pixel_noise=3.0,
             angle_error=math.radians(1.0), width_noise=0.0, seed=0):
    """(totals, simulated seconds of the busiest station) of one run."""
    gripper = GripperConfig(modified_grasp_delta=DELTA, sensor_noise=width_noise, seed=seed)
    sensor = HullSensor(settings=RenderSettings(noise_sigma=pixel_noise, blur_sigma=0.7))
    belt = Belt(parts, arrival_rate=1.0, position_spread=0.003, layout=in_line(stations),
                seed=seed)
    ports = SimulatedPorts(belt, sensor, stations, gripper=gripper, seed=seed,
                           angle_error=angle_error,
                           catalogue=parts if mode == SHAPE_POSE else None)
    feeder = Feeder(ports, FeedSettings(mode=mode, stations=stations, catalogue=parts))
    start = time.perf_counter()
    reports = feeder.run(n_parts)
    return feed_totals(reports, time.perf_counter() - start), max(ports.sim_time)


def table(header, rows) -> str:
    out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    return '\n'.join(out + ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows])


def reasons(totals) -> str:
    return ', '.join(f'{n} {r}' for r, n in sorted(totals.reasons.items())) or '-'


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--parts', type=int, default=100, help='parts per run (default 100)')
    ap.add_argument('--pixel-noise', type=float, nargs='+', default=[0.0, 3.0, 10.0, 20.0])
    ap.add_argument('--angle-error', type=float, nargs='+', default=[0.0, 1.0, 2.0, 4.0],
                    help='gripper angle errors, degrees')
    ap.add_argument('--width-noise', type=float, nargs='+', default=[0.0, 1e-5, 1e-4],
                    help='jaw-width sensor noise, m')
    ap.add_argument('--stations', type=int, nargs='+', default=[1, 2, 3, 4, 5, 6])
    ap.add_argument('--out', type=pathlib.Path, default=ROOT / 'bench' / 'results')
    ap.add_argument('--plot', type=pathlib.Path, default=ROOT / 'out' / 'cell_throughput.png',
                    help="the throughput plot ('' for none)")
    args = ap.parse_args(argv)
    parts = load_parts(ROOT / 'config' / 'cell.yaml')
    sections = []

    rows = []
    for kind, values, key, unit in (
            ('pixel noise', args.pixel_noise, 'pixel_noise', 'grey levels'),
            ('angle error', args.angle_error, 'angle_error', 'deg'),
            ('jaw-width noise', args.width_noise, 'width_noise', 'm')):
        for value in values:
            setting = math.radians(value) if key == 'angle_error' else value
            totals, _ = run_cell(parts, args.parts, POSE, 2, **{key: setting})
            rows.append([kind, f'{value:g} {unit}', totals.fed,
                         f'{100 * totals.delivered_rate:.1f} %', reasons(totals)])
            print(rows[-1], flush=True)
    sections.append('## Delivered rate against noise (POSE mode, 2 stations; the other noises '
                    'at their defaults: 3 grey levels, 1 deg, 0 m)\n\n'
                    + table(['noise', 'value', 'parts', 'delivered', 'rejected'], rows))

    rows, curves = [], {}
    for mode in (POSE, SHAPE_POSE):
        for k in args.stations:
            totals, busiest = run_cell(parts, args.parts, mode, k)
            sim_rate = 60.0 * totals.delivered / busiest if busiest > 0 else 0.0
            slowest = max(totals.stage_p50, key=totals.stage_p50.get)
            lat = ', '.join(f'{s} {totals.stage_p50[s] * 1e3:.0f}/{totals.stage_p99[s] * 1e3:.0f}'
                            for s in totals.stage_p50)
            rows.append([mode, k, f'{100 * totals.delivered_rate:.1f} %', f'{sim_rate:.1f}',
                         f'{totals.parts_per_minute:.1f}', lat, slowest])
            curves.setdefault(f'{mode} (simulated time)', []).append((k, sim_rate))
            print(rows[-1], flush=True)
    sections.append('## Throughput against stations (parts per minute of simulated and of wall '
                    'time; stage latency p50/p99 in ms of wall time)\n\n'
                    + table(['mode', 'stations', 'delivered', 'parts/min (sim)',
                             'parts/min (wall)', 'stage p50/p99 (ms)', 'slowest stage'], rows))
    load = ', '.join(f'{v:.1f}' for v in os.getloadavg())
    text = (f'# bench/cell.py\n\n{args.parts} parts per run; load average of the shared '
            f'machine at the end: {load}.\n\n' + '\n\n'.join(sections) + '\n')
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / 'cell.md').write_text(text)
    if str(args.plot):
        from orienter_nodes.viz.cell_plots import plot_throughput
        print(f'plot: {plot_throughput(curves, args.plot)}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
