"""Rendering of rounds: ASCII lattice and a matplotlib contact sheet (one panel per round).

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
#: Contact sheets show at most this many panels (beyond, every k-th round and the last).
MAX_PANELS = 64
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


def sheet_rounds(count: int, max_panels: int = MAX_PANELS) -> tuple[list[int], int]:
    """(the rounds a sheet of ``count`` frames shows, the spacing between them).

    Every round when ``count <= max_panels``; else every ``step``-th round from round 0, and the
    last round always, so that at most ``max_panels`` are shown and the sheet says which.
    """
    if count < 1 or max_panels < 2:
        raise InputError('a contact sheet needs at least one frame and room for two panels')
    if count <= max_panels:
        return list(range(count)), 1
    step = math.ceil((count - 1) / (max_panels - 1))
    picks = list(range(0, count - 1, step))
    return picks + [count - 1], step


def ordinal(n: int) -> str:
    """2nd, 3rd, 4th, 11th, 21st ..."""
    suffix = 'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')
    return f'{n}{suffix}'


def contact_sheet_figure(frames: Sequence[Sequence[Cell]], goal: Iterable[Cell],
                         columns: int = 8, max_panels: int = MAX_PANELS, title: str = ''):
    """A ``matplotlib.figure.Figure``: one panel per round shown (``sheet_rounds``), titled
    ``round k``, a key of the four cell colours, and a title that says how many rounds the run
    had and which the sheet shows.  No pyplot: the caller's backend is left alone."""
    if not frames:
        raise InputError('there are no frames to render')
    if columns < 1:
        raise InputError('columns must be at least 1')
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch
    picks, step = sheet_rounds(len(frames), max_panels)
    columns = min(columns, len(picks))
    rows = math.ceil(len(picks) / columns)
    fig = Figure(figsize=(1.9 * columns, 1.9 * rows + 1.3))
    axes = fig.subplots(rows, columns, squeeze=False)
    goal = set(goal)
    limits = _limits(frames, goal)
    for ax in axes.flat:
        ax.axis('off')
    for ax, k in zip(axes.flat, picks):
        _draw(ax, frames[k], goal, moved_cells(frames, k), limits)
        ax.set_title(f'round {k}', fontsize=8)
    rounds = len(frames) - 1
    shown = (f'all {len(frames)} frames shown (start and rounds 1-{rounds})' if step == 1 else
             f'{len(picks)} of {len(frames)} frames shown: every {ordinal(step)} round and the last; '
             'the rounds between are skipped')
    fig.suptitle(f"{title or 'hex swarm reconfiguration'}: {len(frames[0])} modules, "
                 f'{rounds} rounds; {shown}', fontsize=11)
    key = [Patch(facecolor=COLOURS[name], edgecolor='black', linewidth=0.3, label=label)
           for name, label in (('goal', 'goal cell, still empty'),
                               ('module', 'module, not yet on the goal'),
                               ('placed', 'module on a goal cell'),
                               ('moved', 'module that moved in this round'))]
    fig.legend(handles=key, loc='lower center', ncol=4, fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.9 / (1.9 * rows + 1.3), 1, 1 - 0.5 / (1.9 * rows + 1.3)))
    return fig


def contact_sheet(frames: Sequence[Sequence[Cell]], goal: Iterable[Cell], path: str | Path,
                  columns: int = 8, max_panels: int = MAX_PANELS, title: str = '') -> Path:
    """Save ``contact_sheet_figure`` (frames[k] = module cells after round k) as a PNG."""
    fig = contact_sheet_figure(frames, goal, columns, max_panels, title)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    return path
