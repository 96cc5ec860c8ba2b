"""One part planned without and with jaw friction, side by side (Rao 1993, Sec. 3.5).

Left: the squeeze function Gamma and the frictionless plan (Algorithm A).  Right: the same
Gamma with the friction orientations at the gripper's mu shaded and the plan under friction
(guaranteed below c_1, Theorem 19; Algorithm A' on Gamma_f otherwise).  Each panel's title
gives the plan's case and how often it reached its predicted orientation in the simulated
gripper at that mu; the key names the squeezes of the plan under friction.  ``friction_figure`` builds the ``matplotlib.figure.Figure`` (no pyplot),
``plot_friction_plans`` writes it as a PNG.
"""

import math
from pathlib import Path

from matplotlib.figure import Figure
from matplotlib.patches import Patch
import numpy as np

from orienter_nodes.viz.curved_plots import draw_transfer
from orienter_nodes.viz.orientation_plots import save_png, within_turn

FRICTION_COLOUR = '#f6c9c0'


def friction_figure(name: str, squeeze, frictionless_plan, friction_plan, mu: float,
                    zones, case: str, rates: tuple[float, float]) -> Figure:
    """The figure of the module docstring.  ``squeeze`` is Gamma (``StepRampFunction``), the
    plans ``OrientationPlan``s, ``zones`` the friction orientations ((k, 2), rad), ``rates``
    the simulator's success of (frictionless plan, plan under friction) at ``mu``."""
    fig = Figure(figsize=(15.0, 6.2))
    grid = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.0, 0.55])
    left = fig.add_subplot(grid[0, 0])
    draw_transfer(left, squeeze, frictionless_plan, 'squeeze', 'Γ(φ)')
    left.set_title(f'frictionless plan: {len(frictionless_plan.gripper_angles)} squeezes, '
                   f'{rates[0]:.0%} oriented at μ = {mu:g}', fontsize=10)
    right = fig.add_subplot(grid[0, 1], sharey=left)
    for lo, hi in np.asarray(zones).reshape(-1, 2):
        for a, b in within_turn(lo, hi):
            right.axvspan(a, b, color=FRICTION_COLOUR, lw=0,
                          zorder=0)
    handles = draw_transfer(right, squeeze, friction_plan, 'squeeze', 'Γ(φ)')
    right.set_title(f'plan at μ = {mu:g} ({case}): {len(friction_plan.gripper_angles)} '
                    f'squeezes, {rates[1]:.0%} oriented', fontsize=10)
    handles.append(Patch(color=FRICTION_COLOUR,
                         label=f'friction orientations at μ = {mu:g}: the part may wedge'))
    key = fig.add_subplot(grid[0, 2])
    key.axis('off')
    key.legend(handles=handles, loc='center left', fontsize=8, frameon=False, title='key',
               title_fontsize=9, alignment='left')
    fig.suptitle(f"{name}: squeeze plans without and with jaw friction "
                 f"(friction angle {math.degrees(math.atan(mu)):.1f}°)", fontsize=12)
    fig.tight_layout()
    return fig


def plot_friction_plans(path, *args, **kwargs) -> Path:
    """Write ``friction_figure(*args, **kwargs)`` as a PNG; the path written."""
    return save_png(friction_figure(*args, **kwargs), path)
