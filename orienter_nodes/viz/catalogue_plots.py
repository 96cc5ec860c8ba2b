"""Figures of the catalogue check (``planning.design.catalogue``), passed in as plain values.

* ``overview_figure``: every part's squeeze plan length against the largest gripper-angle error
  it absorbs (a plan of one squeeze absorbs any, drawn at the top), feedable parts in one
  colour, the others in another;
* ``pair_figure``: two parts the sensor cannot tell apart, side by side, and their diameter
  functions d(phi) over a half-turn on one axis (Theorem 4: one curve), with the suggested
  change drawn on its part and its d beside them.

Both build a ``matplotlib.figure.Figure`` (no pyplot); ``write_figure`` saves one as a PNG.
"""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.figure import Figure
import numpy as np

from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.hull import convex_hull

MM = 1000.0
ANY_ERROR_DEG = 95.0
"""Where a plan that absorbs any angle error is drawn (above every finite margin, < 90 deg)."""


def overview_figure(names, squeeze_lengths, margins, feedable, title: str = '') -> Figure:
    """Plan length (x) against the largest absorbable angle error (y, deg; ``math.inf``: any)
    per part; ``feedable`` colours the points."""
    fig = Figure(figsize=(8.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    lengths = np.asarray(squeeze_lengths, dtype=float)
    degrees = np.array([ANY_ERROR_DEG if math.isinf(m) else math.degrees(m) for m in margins])
    ok = np.asarray(feedable, dtype=bool)
    jitter = np.linspace(-0.15, 0.15, len(lengths)) if len(lengths) > 1 else np.zeros(1)
    for mask, colour, label in ((ok, '#1b7837', 'feedable'), (~ok, '#b2182b', 'not feedable')):
        if mask.any():
            ax.scatter(lengths[mask] + jitter[mask], degrees[mask], s=18, c=colour,
                       label=f'{label} ({int(mask.sum())})')
    ax.axhline(90.0, color='0.7', lw=0.8)
    ax.text(0.01, ANY_ERROR_DEG, 'any error', va='center', transform=ax.get_yaxis_transform(),
            fontsize=8, color='0.4')
    ax.set_xlabel('squeeze plan length (squeezes)')
    ax.set_ylabel('largest absorbable gripper-angle error (deg)')
    ax.set_ylim(0.0, ANY_ERROR_DEG + 5.0)
    ax.legend(loc='lower right', fontsize=8)
    ax.set_title(title or f'{len(names)} parts: squeeze plans and their margins')
    fig.tight_layout()
    return fig


def pair_figure(name_a: str, outline_a, name_b: str, outline_b, changed=None,
                changed_name: str = '', note: str = '') -> Figure:
    """Outlines (m, drawn in mm) of ``name_a`` and ``name_b`` and their d over [0, pi); with
    ``changed`` (the suggested outline of ``changed_name``) its outline and d too."""
    fig = Figure(figsize=(12.0, 4.2))
    grid = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 1.8])
    phi = np.linspace(0.0, math.pi, 1441)
    ax_d = fig.add_subplot(grid[0, 2])
    shapes = [(name_a, outline_a, '#2166ac', '-'), (name_b, outline_b, '#b35806', '--')]
    for k, (name, outline, colour, style) in enumerate(shapes):
        ax = fig.add_subplot(grid[0, k])
        _draw_outline(ax, outline, colour, name)
        if changed is not None and name == changed_name:
            _draw_outline(ax, changed, '#1b7837', f'{name}, changed', lw=1.0)
            ax.legend(fontsize=7, loc='best')
        ax_d.plot(np.degrees(phi), DiameterFunction(convex_hull(outline))(phi) * MM,
                  color=colour, ls=style, label=name)
    if changed is not None:
        ax_d.plot(np.degrees(phi), DiameterFunction(convex_hull(changed))(phi) * MM,
                  color='#1b7837', lw=1.0, label=f'{changed_name}, changed')
    ax_d.set_xlabel('part orientation relative to the gripper, φ (deg)')
    ax_d.set_ylabel('jaw width d(φ) (mm)')
    ax_d.legend(fontsize=8)
    fig.suptitle(f'{name_a} and {name_b}' + (f': {note}' if note else ''), fontsize=10)
    fig.tight_layout()
    return fig


def _draw_outline(ax, outline, colour: str, label: str, lw: float = 1.6) -> None:
    v = np.asarray(outline, dtype=float) * MM
    closed = np.vstack((v, v[:1]))
    ax.plot(closed[:, 0], closed[:, 1], color=colour, lw=lw, label=label)
    ax.set_aspect('equal')
    if not ax.get_title():
        ax.set_title(label, fontsize=9)
    ax.set_xlabel('x (mm)')
    ax.set_ylabel('y (mm)')


def write_figure(fig: Figure, path) -> Path:
    """Save ``fig`` as a PNG at ``path`` (folders made); the path written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    return path


MAX_PAIR_FIGURES = 12
"""Most pair figures one report gets."""


def write_catalogue_figures(result, folder, suggestions=()) -> list[str]:
    """The overview and one pair figure per indistinguishable pair (at most
    ``MAX_PAIR_FIGURES``) of a catalogue check ``result`` (``CatalogueCheck``) in ``folder``,
    with each pair's suggested change (``Suggestion``s) drawn; the file names written."""
    folder = Path(folder)
    names = [c.name for c in result.parts]
    written = [write_figure(overview_figure(
        names, [c.squeeze.length for c in result.parts],
        [c.squeeze.max_angle_error if c.squeeze.found else 0.0 for c in result.parts],
        [v.feedable for v in result.verdicts]), folder / 'overview.png').name]
    by_pair = {frozenset(s.pair): s for s in suggestions}
    pairs = [tuple(g[:2]) for g in result.twins] + [tuple(g[:2]) for g, _ in result.unseparated]
    for a, b in pairs[:MAX_PAIR_FIGURES]:
        s = by_pair.get(frozenset((a, b)))
        note = ('Theorem 4, one d' if any({a, b} <= set(g) for g in result.twins)
                else 'not separated at the sensor tolerance')
        if s is not None:
            note += f'; chamfer {s.chamfer.leg * MM:.3f} mm at vertex {s.chamfer.vertex} of ' \
                    f'{s.chamfer.part}'
        fig = pair_figure(a, result.outlines[a], b, result.outlines[b],
                          None if s is None else s.outline,
                          '' if s is None else s.chamfer.part, note)
        written.append(write_figure(fig, folder / f'pair_{a}_{b}.png').name)
    return written
