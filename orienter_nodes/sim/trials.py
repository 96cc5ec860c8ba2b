"""Plans and single squeezes run many times in the simulated gripper, for checking a model.

A plan (gripper angles, predicted final orientations, period) is executed from given start
orientations of the part, its vertex centroid at the gripper centre; the result is the final
orientation relative to the last gripper angle and how far it is from the nearest predicted
one, modulo the period.  This is how the planner's transfer functions (frictionless, or under
friction: Rao 1993, Sec. 3.5) are held against pymunk's Coulomb contacts.  Planning is the
caller's: this module only executes.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap_signed
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.sim.gripper import GripperSim

MAX_TRIALS = 100_000
"""Most starts one call runs: a bound on a call's time (a plan takes about 0.1 s)."""


def plan_finals(sim: GripperSim, outline, gripper_angles: Sequence[float],
                starts: Sequence[float], bulges=None) -> np.ndarray:
    """The part's final orientation relative to the last gripper angle (rad, [0, 2 pi)) after
    ``sim`` executes the squeeze plan ``gripper_angles`` from each start orientation psi_0
    (rad, world) in ``starts``."""
    starts = np.asarray(starts, dtype=np.float64).ravel()
    if len(starts) > MAX_TRIALS:
        raise InputError(f'{len(starts)} starts; at most {MAX_TRIALS} are run in one call')
    angles = [float(a) for a in gripper_angles]
    outline = np.asarray(outline, dtype=np.float64)
    finals = np.empty(len(starts))
    for i, psi in enumerate(starts):
        sim.place_part(outline, centred_pose(outline, float(psi)), bulges)
        run = sim.execute_plan(angles)
        finals[i] = (run.final_pose.psi - angles[-1]) % TWO_PI
    return finals


def final_errors(finals, predicted: Sequence[float], period: float) -> np.ndarray:
    """|final - nearest predicted orientation| (rad), each modulo ``period``."""
    finals = np.asarray(finals, dtype=np.float64)[:, None]
    predicted = np.asarray(predicted, dtype=np.float64)[None, :]
    return np.abs(wrap_signed(finals - predicted, period)).min(axis=1)
