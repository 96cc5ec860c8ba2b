#!/usr/bin/env python3
"""Benchmark the feeding cell (Rao 1993, Fig. 3.2) in one process: delivered rate and throughput.

The whole cell runs in-process (``orienter_nodes.cell.simulated``: belt, hull sensor, planner,
one pymunk gripper per station, recognition on station 0 in SHAPE+POSE mode), so the numbers are
the cell's own, not DDS's; the ROS cell adds the message round trips that ``make demo`` shows.

* Delivered rate as each kind of noise grows, both modes, 2 stations: hull-sensor pixel noise
  (grey levels, contrast 100), the gripper's angle error (uniform within +-, the plans absorb
  ``angular_tolerance`` = 0.03 rad), the jaw-width sensor noise (m, sigma) and the jaws'
  Coulomb friction (the plans are made for it, as the cell controller makes them); the others
  stay at the cell's defaults
  (config/hull_sensor.yaml, config/station.yaml: 3 grey levels, 1 deg, 10 um, mu = 0).
* Throughput for 1 to 6 stations and both modes, at the default noise: delivered parts per
  minute of simulated time (the busiest station's simulated seconds bound the pipeline's cycle)
  and of wall time, the stage latencies (p50, p99, wall clock) and what limits the throughput.
* ``--watch``: one run at physical speed (every station's work takes its simulated time on the
  wall clock), with a live progress line per part.

Writes the tables to bench/results/cell.md and the simulated-time throughput against stations
to out/cell_throughput_stations.png (``--plot``; ``make demo`` writes out/cell_throughput.png,
the parts the ROS cell delivered over time).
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
from orienter_nodes.cell.totals import feed_totals, progress_line  # noqa: E402
from orienter_nodes.sim import GripperConfig  # noqa: E402
from orienter_nodes.vision.render import RenderSettings  # noqa: E402

DELTA = math.radians(0.1)           # the cell's modified grasp (config/station.yaml)
DEFAULTS = {'pixel_noise': 3.0, 'angle_error': math.radians(1.0), 'width_noise': 1e-5,
            'friction': 0.0}
"""The cell's default noise (config/hull_sensor.yaml, config/station.yaml)."""


def run_cell(parts, n_parts: int, mode: str, stations: int, *, seed=0, real_time=False,
             on_report=lambda r: None, **noise):
    """(totals, simulated seconds of each station) of one run at ``DEFAULTS`` over ``noise``."""
    n = {**DEFAULTS, **noise}
    gripper = GripperConfig(modified_grasp_delta=DELTA, sensor_noise=n['width_noise'],
                            contact_friction=n['friction'], seed=seed)
    sensor = HullSensor(settings=RenderSettings(noise_sigma=n['pixel_noise'], blur_sigma=0.7))
    belt = Belt(parts, arrival_rate=1.0, position_spread=0.003, layout=in_line(stations),
                seed=seed)
    ports = SimulatedPorts(belt, sensor, stations, gripper=gripper, seed=seed,
                           angle_error=n['angle_error'], real_time=real_time,
                           catalogue=parts if mode == SHAPE_POSE else None)
    feeder = Feeder(ports, FeedSettings(mode=mode, stations=stations, catalogue=parts))
    start = time.perf_counter()
    reports = feeder.run(n_parts, on_report=on_report)
    return feed_totals(reports, time.perf_counter() - start), ports.sim_time


def table(header, rows) -> str:
    out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    return '\n'.join(out + ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows])


def reasons(totals) -> str:
    return ', '.join(f'{n} {r}' for r, n in sorted(totals.reasons.items())) or '-'


NOISES = (('pixel noise', 'pixel_noise', 'grey levels', 1.0),
          ('angle error', 'angle_error', 'deg', math.radians(1.0)),
          ('jaw-width noise', 'width_noise', 'm', 1.0),
          ('friction', 'friction', 'mu', 1.0))
"""(name, run_cell keyword, unit shown, factor from the shown unit to SI) of each noise."""


def noise_rows(args, parts) -> list[list]:
    """One row per mode, kind of noise and value."""
    rows = []
    for mode in args.modes:
        for kind, key, unit, factor in NOISES:
            for value in getattr(args, key):
                totals, _ = run_cell(parts, args.parts, mode, 2, **{key: value * factor})
                rows.append([mode, kind, f'{value:g} {unit}', totals.fed,
                             f'{100 * totals.delivered_rate:.1f} %', reasons(totals)])
                print(rows[-1], flush=True)
    return rows


def limit(totals, station_seconds) -> str:
    """What bounds the throughput: the busiest station's simulated seconds per part fed."""
    busiest = max(range(len(station_seconds)), key=station_seconds.__getitem__)
    return (f'station {busiest}: {station_seconds[busiest] / max(totals.fed, 1):.1f} s/part '
            f'(sim); slowest stage {max(totals.stage_p50, key=totals.stage_p50.get)}')


def throughput_rows(args, parts, curves) -> list[list]:
    """One row per mode and station count, at the default noise."""
    rows = []
    for mode in args.modes:
        for k in args.stations:
            totals, seconds = run_cell(parts, args.parts, mode, k)
            sim_rate = 60.0 * totals.delivered / max(seconds) if max(seconds) > 0 else 0.0
            lat = ', '.join(f'{s} {totals.stage_p50[s] * 1e3:.0f}/{totals.stage_p99[s] * 1e3:.0f}'
                            for s in totals.stage_p50)
            rows.append([mode, k, totals.fed, f'{100 * totals.delivered_rate:.1f} %',
                         reasons(totals), f'{sim_rate:.1f}', f'{totals.parts_per_minute:.1f}',
                         lat, limit(totals, seconds)])
            curves.setdefault(f'{mode} (simulated time)', []).append((k, sim_rate))
            print(rows[-1], flush=True)
    return rows


def watch(parts, args) -> int:
    """One run per mode at physical speed, a progress line per part."""
    for mode in args.modes:
        done = []

        def show(report, mode=mode, done=done):
            done.append(report)
            delivered = sum(r.outcome == 'delivered' for r in done)
            print(f'{mode}: ' + progress_line(len(done), delivered, args.parts, report),
                  flush=True)
        totals, _ = run_cell(parts, args.parts, mode, args.stations[0], real_time=True,
                             on_report=show)
        print(f'{mode}: {totals.summary()}')
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--parts', type=int, default=100, help='parts per run (default 100)')
    ap.add_argument('--modes', nargs='+', default=[POSE, SHAPE_POSE], choices=[POSE, SHAPE_POSE])
    ap.add_argument('--pixel-noise', type=float, nargs='+', default=[0.0, 3.0, 10.0, 20.0],
                    help='hull-sensor pixel noise, grey levels (sigma)')
    ap.add_argument('--angle-error', type=float, nargs='+', default=[0.0, 1.0, 2.0, 4.0],
                    help='gripper angle errors, degrees')
    ap.add_argument('--width-noise', type=float, nargs='+', default=[0.0, 1e-5, 1e-4],
                    help='jaw-width sensor noise, m')
    ap.add_argument('--friction', type=float, nargs='+', default=[0.0, 0.05, 0.1, 0.2],
                    help='Coulomb friction coefficients of the jaws')
    ap.add_argument('--stations', type=int, nargs='+', default=[1, 2, 3, 4, 5, 6])
    ap.add_argument('--skip-noise', action='store_true', help='only the throughput table')
    ap.add_argument('--watch', action='store_true', help='run at physical speed with a '
                    'progress line (the first --stations value; no tables)')
    ap.add_argument('--out', type=pathlib.Path, default=ROOT / 'bench' / 'results')
    ap.add_argument('--plot', default=str(ROOT / 'out' / 'cell_throughput_stations.png'),
                    help="the throughput plot ('' for none)")
    args = ap.parse_args(argv)
    parts = load_parts(ROOT / 'config' / 'cell.yaml')
    if args.watch:
        return watch(parts, args)
    sections = []
    if not args.skip_noise:
        sections.append('## Delivered rate against noise (2 stations; the other noises at '
                        'their defaults: 3 grey levels, 1 deg, 1e-05 m, mu 0)\n\n'
                        + table(['mode', 'noise', 'value', 'parts', 'delivered', 'rejected'],
                                noise_rows(args, parts)))
    curves = {}
    sections.append('## Throughput against stations (default noise; parts per minute of '
                    'simulated and of wall time; stage latency p50/p99 in ms of wall time)\n\n'
                    + table(['mode', 'stations', 'parts', 'delivered', 'rejected',
                             'parts/min (sim)', 'parts/min (wall)', 'stage p50/p99 (ms)',
                             'limit'], throughput_rows(args, parts, curves)))
    load = ', '.join(f'{v:.1f}' for v in os.getloadavg())
    text = (f'# bench/cell.py\n\n{args.parts} parts per run; load average of the shared '
            f'machine at the end: {load}.\n\n' + '\n\n'.join(sections) + '\n')
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / 'cell.md').write_text(text)
    if args.plot:
        from orienter_nodes.viz.cell_plots import plot_throughput
        print(f'plot: {plot_throughput(curves, pathlib.Path(args.plot))}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
