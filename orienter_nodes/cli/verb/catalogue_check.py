"""``orienter catalogue check FILE``: everything the cell designer needs to know about a catalogue.

Per part: its orientation classes and grasp quality (Rao 1993, Secs. 1.4.2-1.4.3), its squeeze
and push-grasp plan lengths with the largest gripper-angle error each absorbs (Secs. 3.1-3.4,
Eq. 3.1), and its registration mark for the two-axis grasp (Sec. 3.6).  For the catalogue: the
parts the jaw-width sensor can never tell apart (Theorem 4), the pseudo-twins, the recognition
plan's depth at the sensor tolerance, and a verdict per part.  Writes report.md and figures to
the output folder and prints the verdict table; exit status 3 for a catalogue it cannot read.
"""

from __future__ import annotations

from orienter_nodes.cli import catalogue
from orienter_nodes.errors import InputError

HELP = 'check a catalogue of parts: plans, marks, indistinguishable parts, verdicts'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    catalogue.add_arguments(parser)


def main(args) -> int:
    try:
        _, result = catalogue.run_check(args)
    except InputError as exc:
        return catalogue.refused(exc)
    catalogue.print_verdicts(result)
    print(f'report: {catalogue.write_report(result, args.output_dir)}')
    return 0
