#!/usr/bin/env python3
"""Benchmark the recognition planners (Rao 1993, Sec. 2.2): time by parts and faces, depth sub/opt.

Part sets are random convex polygons (Valtr).  In the *hard* family every part is scaled so that
its smallest stable width is 1: the first reading then leaves one clique holding every part, the
worst case for the planners.  The *random* family keeps the polygons' own sizes.

Target (the planner's performance requirement, ``ACCEPT_MS``): the suboptimal planner plans for
20 parts of 12 edges in under 100 ms.
Times are the best of ``--repeats`` runs of the whole ``plan_recognition`` call (validation,
hulls, squeeze functions, Theorem-4 check, graph, tree, pseudo-twin report).

Writes the tables to bench/results/recognition.md and a plot to bench/results/recognition.png.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orienter_nodes.geometry.shapes import random_convex_polygon  # noqa: E402
from orienter_nodes.planning.recognition import plan_recognition  # noqa: E402
from orienter_nodes.planning.squeeze import SqueezeFunction  # noqa: E402

ACCEPT_PARTS, ACCEPT_FACES, ACCEPT_MS = 20, 12, 100.0


def part_set(seed: int, n_parts: int, faces: int, hard: bool) -> dict[str, np.ndarray]:
    """Random convex parts with ``faces`` edges; 'hard' scales all smallest stable widths to 1."""
    rng = np.random.default_rng(seed)
    parts: dict[str, np.ndarray] = {}
    while len(parts) < n_parts:
        poly = random_convex_polygon(faces, rng)
        if hard:
            g = SqueezeFunction.from_outline(poly)
            if len(g.stable_orientations) < 4:       # constant sigma: a true twin once scaled
                continue
            poly = poly / float(np.min(g.diameter(g.stable_orientations)))
        parts[f'p{len(parts)}'] = poly
    return parts


def timed(parts, repeats: int, **kw):
    best, plan = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        plan = plan_recognition(parts, **kw)
        best = min(best, time.perf_counter() - start)
    return best, plan


def table(header: list[str], rows: list[list]) -> str:
    out = ['| ' + ' | '.join(header) + ' |', '|' + '---|' * len(header)]
    out += ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows]
    return '\n'.join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--parts', type=int, nargs='+', default=[2, 5, 10, 20, 35, 50],
                    help='numbers of parts for the time-vs-parts table (12 faces each)')
    ap.add_argument('--faces', type=int, nargs='+', default=[4, 8, 12, 24, 48],
                    help='faces per part for the time-vs-faces table (20 parts)')
    ap.add_argument('--opt-parts', type=int, nargs='+', default=[2, 3, 4, 5, 6],
                    help='numbers of parts for the suboptimal-vs-optimal depth table (6 faces)')
    ap.add_argument('--seeds', type=int, default=5, help='part sets per row')
    ap.add_argument('--repeats', type=int, default=3, help='timing repeats (best is kept)')
    ap.add_argument('--out', type=pathlib.Path, default=ROOT / 'bench' / 'results',
                    help='directory for recognition.md and recognition.png')
    ap.add_argument('--no-plot', action='store_true', help='skip the matplotlib figure')
    args = ap.parse_args(argv)

    sections = []
    # ---- time vs parts
    rows, curves = [], {'hard': [], 'random': []}
    for n in args.parts:
        for family in ('hard', 'random'):
            ts, depths, qs = [], [], []
            for seed in range(args.seeds):
                t, plan = timed(part_set(seed, n, 12, family == 'hard'), args.repeats)
                ts.append(t)
                depths.append(plan.depth)
                qs.append(plan.largest_clique)
            curves[family].append(np.median(ts) * 1e3)
            rows.append([n, family, f'{np.median(ts) * 1e3:.1f}', f'{np.max(ts) * 1e3:.1f}',
                         f'{np.mean(qs):.1f}', f'{np.mean(depths):.2f}',
                         f'{np.median(ts) * 1e3 / n:.2f}'])
    sections.append('## Planning time against the number of parts (12 faces, suboptimal)\n\n'
                    + table(['parts', 'family', 'median ms', 'max ms', 'mean q', 'mean depth',
                             'ms per part'], rows))
    # ---- time vs faces
    rows = []
    for f in args.faces:
        ts, depths = [], []
        for seed in range(args.seeds):
            t, plan = timed(part_set(seed, 20, f, True), args.repeats)
            ts.append(t)
            depths.append(plan.depth)
        rows.append([f, f'{np.median(ts) * 1e3:.1f}', f'{np.max(ts) * 1e3:.1f}',
                     f'{np.mean(depths):.2f}', f'{np.median(ts) * 1e3 / f:.2f}'])
    sections.append('## Planning time against faces per part (20 parts, hard family)\n\n'
                    + table(['faces', 'median ms', 'max ms', 'mean depth', 'ms per face'], rows))
    # ---- suboptimal vs optimal
    rows = []
    for n in args.opt_parts:
        ds, do, ts, to, better = [], [], [], [], 0
        for seed in range(args.seeds):
            parts = part_set(seed, n, 6, True)
            t1, sub = timed(parts, 1)
            t2, opt = timed(parts, 1, planner='optimal')
            ds.append(sub.depth)
            do.append(opt.depth)
            ts.append(t1)
            to.append(t2)
            better += opt.depth < sub.depth
            assert opt.depth <= sub.depth, (n, seed)
        rows.append([n, f'{np.mean(ds):.2f}', f'{np.mean(do):.2f}',
                     f'{np.mean(ds) / np.mean(do):.2f}',
                     f'{better}/{args.seeds}', f'{np.median(ts) * 1e3:.1f}',
                     f'{np.median(to) * 1e3:.1f}'])
    sections.append('## Plan depth, suboptimal against optimal (6 faces, hard family)\n\n'
                    + table(['parts', 'depth sub', 'depth opt', 'ratio', 'opt shorter',
                             'ms sub', 'ms opt'], rows))
    # ---- acceptance
    t, plan = timed(part_set(0, ACCEPT_PARTS, ACCEPT_FACES, True), max(args.repeats, 5))
    ok = t * 1e3 < ACCEPT_MS
    sections.append(f'## Acceptance\n\nSuboptimal planner, {ACCEPT_PARTS} parts x {ACCEPT_FACES} '
                    f'edges (hard family, q = {plan.largest_clique}, depth {plan.depth}): '
                    f'**{t * 1e3:.1f} ms** (target < {ACCEPT_MS:.0f} ms): '
                    f'**{"PASS" if ok else "FAIL"}**')
    text = '# bench/recognition.py\n\n' + __doc__.split('\n\n')[1] + '\n\n' + '\n\n'.join(
        sections) + '\n'
    print(text)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / 'recognition.md').write_text(text)
    if not args.no_plot:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for family, ys in curves.items():
            ax.plot(args.parts, ys, 'o-', label=family)
        ax.axhline(ACCEPT_MS, color='grey', ls='--', label='100 ms target')
        ax.set_xlabel('parts (12 faces each)')
        ax.set_ylabel('median planning time (ms)')
        ax.set_title('Suboptimal recognition planner')
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.out / 'recognition.png', dpi=120)
    return 0 if ok else 1


if __name__ == '__main__':
    raise SystemExit(main())
