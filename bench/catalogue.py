#!/usr/bin/env python3
"""Benchmark the catalogue check: time by catalogue size, worker processes planning the parts.

Catalogues are ``twin_examples.random_catalogue``: random convex polygons of 3 to 12 vertices and
10 to 30 mm, a pie slice in every 25 parts and an E4 or E5 twin pair in every 50.  Each row is
one whole ``check_catalogue`` call (worker start-up, every part's classes, squeeze and
push-grasp plans and registration mark, the recognition plan over all polygons).

Target (issue requirement, ``ACCEPT_S``): 1,000 parts in under 60 s on this machine's 2 cores.
Writes the table to bench/results/catalogue.md.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import platform
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from orienter_nodes.planning.design.catalogue import check_catalogue, CheckSettings  # noqa: E402
from orienter_nodes.planning.design.twin_examples import random_catalogue  # noqa: E402

ACCEPT_PARTS, ACCEPT_S = 1000, 60.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--parts', type=int, nargs='+', default=[50, 100, 250, 500, 1000],
                    help='catalogue sizes (rows)')
    ap.add_argument('--workers', type=int, default=2, help='worker processes (default 2)')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--out', type=pathlib.Path, default=ROOT / 'bench' / 'results',
                    help='folder for catalogue.md')
    args = ap.parse_args()
    rows, previous = [], None
    for n in args.parts:
        parts = random_catalogue(n, np.random.default_rng(args.seed))
        start = time.perf_counter()
        result = check_catalogue(parts, CheckSettings(), workers=args.workers)
        seconds = time.perf_counter() - start
        growth = ('' if previous is None
                  else f'{seconds / previous[1]:.2f} for x{n / previous[0]:.1f}')
        previous = (n, seconds)
        limit = ACCEPT_S * n / ACCEPT_PARTS
        rows.append(f'| {n} | {args.workers} | {seconds:.2f} | {1e3 * seconds / n:.1f} | '
                    f'{seconds / limit:.3f} | {growth} | {len(result.twins)} | '
                    f'{result.recognition_depth} |')
        print(rows[-1], flush=True)
    ok = all(float(r.split('|')[3]) < ACCEPT_S for r, n in zip(rows, args.parts)
             if n == ACCEPT_PARTS)
    text = '\n'.join([
        '# Catalogue check (orienter catalogue check, /check_catalogue)', '',
        f'{platform.python_version()}, numpy {np.__version__}, {os.cpu_count()} cores; '
        f'seed {args.seed}; one run per row (the machine is shared: times vary by tens of %).',
        '', f'Target: {ACCEPT_PARTS} parts in under {ACCEPT_S:g} s. Ratio to limit: time over '
        f'the target scaled to the row ({ACCEPT_S:g} s x parts / {ACCEPT_PARTS}). Growth: time '
        'over the previous row\'s.', '',
        '| parts | workers | time (s) | ms per part | ratio to limit | growth | Theorem 4 '
        'groups | recognition depth |', '|---|---|---|---|---|---|---|---|', *rows, '',
        f"1,000 parts: {'PASS' if ok else 'not measured or FAIL'}.", ''])
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / 'catalogue.md').write_text(text)
    print(f'wrote {args.out / "catalogue.md"}')
    return 0 if ok or ACCEPT_PARTS not in args.parts else 1


if __name__ == '__main__':
    raise SystemExit(main())
