"""Animation of a reconfiguration run: an animated GIF, one frame per round shown, each labelled
with the round number and the moves made so far (matplotlib's animation with the Pillow writer,
no pyplot, so the caller's backend is left alone).

A long run is subsampled like the contact sheet (``render.sheet_rounds``: every k-th round and
the last), so the frame count stays at most ``MAX_FRAMES`` and the title says which rounds were
skipped.  The moves so far are counted from the frames themselves: in the synchronous rounds
of Walter-Welch-Amato (Sec. IV-B) a module moves at most once per round, always into a
neighbouring cell, so a round's moves are the modules whose cell changed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.swarm.lattice import Cell, cartesian
from orienter_nodes.swarm.render import COLOURS, moved_cells, ordinal, sheet_rounds

#: Frames of an animation at most (beyond, every k-th round and the last).
MAX_FRAMES = 150
#: Frames per second of the GIF.
FPS = 8
_HEX_RADIUS = 0.95


@dataclass(frozen=True)
class Animation:
    """What was written: the file, the rounds shown (0 = the start) and their spacing."""

    path: Path
    rounds: tuple[int, ...]
    step: int

    def description(self) -> str:
        """A sentence for a report: which rounds the frames show."""
        if self.step == 1:
            return f'{self.path}: one frame per round, start and rounds 1-{self.rounds[-1]}'
        return (f'{self.path}: {len(self.rounds)} frames, every {ordinal(self.step)} round '
                f'and the last of {self.rounds[-1]} rounds (the rounds between are skipped)')


def moves_so_far(frames: Sequence[Sequence[Cell]]) -> list[int]:
    """Total moves after each round: element k counts the modules that moved in rounds 1..k."""
    totals = [0]
    for before, after in zip(frames, frames[1:]):
        totals.append(totals[-1] + sum(a != b for a, b in zip(before, after)))
    return totals


def _hexagon(cell: Cell) -> list[tuple[float, float]]:
    cx, cy = cartesian(cell)
    return [(cx + _HEX_RADIUS * math.cos(k * math.pi / 3),
             cy + _HEX_RADIUS * math.sin(k * math.pi / 3)) for k in range(6)]


def animation_figure(frames: Sequence[Sequence[Cell]], goal: Iterable[Cell],
                     max_frames: int = MAX_FRAMES, title: str = ''):
    """(figure, update, rounds shown, step): ``update(k)`` draws the run after round k."""
    if not frames:
        raise InputError('there are no frames to animate')
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import PolyCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch
    picks, step = sheet_rounds(len(frames), max_frames)
    goal = set(goal)
    totals = moves_so_far(frames)
    points = [cartesian(c) for frame in frames for c in frame] + [cartesian(c) for c in goal]
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    width, height = max(xs) - min(xs) + 2, max(ys) - min(ys) + 2
    scale = min(7.0 / width, 6.0 / height, 0.6)
    fig = Figure(figsize=(max(width * scale, 5.6), max(height * scale, 3.0) + 1.2))
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.02, 0.1, 0.96, 0.74))
    ax.set_xlim(min(xs) - 1, max(xs) + 1)
    ax.set_ylim(min(ys) - 1, max(ys) + 1)
    ax.set_aspect('equal')
    ax.axis('off')
    ax.add_collection(PolyCollection([_hexagon(c) for c in sorted(goal)],
                                     facecolors=COLOURS['goal'], edgecolors='black',
                                     linewidths=0.3))
    modules = PolyCollection([], edgecolors='black', linewidths=0.3)
    ax.add_collection(modules)
    label = fig.text(0.5, 0.86, '', ha='center', fontsize=11, family='monospace')
    rounds = len(frames) - 1
    shown = ('every round' if step == 1 else
             f'every {ordinal(step)} round and the last (subsampled to {len(picks)} frames)')
    fig.suptitle(f"{title or 'hex swarm reconfiguration'}\n{len(frames[0])} modules, "
                 f'{rounds} rounds, {totals[-1]} moves; {shown}', fontsize=9)
    key = [Patch(facecolor=COLOURS[name], edgecolor='black', linewidth=0.3, label=text)
           for name, text in (('goal', 'empty goal cell'), ('module', 'module'),
                              ('placed', 'on a goal cell'), ('moved', 'moved this round'))]
    fig.legend(handles=key, loc='lower center', ncol=4, fontsize=7, frameon=False)

    def update(k: int):
        cells, moved = frames[k], moved_cells(frames, k)
        modules.set_verts([_hexagon(c) for c in cells])
        modules.set_facecolors([COLOURS['moved'] if c in moved else
                                COLOURS['placed'] if c in goal else COLOURS['module']
                                for c in cells])
        label.set_text(f'round {k:>{len(str(rounds))}}/{rounds}   moves so far '
                       f'{totals[k]:>{len(str(totals[-1]))}}')
        return modules, label

    return fig, update, picks, step


def swarm_animation(frames: Sequence[Sequence[Cell]], goal: Iterable[Cell], path: str | Path,
                    max_frames: int = MAX_FRAMES, fps: int = FPS, title: str = '') -> Animation:
    """Write the run (frames[k] = module cells after round k) as an animated GIF at ``path``."""
    if fps < 1:
        raise InputError(f'fps is {fps}; it must be at least 1')
    from matplotlib.animation import FuncAnimation, PillowWriter
    fig, update, picks, step = animation_figure(frames, goal, max_frames, title)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    movie = FuncAnimation(fig, update, frames=picks, blit=False, repeat=False)
    movie.save(path, writer=PillowWriter(fps=fps), dpi=80)
    return Animation(path, tuple(picks), step)
