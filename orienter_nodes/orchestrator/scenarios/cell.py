"""Scenario ``cell``: the feeding cell of Rao 1993, Fig. 3.2, in both modes, over ROS.

For each mode in the ``cell_feed:`` section of cell.yaml it sends one ``FeedParts`` goal to that
mode's controller (``/cell/feed``: POSE, unknown parts whose hull is sensed;
``/shape_pose/cell/feed``: SHAPE+POSE, parts recognized by the instrumented gripper), shows a
live progress line from the feedback, and prints the parts fed, delivered and rejected (with
the reasons), the throughput and the stage latencies (p50, p99).  It passes when every part fed
got exactly one report and the delivered rate reaches the mode's ``min_delivered_rate``.  The
stations' visits go to ``out/cell_timeline.png``, a Gantt chart with one panel per mode, and
the parts delivered over time to ``out/cell_throughput.png`` (bench/cell.py draws throughput
against the number of stations).
"""

from __future__ import annotations

from collections import Counter

from orienter_nodes.orchestrator.ros_client import action_client, run_action
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult

DESCRIPTION = ('the feeding cell: belt, hull sensor, pipelined stations, verification; '
               'POSE and SHAPE+POSE modes through /cell/feed')
DEFAULT_MODES = [
    {'name': 'pose', 'action': '/cell/feed', 'parts': 20, 'min_delivered_rate': 0.95},
    {'name': 'shape_pose', 'action': '/shape_pose/cell/feed', 'parts': 10,
     'min_delivered_rate': 0.9},
]
TIMEOUT = 600.0


def feed(ctx: ScenarioContext, mode: dict):
    """Run one mode's feed: (result or None, reports by part id, report lines)."""
    from orienter_interfaces.action import FeedParts

    client = action_client(ctx.node, FeedParts, mode['action'])
    reports = {}

    def on_feedback(msg) -> None:
        fb = msg.feedback
        reports.setdefault(fb.report.part_id, []).append(fb.report)
        ctx.log(f"{mode['name']}: {fb.done}/{mode['parts']} parts, {fb.delivered} delivered, "
                f'{fb.rejected} rejected')

    accepted, result = run_action(ctx.node, client, FeedParts.Goal(parts=int(mode['parts'])),
                                  timeout=float(mode.get('timeout', TIMEOUT)),
                                  on_feedback=on_feedback)
    return (result if accepted else None), reports


def summary_lines(name: str, result, reports: dict) -> list[str]:
    """The final table of one mode."""
    rate = result.delivered / result.fed if result.fed else 0.0
    lines = [f'  {name}: {result.fed} fed, {result.delivered} delivered ({100 * rate:.1f} %), '
             f'{result.rejected} rejected; {result.parts_per_minute:.1f} parts/min '
             f'(wall clock, {result.wall_time:.1f} s)']
    for reason, count in zip(result.reject_reasons, result.reject_counts):
        lines.append(f'    rejected {reason}: {count}')
    ways = Counter(r.verification.split(':')[0] for got in reports.values() for r in got[:1]
                   if getattr(r, 'verified', False))
    if ways:
        lines.append('    verified by ' + ', '.join(f'{way}: {n}' for way, n in sorted(
            ways.items())))
    lines.append(f"    {'stage':<10} {'p50 (s)':>8} {'p99 (s)':>8}")
    for stage, p50, p99 in zip(result.stage_names, result.stage_p50, result.stage_p99):
        lines.append(f'    {stage:<10} {p50:8.3f} {p99:8.3f}')
    twice = sorted(pid for pid, got in reports.items() if len(got) > 1)
    if twice:
        lines.append(f'    parts reported more than once: {twice}')
    return lines


def run(ctx: ScenarioContext) -> ScenarioResult:
    modes = (ctx.config.sections.get('cell_feed') or {}).get('modes') or DEFAULT_MODES
    lines, ok, summary, runs, delivered = [], True, [], {}, {}
    for mode in modes:
        result, reports = feed(ctx, mode)
        if result is None:
            lines.append(f"  {mode['name']}: {mode['action']} rejected the goal")
            ok = False
            continue
        lines += summary_lines(mode['name'], result, reports)
        once = len(reports) == result.fed and all(len(r) == 1 for r in reports.values())
        rate = result.delivered / result.fed if result.fed else 0.0
        ok &= result.success and once and rate >= float(mode['min_delivered_rate'])
        summary.append(f"{mode['name']} {result.delivered}/{result.fed} delivered")
        runs[f"{mode['name']} mode"] = [
            (r.part_id, s, t0, t1, r.outcome) for got in reports.values() for r in got[:1]
            for s, t0, t1 in zip(r.station_ids, r.station_starts, r.station_ends)]
        delivered[f"{mode['name']} mode"] = [
            max(r.station_ends) for got in reports.values() for r in got[:1]
            if r.outcome == 'delivered' and len(r.station_ends)]
    if ctx.plots and runs:
        from orienter_nodes.viz.cell_plots import plot_delivered, plot_timeline
        lines.append(f"  timeline: {plot_timeline(runs, ctx.out_dir / 'cell_timeline.png')}")
        lines.append('  throughput: '
                     f"{plot_delivered(delivered, ctx.out_dir / 'cell_throughput.png')}")
    return ScenarioResult('cell', ok, lines, ', '.join(summary) + ('' if ok else
                                                                   ' (below the required rate '
                                                                   'or not one report each)'))
