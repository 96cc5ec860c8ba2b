"""The slowest parts the gripper accepts still come to rest in time, where Gamma says.

A part turns at (jaw force x slope of its diameter function) x drag_time / I: the torque grows
with the part's size, its moment of inertia with the fourth power, and a nearly round part has
a small slope everywhere.  Nearly round 10-gons of 50-60 mm and of the largest size the limits
accept, squeezed by the cell's gripper (config/gripper.yaml, the modified grasp) from random
starts at least ``angular_accuracy`` from every unstable equilibrium, must come to rest within
``max_squeeze_time`` (each of the three squeezes) at Gamma(phi0), reading d(Gamma(phi0)).
Parts whose predicted minimum no contact resolves (``trials.MIN_BARRIER``) are drawn again.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.sim import GripperConfig, GripperSim
from sim_trials import (draw_resolvable, nearly_round_part, random_start,
                                       squeeze_error)

CELL = GripperConfig.from_params_file(
    pathlib.Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml')
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
LARGEST = CELL.max_part_size * (1 - 1e-9)


@pytest.mark.slow
@pytest.mark.parametrize('sizes, parts, seed', [((0.05, 0.06), 12, 55),
                                               ((LARGEST, LARGEST), 6, 80)])
def test_nearly_round_large_parts_come_to_rest_in_time_at_the_predicted_orientation(
        sizes, parts, seed):
    rng = np.random.default_rng(seed)
    sim = GripperSim(CELL)
    longest = 0.0
    for _ in range(parts):
        outline, squeeze, phi0, _ = draw_resolvable(
            lambda: nearly_round_part(rng, float(rng.uniform(*sizes))),
            lambda s: random_start(rng, s, CELL.angular_accuracy))
        beta = float(rng.uniform(0.0, 2.0 * math.pi))
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(outline, (offset[0], offset[1], beta + phi0))
        ends = [sim.time]
        result = sim.start_squeeze(beta).run(on_rest=lambda rest: ends.append(rest.time))
        sim.release()
        angle_error, width_error = squeeze_error(squeeze, phi0, result.relative_orientation,
                                                 result.width)
        assert result.settled, f'did not come to rest: {result}'
        assert angle_error <= ANGLE_TOL, math.degrees(angle_error)
        assert width_error <= WIDTH_RTOL, width_error
        longest = max(longest, max(b - a for a, b in zip(ends, ends[1:])))
    print(f'\n{parts} nearly round 10-gons of {sizes[0] * 1e3:.0f}-{sizes[1] * 1e3:.0f} mm: '
          f'longest squeeze (with the release before it) {longest:.2f} s simulated '
          f'(max_squeeze_time {CELL.max_squeeze_time:g} s)')
