"""Plot of the diameter function d, the squeeze function Gamma and an orienting plan.

The figure is a ``matplotlib.figure.Figure`` written with its own ``savefig``: no pyplot, no
global state, so the caller's backend and open figures are left alone.
"""

import math
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure
import numpy as np

from orienter_nodes.geometry.angles import TWO_PI

_SAMPLES = 2000


def plot_diameter_and_squeeze(squeeze, path, plan=None) -> Path:
    """Write a PNG with d(phi) (top) and Gamma(phi) (bottom) over [0, 360) degrees.

    Minima of d (stable orientations) are dots, maxima (step boundaries) dashed lines.  With a
    ``plan`` (``OrientationPlan``) the intervals Phi_j of Algorithm A are shaded on the Gamma
    panel, each with its image Gamma(Phi_j) drawn as a bar on the vertical axis side.
    Returns the path written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    phi = np.linspace(0.0, TWO_PI, _SAMPLES, endpoint=False)
    deg = np.degrees
    fig = Figure(figsize=(9, 7))
    ax_d, ax_g = fig.subplots(2, 1, sharex=True, gridspec_kw={'height_ratios': [1, 1.3]})
    ax_d.plot(deg(phi), squeeze.diameter(phi), color='tab:blue', lw=1.5, label='d(phi)')
    stable = squeeze.stable_orientations
    ax_d.plot(deg(stable), squeeze.diameter(stable), 'o', color='tab:green',
              label='minima (stable)')
    for x in squeeze.unstable_orientations:
        ax_d.axvline(deg(x), color='0.6', ls='--', lw=0.7)
        ax_g.axvline(deg(x), color='0.6', ls='--', lw=0.7)
    ax_d.set_ylabel('jaw width d (m)')
    ax_d.set_title(f'{len(squeeze.hull)}-vertex hull: {len(squeeze.step_starts)} steps over '
                   f'360 deg, period {math.degrees(squeeze.period):.2f} deg')
    ax_d.legend(loc='upper right', fontsize=8)
    gamma = squeeze(phi)
    jumps = np.flatnonzero(np.abs(np.diff(gamma)) > 1e-6) + 1
    for segment in np.split(np.arange(_SAMPLES), jumps):
        ax_g.plot(deg(phi[segment]), deg(gamma[segment]), color='tab:red', lw=1.8)
    ax_g.plot([0, 360], [0, 360], color='0.8', lw=0.8, ls=':')
    if plan is not None:
        _draw_plan(ax_g, plan)
    ax_g.set_xlabel('orientation relative to the gripper, phi (deg)')
    ax_g.set_ylabel('Gamma(phi) (deg)')
    ax_g.set_xlim(0, 360)
    ax_g.set_ylim(0, 360)
    ax_g.set_xticks(np.arange(0, 361, 45))
    ax_g.set_yticks(np.arange(0, 361, 45))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return path


def _draw_plan(ax, plan) -> None:
    colours = matplotlib.colormaps['viridis'](np.linspace(0.0, 0.85, max(plan.length, 2)))
    for j, ((lo, hi), (img_lo, img_hi)) in enumerate(zip(plan.intervals, plan.images)):
        colour = colours[j]
        for shift in (-TWO_PI, 0.0):
            ax.axvspan(math.degrees(lo + shift), math.degrees(hi + shift), ymin=0.05 * j,
                       ymax=0.05 * j + 0.04, color=colour, alpha=0.9, lw=0)
        ax.text(math.degrees(0.5 * (lo + hi)) % 360, 360 * (0.05 * j + 0.045),
                f'Phi_{j + 1} ({math.degrees(hi - lo):.1f} deg)', fontsize=7, ha='center',
                color=colour)
        x = 2 + 5 * j
        for shift in (-TWO_PI, 0.0):
            ax.plot([x, x], [math.degrees(img_lo + shift), math.degrees(img_hi + shift)],
                    color=colour, lw=4, solid_capstyle='butt', marker='_', ms=8, mew=2)
    angles = ', '.join(f'{math.degrees(b):.1f}' for b in plan.gripper_angles)
    ax.set_title(f'plan: {plan.length} squeeze(s) at {angles} deg; bars at the foot: intervals '
                 'Phi_j, bars at the left: images Gamma(Phi_j)', fontsize=8)
