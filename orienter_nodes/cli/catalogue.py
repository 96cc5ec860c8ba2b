"""What ``orienter catalogue check`` and ``orienter catalogue suggest`` share: their options,
reading the catalogue file, and writing the report with its figures.

The check runs in this process and its worker processes (``planning.design.catalogue``), no ROS
graph needed; ``/check_catalogue`` answers the same check for cell software.
"""

from __future__ import annotations

from pathlib import Path
import sys

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL
from orienter_nodes.planning.design.catalogue import check_catalogue, CheckSettings
from orienter_nodes.planning.design.catalogue_file import read_catalogue
from orienter_nodes.planning.design.catalogue_report import (
    report_markdown, verdict_rows, verdict_table)

DEFAULT_OUTPUT = Path('out') / 'catalogue'
DEFAULT_SENSOR_TOLERANCE = 1e-4
"""m: the recognition scenario's sensor tolerance (config/cell.yaml)."""


def add_arguments(parser) -> None:
    """The options of both verbs."""
    parser.add_argument('catalogue_file',
                        help='YAML catalogue: parts: [PartShape, ...] as `orienter service '
                             'call` takes them (entries {name, dxf: FILE} read DXF drawings)')
    parser.add_argument('-o', '--output-dir', default=str(DEFAULT_OUTPUT),
                        help=f'folder for report.md and the figures (default {DEFAULT_OUTPUT})')
    parser.add_argument('--sensor-tolerance', type=float, default=None,
                        help='m: jaw-width sensor tolerance of the recognition plan (default: '
                             f"the file's, else {DEFAULT_SENSOR_TOLERANCE:g})")
    parser.add_argument('--angular-tolerance', type=float, default=None,
                        help="rad: gripper-angle error every plan must absorb (default: the "
                             "file's, else 0)")
    parser.add_argument('--length-tolerance', type=float, default=DEFAULT_LENGTH_TOL,
                        help=f'm: outline precision (default {DEFAULT_LENGTH_TOL:g}, the '
                             "planner's)")
    parser.add_argument('--mark-radius', type=float, default=CheckSettings.mark_radius,
                        help='m: printed registration mark, kept inside the part (default '
                             f"{CheckSettings.mark_radius:g}, the camera's)")
    parser.add_argument('--workers', type=int, default=2,
                        help='worker processes planning the parts (default 2; 1: this process)')


def run_check(args):
    """(parts, check result) of the file and options in ``args``; ``InputError`` on bad input."""
    parts, options = read_catalogue(args.catalogue_file)
    sensor = args.sensor_tolerance
    if sensor is None:
        sensor = options.get('sensor_tolerance') or DEFAULT_SENSOR_TOLERANCE
    angular = args.angular_tolerance
    if angular is None:
        angular = options.get('angular_tolerance', 0.0)
    if args.workers < 1:
        raise InputError(f'--workers must be at least 1; got {args.workers}')
    settings = CheckSettings(sensor_tolerance=sensor, angular_tolerance=angular,
                             length_tol=args.length_tolerance, mark_radius=args.mark_radius)
    return parts, check_catalogue(parts, settings, workers=args.workers)


def write_report(result, folder, suggestions=(), failures=()) -> Path:
    """report.md and the figures of ``result`` in ``folder``; the report's path."""
    from orienter_nodes.viz.catalogue_plots import write_catalogue_figures
    folder = Path(folder)
    figures = write_catalogue_figures(result, folder, suggestions)
    lines = [s.describe() for s in suggestions] + [f'no suggestion for {f}' for f in failures]
    path = folder / 'report.md'
    path.write_text(report_markdown(result, title=f'Catalogue check: {len(result.parts)} parts',
                                    figures=figures, suggestions=lines))
    return path


def print_verdicts(result) -> None:
    """The verdict table and the catalogue's findings on standard output."""
    print('\n'.join(verdict_table(verdict_rows(result))))
    for group in result.twins:
        print(f"indistinguishable (Theorem 4): {', '.join(group)}")
    for group, reason in result.unseparated:
        print(f"not separated at {result.settings.sensor_tolerance * 1e3:g} mm: "
              f"{', '.join(group)} ({reason})")
    print(f'recognition plan depth {result.recognition_depth}; {len(result.pseudo_twins)} '
          f'pseudo-twin pair(s); checked in {result.seconds:.2f} s')


def refused(exc: InputError) -> int:
    """Print the reason and return the bad-input exit status."""
    from orienter_nodes.cli import EXIT_BAD_INPUT
    print(f'error: {exc}', file=sys.stderr)
    return EXIT_BAD_INPUT
