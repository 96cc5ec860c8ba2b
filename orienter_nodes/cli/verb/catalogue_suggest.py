"""``orienter catalogue suggest FILE``: the smallest change that lets the sensor tell twins apart.

Checks the catalogue as ``orienter catalogue check`` does, then for each pair of parts the
jaw-width sensor cannot tell apart (Theorem 4, or not at the sensor tolerance) searches the
smallest chamfer at a vertex of either part after which the recognition planner separates them
(docs/design_for_recognizability.md; Rao 1993, Sec. 3.6.4 gives the principle), and prints the
change, its size in mm and the new recognition plan.  Writes report.md with the suggestions,
the figures and suggested.yaml (the catalogue with the changed parts) to the output folder.
"""

from __future__ import annotations

from pathlib import Path

from orienter_nodes.cli import catalogue
from orienter_nodes.errors import InputError
from orienter_nodes.planning.design.catalogue import CataloguePart
from orienter_nodes.planning.design.catalogue_file import write_catalogue
from orienter_nodes.planning.design.recognizability import suggest_for_catalogue

HELP = 'suggest the smallest chamfer that makes each indistinguishable pair recognizable'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    catalogue.add_arguments(parser)


def main(args) -> int:
    try:
        parts, result = catalogue.run_check(args)
        suggestions, failures = suggest_for_catalogue(result, parts)
    except InputError as exc:
        return catalogue.refused(exc)
    catalogue.print_verdicts(result)
    for s in suggestions:
        print(f'suggestion for {s.pair[0]} / {s.pair[1]}: {s.describe()}')
    for text in failures:
        print(f'no suggestion for {text}')
    if not suggestions and not failures:
        print('every pair is told apart: nothing to suggest')
    changed = {s.chamfer.part: s.outline for s in suggestions}
    new_parts = [CataloguePart(p.name, changed.get(p.name, p.points), p.bulges) for p in parts]
    report = catalogue.write_report(result, args.output_dir, suggestions, failures)
    written = write_catalogue(Path(args.output_dir) / 'suggested.yaml', new_parts,
                              sensor_tolerance=result.settings.sensor_tolerance)
    print(f'report: {report}; changed catalogue: {written}')
    return 0
