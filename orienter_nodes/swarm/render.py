"""Rendering of rounds: ASCII lattice and matplotlib contact sheet.

ASCII layout: column x of the lattice is text column 2(x - x_min); a cell (x, y) is on text row
r_max - (2y + x), so neighbouring columns are offset by half a cell as on the hex lattice
(``lattice``: flat-topped hexagons, north up).  Symbols: ``#`` module on a goal cell, ``o``
module elsewhere, ``.`` empty goal cell, ``*`` module that moved this round.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Iterable, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import Cell, cartesian

MODULE_ON_GOAL, MODULE, EMPTY_GOAL, MOVED = '#', 'o', '.', '*'
#: Contact sheets show at most this many panels (frames are subsampled evenly).
MAX_PANELS = 36
COLOURS = {'goal': '#dddddd', 'module': '#4477aa', 'placed': '#228833', 'moved': '#ee6677'}


def ascii_frame(modules: Iterable[Cell], goal: Iterable[Cell] = (),
                moved: Iterable[Cell] = ()) -> str:
    """Render one round as text (see the module docstring for the symbols)."""
    modules, goal, moved = set(modules), set(goal), set(moved)
    cells = modules | goal
    if not cells:
        return ''
    x_min = min(x for x, _ in cells)
    rows = [2 * y + x for x, y in cells]
    r_max, r_min = max(rows), min(rows)
    width = 2 * (max(x for x, _ in cells) - x_min) + 1
    grid = [[' '] * width for _ in range(r_max - r_min + 1)]
    for cell in cells:
        x, y = cell
        if cell in moved:
            char = MOVED
        elif cell in modules:
            char = MODULE_ON_GOAL if cell in goal else MODULE
        else:
            char = EMPTY_GOAL
        grid[r_max - (2 * y + x)][2 * (x - x_min)] = char
    return '\n'.join(''.join(row).rstrip() for row in grid)


def _limits(frames: Sequence[Sequence[Cell]], goal: set[Cell]) -> tuple[tuple, tuple]:
    points = [cartesian(c) for frame in frames for c in frame] + [cartesian(c) for c in goal]
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return (min(xs) - 1, max(xs) + 1), (min(ys) - 1, max(ys) + 1)


def _draw(ax, modules: Sequence[Cell], goal: set[Cell], moved: set[Cell],
          limits: tuple[tuple, tuple]) -> None:
    from matplotlib.patches import RegularPolygon
    for cell in goal | set(modules):
        if cell in moved:
            colour = COLOURS['moved']
        elif cell in modules:
            colour = COLOURS['placed'] if cell in goal else COLOURS['module']
        else:
            colour = COLOURS['goal']
        ax.add_patch(RegularPolygon(cartesian(cell), 6, radius=0.95, orientation=math.pi / 6,
                                    facecolor=colour, edgecolor='black', linewidth=0.3))
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_aspect('equal')
    ax.axis('off')


def moved_cells(frames: Sequence[Sequence[Cell]], k: int) -> set[Cell]:
    """The cells modules entered in round k (none in round 0)."""
    if k == 0:
        return set()
    return {b for a, b in zip(frames[k - 1], frames[k]) if a != b}


def contact_sheet(frames: Sequence[Sequence[Cell]], goal: Iterable[Cell], path: str | Path,
                  columns: int = 6, max_panels: int = MAX_PANELS) -> Path:
    """Save a grid of round pictures (frames[k] = module cells after round k) as a PNG."""
    if not frames:
        raise InputError('there are no frames to render')
    if columns < 1 or max_panels < 1:
        raise InputError('columns and max_panels must be at least 1')
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    count = min(len(frames), max_panels)
    picks = sorted({round(i * (len(frames) - 1) / max(count - 1, 1)) for i in range(count)})
    rows = math.ceil(len(picks) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(2.2 * columns, 2.2 * rows), squeeze=False)
    goal = set(goal)
    limits = _limits(frames, goal)
    for ax in axes.flat:
        ax.axis('off')
    for ax, k in zip(axes.flat, picks):
        _draw(ax, frames[k], goal, moved_cells(frames, k), limits)
        ax.set_title(f'round {k}', fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
