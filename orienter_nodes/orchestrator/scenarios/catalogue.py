"""Scenario ``catalogue``: the cell designer's check of the default parts plus the twin pairs.

1. ``/check_catalogue`` checks the default parts of cell.yaml (``parts`` and ``curved_parts``)
   with the dissertation's pairs of different parts with one diameter function: E4 (a triangle
   and the hexagon BDECGF, Rao 1993, Thm 5, Fig. 2.3) and E5 (two minimal hexagons, Thm 6,
   Fig. 2.5);
2. for every exact group the service names (Theorem 4) the smallest chamfer that lets the
   jaw-width sensor tell the pair apart is searched and verified by the recognition planner
   (``planning.design.recognizability``, in this process);
3. the report, the service's Markdown with the suggestions, goes to out/catalogue/report.md,
   with a figure per pair (outlines and d, the chamfer drawn).

It passes when the service names both pairs as indistinguishable (Theorem 4) and a verified
chamfer separates each.  Settings: the ``catalogue:`` section of cell.yaml.
"""

from __future__ import annotations

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import call_service, service_client
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult
from orienter_nodes.planning.design.catalogue import CataloguePart
from orienter_nodes.planning.design.catalogue_report import verdict_table
from orienter_nodes.planning.design.recognizability import suggest_chamfer
from orienter_nodes.planning.design.twin_examples import e4_pair, e5_pair

DESCRIPTION = ('check the default catalogue plus the E4 and E5 twin pairs through '
               '/check_catalogue; the smallest chamfer that separates each pair')
DEFAULTS = {'sensor_tolerance': 1e-4, 'e4_x': 0.4, 'timeout': 120.0}


def catalogue_parts(ctx: ScenarioContext, e4_x: float) -> list[CataloguePart]:
    """The default parts, then E4's and E5's pairs."""
    parts = [CataloguePart(name, outline) for name, outline in ctx.config.parts.items()]
    parts += [CataloguePart(name, part.vertices, tuple(part.bulges))
              for name, part in ctx.config.curved_parts.items()]
    return parts + [*e4_pair(e4_x), *e5_pair()]


def run(ctx: ScenarioContext) -> ScenarioResult:
    from orienter_interfaces.srv import CheckCatalogue

    s = {**DEFAULTS, **(ctx.config.sections.get('catalogue') or {})}
    parts = catalogue_parts(ctx, float(s['e4_x']))
    client = service_client(ctx.node, CheckCatalogue, '/check_catalogue')
    try:
        request = CheckCatalogue.Request(parts=[part_msg(p.name, p.points, p.bulges)
                                                for p in parts],
                                         sensor_tolerance=float(s['sensor_tolerance']))
        response = call_service(ctx.node, client, request, timeout=float(s['timeout']))
    finally:
        ctx.node.destroy_client(client)
    if not response.success:
        return ScenarioResult('catalogue', False, [f'REFUSED: {response.message}'],
                              'the catalogue check was refused')
    rows = [(v.part, v.feedable, v.squeeze_plan_length, v.push_grasp_plan_length, v.reason)
            for v in response.verdicts]
    lines = verdict_table(rows)
    exact = [tuple(g.parts) for g in response.indistinguishable if g.exact]
    lines += [f"indistinguishable (Theorem 4): {', '.join(g)}" for g in exact]
    lines.append(f'recognition plan depth {response.recognition_depth}')
    expected = [{a.name, b.name} for a, b in (e4_pair(), e5_pair())]
    named = all(any(pair <= set(g) for g in exact) for pair in expected)
    by_name = {p.name: p for p in parts}
    suggestions, failed = [], 0
    for group in exact:
        try:
            found = suggest_chamfer(by_name[group[0]], by_name[group[1]],
                                    sensor_tolerance=float(s['sensor_tolerance']))
        except InputError as exc:
            failed += 1
            lines.append(f'suggestion for {group[0]} / {group[1]}: none ({exc})')
            continue
        suggestions.append(found)
        lines.append(f'suggestion for {group[0]} / {group[1]}: {found.describe()}')
    report = _write_report(ctx, response.report, suggestions, by_name)
    lines.append(f'report: {report}')
    ok = named and not failed and len(suggestions) == len(exact)
    summary = (f'{len(parts)} parts checked; E4 and E5 named indistinguishable (Theorem 4); '
               f'{len(suggestions)} pair(s) separated by a verified chamfer' if ok else
               'the twin pairs were not named, or a pair got no verified chamfer')
    return ScenarioResult('catalogue', ok, lines, summary)


def _write_report(ctx: ScenarioContext, report: str, suggestions, parts) -> str:
    """out/catalogue/report.md: the service's report and a section with the suggestions; a
    figure per suggestion's pair when plots are on."""
    folder = ctx.out_dir / 'catalogue'
    folder.mkdir(parents=True, exist_ok=True)
    text = report + '\n## Design for recognizability (Sec. 3.6.4)\n\n' + ''.join(
        f'* {s.describe()}\n' for s in suggestions)
    if ctx.plots:
        from orienter_nodes.viz.catalogue_plots import pair_figure, write_figure
        for s in suggestions:
            a, b = s.pair
            name = f'pair_{a}_{b}.png'
            write_figure(pair_figure(a, parts[a].points, b, parts[b].points, s.outline,
                                     s.chamfer.part, 'Theorem 4, one d; the chamfer drawn'),
                         folder / name)
            text += f'\n![{name}]({name})\n'
    path = folder / 'report.md'
    path.write_text(text)
    return str(path)
