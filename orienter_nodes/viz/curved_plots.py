"""The plans of a curved part in one figure: d, Gamma and the push-grasp function, ramps shaded.

For a part bounded by segments and circular arcs (Rao 1993, Sec. 3.3) the transfer functions are
step-ramp functions (``planning.step_ramp``): on a ramp the part stays where it is (d, or the
radius, is constant there).  Panels, sharing the orientation axis phi:

* **d(phi)**, the jaw width (mm), the flat regions of d shaded;
* **Gamma(phi)** (squeeze, Sec. 3.3) with its ramps shaded and the squeeze plan drawn as in
  ``orientation_plots`` (a band per action under the phi axis, a bar at its image);
* **(Gamma o p)(phi)** (push-grasp, Sec. 3.4, Fact 3) the same way, when given;
* beside them, the **outline** at the final orientation between the closed jaws, as in
  ``orientation_plots``, and the key.

``curved_plan_figure`` builds the ``matplotlib.figure.Figure`` (no pyplot);
``plot_curved_plans`` writes it as a PNG.
"""

import math
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
import numpy as np

from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.viz.orientation_plots import (draw_outline, draw_plan, MM, PHI_LABEL,
                                                  PLAN_ROW, save_png, WIDTH_LABEL, within_turn)

_SAMPLES = 2000
RAMP_COLOUR = '#f3e3b5'


def curved_plan_figure(name: str, diameter, squeeze, squeeze_plan=None, push_grasp=None,
                       push_plan=None, outline=None) -> Figure:
    """The figure of the module docstring: ``diameter`` (callable d, m), ``squeeze`` (Gamma) and
    ``push_grasp`` (Gamma o p or None) are ``StepRampFunction``s, the plans ``OrientationPlan``s
    or None; ``outline`` ((n, 2), m, part frame, arcs sampled) is drawn at the squeeze plan's
    final orientation (the push-grasp plan's without one) beside the panels."""
    rows = 3 if push_grasp is not None else 2
    fig = Figure(figsize=(13.5, 4.0 * rows))
    grid = fig.add_gridspec(rows, 2, width_ratios=[2.3, 1.1])
    ax_d = fig.add_subplot(grid[0, 0])
    handles = _draw_width(ax_d, diameter, squeeze)
    ax_g = fig.add_subplot(grid[1, 0], sharex=ax_d)
    handles += draw_transfer(ax_g, squeeze, squeeze_plan, 'squeeze', 'Γ(φ)')
    if push_grasp is not None:
        ax_p = fig.add_subplot(grid[2, 0], sharex=ax_d)
        handles += draw_transfer(ax_p, push_grasp, push_plan, 'push-grasp', '(Γ∘p)(φ)')
    final = next((plan for plan in (squeeze_plan, push_plan) if plan is not None), None)
    if outline is not None and final is not None:
        draw_outline(fig.add_subplot(grid[0, 1]), outline, final.final_orientations[0])
        ax_key = fig.add_subplot(grid[1:, 1])
    else:
        ax_key = fig.add_subplot(grid[:, 1])
    ax_key.axis('off')
    ax_key.legend(handles=handles, loc='center left', fontsize=8, frameon=False,
                  title='key', title_fontsize=9, alignment='left')
    fig.suptitle(f"{name or 'part'}: squeeze period {math.degrees(squeeze.period):.1f}°"
                 + (f', push-grasp period {math.degrees(push_grasp.period):.1f}°'
                    if push_grasp is not None else ''), fontsize=12)
    fig.tight_layout()
    return fig


def plot_curved_plans(path, *args, **kwargs) -> Path:
    """Write ``curved_plan_figure(*args, **kwargs)`` as a PNG; the path written."""
    return save_png(curved_plan_figure(*args, **kwargs), path)


def _shade_ramps(ax, fn) -> None:
    for start, end, ramp in zip(fn.starts, fn.ends, fn.ramp):
        if ramp:
            for lo, hi in within_turn(start, end):
                ax.axvspan(lo, hi, color=RAMP_COLOUR, lw=0, zorder=0)


def _draw_width(ax, diameter, squeeze) -> list:
    phi = np.linspace(0.0, TWO_PI, _SAMPLES, endpoint=False)
    _shade_ramps(ax, squeeze)
    ax.plot(np.degrees(phi), diameter(np.mod(phi, math.pi)) * MM, color='tab:blue', lw=1.5)
    ax.set_ylabel(WIDTH_LABEL)
    ax.set_title('diameter function d: flat where the jaws rest on concentric arcs',
                 fontsize=10)
    ax.tick_params(labelbottom=False)
    return [Line2D([], [], color='tab:blue', lw=1.5, label='d(φ): jaw width'),
            Patch(color=RAMP_COLOUR, label='ramps: the action leaves the part where it is')]


def draw_transfer(ax, fn, plan, action: str, symbol: str) -> list:
    phi = np.linspace(0.0, TWO_PI, _SAMPLES, endpoint=False)
    _shade_ramps(ax, fn)
    value = fn(phi)
    value = np.where(value < phi - math.pi, value + TWO_PI, value)
    jumps = np.flatnonzero(np.abs(np.diff(value)) > math.radians(0.5)) + 1
    colour = 'tab:red' if action == 'squeeze' else 'tab:orange'
    for segment in np.split(np.arange(_SAMPLES), jumps):
        ax.plot(np.degrees(phi[segment]), np.degrees(value[segment]), color=colour, lw=1.8)
    ax.plot([0, 360], [0, 360], color='0.75', lw=0.8, ls=':')
    handles = [Line2D([], [], color=colour, lw=1.8,
                      label=f'{symbol}: where one {action} leaves the part')]
    low = 0.0
    if plan is not None and plan.gripper_angles:
        handles += draw_plan(ax, plan, fn.period, action)
        low = -PLAN_ROW * len(plan.gripper_angles) - 4
    ax.set_xlim(low, 364)
    ax.set_ylim(low, 364)
    ax.set_xticks(np.arange(0, 361, 45))
    ax.set_yticks(np.arange(0, 361, 45))
    ax.set_xlabel(PHI_LABEL)
    ax.set_ylabel(f'orientation after the {action} (deg)')
    ax.set_title(f"{action} function {symbol} and its plan (Algorithm A')", fontsize=10)
    return handles
