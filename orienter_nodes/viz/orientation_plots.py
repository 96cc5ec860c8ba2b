"""The orienting plan of one part in one figure: its diameter and squeeze functions, the outline.

Three panels and a key (Rao 1993, Sec. 1.4.1 for d and Gamma; Sec. 3.1.1 and Goldberg 1993 for
the plan):

* **d(phi)**, the jaw width (mm) when the part touches both jaws at orientation phi relative to
  the gripper: stable orientations (minima) as dots, step boundaries (maxima) as dashed lines,
  the width the plan ends at as a line;
* **Gamma(phi)**, where one squeeze leaves the part: each squeeze of the plan, in execution order,
  is a coloured band on the orientations Phi it must receive and a bar at its result
  Gamma(Phi), labelled with its gripper angle beta;
* the **outline** at the final orientation between the closed jaws, drawn in the gripper frame
  (mm), with the final width.

The key sits beside the panels, so it covers no curve.  ``orientation_figure`` builds the
``matplotlib.figure.Figure`` (no pyplot, no global state: the caller's backend and open figures
are left alone); ``plot_diameter_and_squeeze`` writes it as a PNG.
"""

import math
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Polygon
import numpy as np

from orienter_nodes.geometry.angles import TWO_PI

_SAMPLES = 2000
MM = 1000.0
"""Millimetres per metre: every width on the figure is in mm."""

WIDTH_LABEL = 'jaw width d(φ) (mm)'
GAMMA_LABEL = 'orientation after the squeeze, Γ(φ) (deg)'
PHI_LABEL = 'part orientation relative to the gripper, φ (deg)'


def orientation_figure(squeeze, plan=None, name: str = '', outline=None) -> Figure:
    """The figure of the module docstring for ``squeeze`` (a ``SqueezeFunction``) and ``plan``
    (an ``OrientationPlan`` or None); ``outline`` ((n, 2), m, part frame; default the hull) is
    drawn at the plan's final orientation."""
    fig = Figure(figsize=(13.5, 8.2))
    grid = fig.add_gridspec(2, 2, width_ratios=[2.3, 1.1], height_ratios=[1, 1.3])
    ax_d = fig.add_subplot(grid[0, 0])
    ax_g = fig.add_subplot(grid[1, 0], sharex=ax_d)
    ax_part = fig.add_subplot(grid[0, 1])
    ax_key = fig.add_subplot(grid[1, 1])
    handles = _draw_diameter(ax_d, squeeze, plan)
    handles += _draw_squeeze(ax_g, squeeze, plan)
    phi = plan.final_orientations[0] if plan is not None else float(
        squeeze.stable_orientations[0])
    draw_outline(ax_part, squeeze.hull if outline is None else outline, phi)
    ax_key.axis('off')
    ax_key.legend(handles=handles, loc='center left', fontsize=8, frameon=False,
                  title='key', title_fontsize=9, alignment='left')
    steps = len(squeeze.step_starts)
    what = (f'plan of {plan.length} squeeze(s)' if plan is not None else 'no plan')
    fig.suptitle(f"{name or 'part'}: {len(squeeze.hull)}-vertex hull, {steps} squeeze steps "
                 f'over 360°, symmetry period {math.degrees(squeeze.period):.1f}°; {what}',
                 fontsize=12)
    fig.tight_layout()
    return fig


def plot_diameter_and_squeeze(squeeze, path, plan=None, name: str = '', outline=None) -> Path:
    """Write ``orientation_figure(squeeze, plan, name, outline)`` as a PNG; the path written."""
    return save_png(orientation_figure(squeeze, plan, name, outline), path)


def save_png(fig, path, dpi: int = 100) -> Path:
    """Write ``fig`` as a PNG at ``path`` (its folder made if needed); the path written."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    return path


def _draw_diameter(ax, squeeze, plan) -> list:
    phi = np.linspace(0.0, TWO_PI, _SAMPLES, endpoint=False)
    ax.plot(np.degrees(phi), squeeze.diameter(phi) * MM, color='tab:blue', lw=1.5)
    stable = squeeze.stable_orientations
    ax.plot(np.degrees(stable), squeeze.diameter(stable) * MM, 'o', color='tab:green', ms=5)
    for x in squeeze.unstable_orientations:
        ax.axvline(math.degrees(x), color='0.6', ls='--', lw=0.7)
    handles = [Line2D([], [], color='tab:blue', lw=1.5,
                      label='d(φ): jaw width with the part between the jaws'),
               Line2D([], [], color='tab:green', marker='o', ls='', ms=5,
                      label='stable orientations (minima of d)'),
               Line2D([], [], color='0.6', ls='--', lw=0.7,
                      label='step boundaries (maxima of d, unstable)')]
    if plan is not None:
        ax.axhline(plan.final_width * MM, color='tab:purple', lw=1.0, ls='-.')
        handles.append(Line2D([], [], color='tab:purple', lw=1.0, ls='-.',
                              label=f'final width {plan.final_width * MM:.3f} mm'))
    ax.set_ylabel(WIDTH_LABEL)
    ax.set_title('diameter function d: the jaw width at each orientation', fontsize=10)
    ax.tick_params(labelbottom=False)
    return handles


def _draw_squeeze(ax, squeeze, plan) -> list:
    phi = np.linspace(0.0, TWO_PI, _SAMPLES, endpoint=False)
    gamma = squeeze(phi)
    gamma = np.where(gamma < phi - math.pi, gamma + TWO_PI, gamma)   # the fixed point 0 = 360
    jumps = np.flatnonzero(np.abs(np.diff(gamma)) > 1e-6) + 1
    for segment in np.split(np.arange(_SAMPLES), jumps):
        ax.plot(np.degrees(phi[segment]), np.degrees(gamma[segment]), color='tab:red', lw=1.8)
    for x in squeeze.unstable_orientations:
        ax.axvline(math.degrees(x), color='0.6', ls='--', lw=0.7)
    ax.plot([0, 360], [0, 360], color='0.75', lw=0.8, ls=':')
    handles = [Line2D([], [], color='tab:red', lw=1.8,
                      label='Γ(φ): where one squeeze leaves the part'),
               Line2D([], [], color='0.75', lw=0.8, ls=':', label='Γ = φ (no change)')]
    low, left = 0.0, 0.0
    if plan is not None:
        handles += draw_plan(ax, plan, squeeze.period)
        low, left = -PLAN_ROW * plan.length - 4, -PLAN_ROW * plan.length - 4
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(GAMMA_LABEL)
    ax.set_xlim(left, 364)
    ax.set_ylim(low, 364)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_yticks(np.arange(0, 361, 45))
    ax.set_title('squeeze function Γ and the plan (Algorithm A)', fontsize=10)
    return handles


PLAN_ROW = 20.0
"""Degrees of axis each squeeze of the plan gets below and left of the [0, 360) square."""


def draw_plan(ax, plan, period: float, action: str = 'squeeze') -> list:
    """Each executed action k (a squeeze, or a push-grasp): a band under the phi axis over the
    orientations Phi it takes, a bar left of the transfer function's axis over its result
    Gamma(Phi), both in its colour; the key's entries."""
    count = plan.length
    colours = matplotlib.colormaps['viridis'](np.linspace(0.0, 0.85, max(count, 2)))
    handles = []
    stages = list(zip(plan.intervals, plan.images))[::-1]      # execution order
    for k, (beta, ((lo, hi), (img_lo, img_hi))) in enumerate(zip(plan.gripper_angles, stages)):
        colour = colours[k]
        base = -PLAN_ROW * (k + 1)
        half = max(0.5 * (img_hi - img_lo), math.radians(2.0))   # a single point stays visible
        mid = 0.5 * (img_lo + img_hi)
        for start, end in within_turn(lo, hi):
            ax.fill_between([start, end], base + 2, base + PLAN_ROW - 2, color=colour, lw=0)
        for start, end in within_turn(mid - half, mid + half):
            ax.fill_betweenx([start, end], base + 2, base + PLAN_ROW - 2, color=colour, lw=0)
        ax.text(min(max(math.degrees(0.5 * (lo + hi)) % 360, 40), 320), base + PLAN_ROW / 2,
                f'{k + 1}: β = {math.degrees(beta):.1f}°', fontsize=7, ha='center',
                va='center', color='white' if k < count / 2 else 'black')
        taken = ('any orientation' if hi - lo >= period - 1e-9
                 else f'an interval Φ of {math.degrees(hi - lo):.1f}°')
        handles.append(Patch(color=colour, label=f'{action} {k + 1} at gripper angle '
                             f'β = {math.degrees(beta):.1f}°:\n  takes {taken} (band under φ), '
                             'leaves Γ(Φ) (bar beside Γ)'))
    ax.axhline(0.0, color='black', lw=0.6)
    ax.axvline(0.0, color='black', lw=0.6)
    return handles


def within_turn(lo: float, hi: float) -> list[tuple[float, float]]:
    """The arc [lo, hi] (rad) as pieces (deg) inside [0, 360], split where it wraps."""
    pieces = []
    for shift in (-TWO_PI, 0.0, TWO_PI):
        start, end = max(lo + shift, 0.0), min(hi + shift, TWO_PI)
        if end > start:
            pieces.append((math.degrees(start), math.degrees(end)))
    return pieces


def draw_outline(ax, outline, phi: float) -> None:
    """The outline ((n, 2), m, part frame; for arcs a polygon through them) at the relative
    orientation ``phi`` between the closed jaws, in the gripper frame (mm), with the width they
    read: its extent across the jaws (the convex hull's, since the hull's corners are points of
    the outline)."""
    points = np.asarray(outline, dtype=float)
    c, s = math.cos(phi), math.sin(phi)
    turned = points @ np.array([[c, s], [-s, c]])              # R(phi) v, row vectors
    low, high = turned[:, 1].min(), turned[:, 1].max()
    centre = np.array([(turned[:, 0].min() + turned[:, 0].max()) / 2, (low + high) / 2])
    turned = (turned - centre) * MM
    half = (high - low) / 2 * MM
    reach = max(np.abs(turned[:, 0]).max(), half) * 1.35
    ax.add_patch(Polygon(turned, closed=True, facecolor='#cfe0f3', edgecolor='tab:blue', lw=1.2))
    for y in (-half, half):
        ax.plot([-reach, reach], [y, y], color='0.25', lw=4, solid_capstyle='butt')
    ax.annotate('', xy=(reach * 0.88, half), xytext=(reach * 0.88, -half),
                arrowprops=dict(arrowstyle='<->', color='tab:purple', lw=1.0))
    ax.text(reach * 0.84, 0.0, f'{2 * half:.2f} mm', color='tab:purple', ha='right',
            va='center', fontsize=8, rotation=90)
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect('equal')
    ax.set_xlabel('along the jaws, x (mm)')
    ax.set_ylabel('closing direction, y (mm)')
    ax.set_title(f'after the plan: φ = {math.degrees(phi):.1f}° between the jaws\n'
                 '(gripper frame; jaws in grey)', fontsize=10)
