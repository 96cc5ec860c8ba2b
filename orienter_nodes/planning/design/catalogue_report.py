"""The catalogue check as text: the Markdown report (``report.md``) and the verdict table.

Lengths in mm and angles in degrees for the reader; the check itself is in SI units
(``catalogue.CatalogueCheck``).
"""

from __future__ import annotations

import math
from typing import Sequence

from orienter_nodes.planning.design.catalogue import CatalogueCheck, PartCheck, PlanSummary

MAX_LISTED = 200
"""Most groups, pseudo-twin pairs and notes listed in full (the rest are counted)."""


def _angle(value: float) -> str:
    return 'any' if math.isinf(value) else f'{math.degrees(value):.2f}°'


def _plan(summary: PlanSummary) -> str:
    return f'{summary.length} ({_angle(summary.max_angle_error)})' if summary.found else 'none'


def _mark(check: PartCheck) -> str:
    m = check.mark
    if m.reason:
        return f'— ({m.poses} pose(s))' if m.poses else '—'
    x, y = (round(v * 1e3, 2) + 0.0 for v in m.position)         # no '-0.00'
    return f'({x:.2f}, {y:.2f}) mm, {m.separation * 1e3:.2f} mm over {m.poses} poses'


def verdict_rows(result: CatalogueCheck) -> list[tuple[str, bool, int | None, int | None, str]]:
    """(part, feedable, squeeze plan length, push-grasp plan length, reason) per part; a length
    is None when there is no plan."""
    return [(c.name, v.feedable, c.squeeze.length if c.squeeze.found else None,
             c.push_grasp.length if c.push_grasp.found else None, v.reason)
            for c, v in zip(result.parts, result.verdicts)]


def verdict_table(rows) -> list[str]:
    """The ``verdict_rows`` as fixed-width lines for a terminal."""
    width = max([len(r[0]) for r in rows] + [4])
    lines = [f"{'part':<{width}}  feedable  squeeze  push  reason"]
    for name, feedable, squeeze, push, reason in rows:
        lines.append(f"{name:<{width}}  {'yes' if feedable else 'NO':<8}  "
                     f"{'-' if squeeze is None else squeeze:>7}  "
                     f"{'-' if push is None else push:>4}  {reason}")
    return lines


def groups_lines(result: CatalogueCheck) -> list[str]:
    """The catalogue's findings as Markdown list items: twins, unseparated groups, pseudo-twins."""
    lines = []
    for group in result.twins[:MAX_LISTED]:
        lines.append(f"* **indistinguishable (Theorem 4)**: {', '.join(group)}: one diameter "
                     'function, no grasp sequence of any length tells them apart')
    for group, reason in result.unseparated[:MAX_LISTED]:
        lines.append(f"* not separated: {', '.join(group)} ({reason})")
    if not result.twins and not result.unseparated:
        lines.append('* every part is told apart from every other')
    extra = len(result.twins) + len(result.unseparated) - 2 * MAX_LISTED
    if extra > 0:
        lines.append(f'* ... and {extra} more groups')
    return lines


def report_markdown(result: CatalogueCheck, *, title: str = 'Catalogue check',
                    figures: Sequence[str] = (), suggestions: Sequence[str] = ()) -> str:
    """The whole report (``orienter catalogue check``'s report.md and the service's
    ``report``)."""
    s = result.settings
    feedable = sum(v.feedable for v in result.verdicts)
    out = [f'# {title}', '',
           f'{len(result.parts)} parts, {feedable} feedable; checked in {result.seconds:.2f} s. '
           f'Sensor tolerance {s.sensor_tolerance * 1e3:g} mm, angular tolerance '
           f'{math.degrees(s.angular_tolerance):g}°, outline precision {s.length_tol * 1e3:g} '
           f'mm; two-axis grasp at {math.degrees(s.gripper_angle):g}° / '
           f'{math.degrees(s.axis_angle):g}°, printed mark radius {s.mark_radius * 1e3:g} mm.',
           '',
           '## The catalogue (Rao 1993, Ch. 2; Theorem 4)', '',
           f'* recognition plan depth: **{result.recognition_depth}** grasps in the worst case '
           f'({result.recognition_note})']
    out += groups_lines(result)
    pseudo = result.pseudo_twins
    out.append(f'* pseudo-twins (Sec. 2.2.1, Lemma 6: no single grasp separates them at a '
               f'shared width): {len(pseudo)} pair(s)'
               + (': ' + '; '.join(f'{a} / {b}' for a, b in pseudo[:20]) if pseudo else '')
               + (' ...' if len(pseudo) > 20 else ''))
    if suggestions:
        out += ['', '## Design for recognizability (Sec. 3.6.4)', '']
        out += [f'* {line}' for line in suggestions]
    out += ['', '## Verdicts', '', '| part | feedable | reason |', '|---|---|---|']
    out += [f"| {v.part} | {'yes' if v.feedable else '**no**'} | {v.reason} |"
            for v in result.verdicts]
    out += ['', '## Parts (Secs. 1.4.2-1.4.3, 3.1-3.4, 3.6)', '',
            'Plans: number of actions (the largest gripper-angle error the plan absorbs, its '
            'smallest step margin, Eq. 3.1). Classes: equilibria in a half-turn. Mark: the '
            'registration mark (part frame) and the smallest distance between its images over '
            'the two-axis grasp\'s final poses.', '',
            '| part | period | stable | classes | grasp quality | squeeze | push-grasp | mark |',
            '|---|---|---|---|---|---|---|---|']
    for c in result.parts:
        classes = ', '.join(f'{k} {n}' for k, n in sorted(c.classes.items()))
        out.append(f'| {c.name} | {math.degrees(c.period):.1f}° | {c.stable_orientations} | '
                   f'{classes} | {math.degrees(c.grasp_quality):.2f}° | {_plan(c.squeeze)} | '
                   f'{_plan(c.push_grasp)} | {_mark(c)} |')
    notes = [(c.name, what, text) for c in result.parts for what, text in (
        ('squeeze', c.squeeze.reason), ('push-grasp', c.push_grasp.reason),
        ('mark', c.mark.reason), *(('classes', n) for n in c.notes)) if text]
    if notes:
        out += ['', '### Notes', '']
        out += [f'* {name}, {what}: {text}' for name, what, text in notes[:MAX_LISTED]]
    if figures:
        out += ['', '## Figures', '']
        out += [f'![{f}]({f})' for f in figures]
    return '\n'.join(out) + '\n'
