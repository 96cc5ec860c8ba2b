"""Plans from ``plan_orientation`` executed on the simulated gripper.

Goldberg's plans (Rao 1993, Sec. 3.1.1, Eq. 3.1) promise one final orientation modulo the period
T from every initial orientation.  The simulation, in which physics decides every squeeze, must
deliver that from 100 random initial orientations per part (within 1 degree), at the orientation
the plan predicts, and read the predicted final width d at the last squeeze.

``triangle_345`` runs with the cell's gripper (config/gripper.yaml), that is with Rao's modified
grasp (Rao 1993, App. A.1): with a leg flush, its right-angle vertex projects exactly onto the
end of the other leg (unilaterally unstable, Rao 1993, Sec. 1.4.4), the squeeze torque is exactly
zero there, and a single simulated squeeze that reaches that orientation stays in it, while Gamma
(which counts a zero slope as neither sign) sends it on to the next minimum
(test_sim_modified_grasp.py).
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.shapes import default_part_set
from orienter_nodes.planning.orient import plan_orientation
from orienter_nodes.sim import GripperConfig, GripperSim

STARTS = 100
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
PARTS = ('random_12gon', 'l_shape', 'rectangle_2to1', 'isosceles_trapezoid', 'triangle_345')
CELL_ONLY = {'triangle_345'}            # needs the cell's modified grasp (see above)
CELL = GripperConfig.from_params_file(
    pathlib.Path(__file__).resolve().parents[1] / 'config' / 'gripper.yaml')


@pytest.mark.slow
@pytest.mark.parametrize('name', PARTS)
def test_plan_orients_the_part_from_any_start(name):
    outline = default_part_set()[name]
    plan = plan_orientation(outline)
    rng = np.random.default_rng(sum(map(ord, name)))
    sim = GripperSim(CELL if name in CELL_ONLY else GripperConfig())
    finals = []
    last_widths = []
    for _ in range(STARTS):
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(outline, (offset[0], offset[1], rng.uniform(0.0, 2.0 * math.pi)))
        execution = sim.execute_plan(plan.gripper_angles)
        assert len(execution.widths) == plan.length
        assert all(s.settled for s in execution.squeezes)
        finals.append(execution.final_pose.psi - plan.gripper_angles[-1])
        last_widths.append(execution.widths[-1])
    finals = np.asarray(finals)
    # One orientation modulo T: every final within ANGLE_TOL of the first, modulo T ...
    spread = np.abs(wrap_signed(finals - finals[0], plan.period))
    # ... and that orientation is the one the plan predicts.
    predicted = np.asarray(plan.final_orientations)
    miss = np.abs(wrap_signed(finals[:, None] - predicted[None, :])).min(axis=1)
    width_error = np.abs(np.asarray(last_widths) - plan.final_width) / plan.final_width
    print(f'\n{name}: plan {np.degrees(plan.gripper_angles).round(2)} deg, period '
          f'{math.degrees(plan.period):.1f} deg; spread {math.degrees(spread.max()):.3f} deg, '
          f'miss {math.degrees(miss.max()):.3f} deg, width error {width_error.max():.2e}')
    assert spread.max() <= ANGLE_TOL
    assert miss.max() <= ANGLE_TOL
    assert width_error.max() <= WIDTH_RTOL
