"""Rao's modified grasp in the simulated gripper (Rao 1993, App. A.1, ``modified_grasp_delta``).

The 3-4-5 right triangle with a leg flush has its right-angle vertex exactly over the end of the
other leg: a unilaterally unstable orientation (Rao 1993, Sec. 1.4.4), no equilibrium (Lemma 1),
where d' is 0 on one side, so the frictionless squeeze torque is exactly zero and a single
simulated squeeze can leave the part there.  Gamma sends it on to the hypotenuse-flush minimum.
With the cell's delta (config/gripper.yaml) the extra squeezes at beta - delta and beta move it
on.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_signed
from orienter_nodes.geometry.shapes import default_part_set, rectangle, regular_polygon
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.sim import GripperConfig, GripperSim
from sim_trials import random_start, squeeze_error

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]

TRIANGLE = default_part_set()['triangle_345']
CELL = GripperConfig.from_params_file(REPO_ROOT / 'config' / 'gripper.yaml')
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
STARTS = 200
REQUIRED_RATE = 0.99
SEED = 345
START_MARGIN = math.radians(2.0)    # rad, random starts this far from unstable equilibria


def _error(result, squeeze: SqueezeFunction, phi0: float) -> tuple[float, float]:
    """(|angle error| rad, relative width error) against Gamma(phi0) and d(Gamma(phi0))."""
    return squeeze_error(squeeze, phi0, result.relative_orientation, result.width)


def _squeeze_from(config: GripperConfig, outline, phi0: float, beta: float = 0.7):
    sim = GripperSim(config)
    sim.place_part(outline, (0.001, -0.0005, beta + phi0))
    states = []
    result = sim.squeeze(beta, on_step=states.append)
    return sim, result, states


def _random_starts(config: GripperConfig, starts: int) -> float:
    """Share of triangle squeezes from random starts (>= 2 deg from the unstable equilibria)
    that end within 1 degree of Gamma and read d there within 0.5%."""
    squeeze = SqueezeFunction.from_outline(TRIANGLE)
    rng = np.random.default_rng(SEED)
    sim = GripperSim(config)
    good = 0
    for _ in range(starts):
        phi0 = random_start(rng, squeeze, START_MARGIN)
        beta = float(rng.uniform(0.0, 2.0 * math.pi))
        offset = rng.uniform(-0.003, 0.003, 2)
        sim.place_part(TRIANGLE, (offset[0], offset[1], beta + phi0))
        angle_error, width_error = _error(sim.squeeze(beta), squeeze, phi0)
        sim.release()
        good += angle_error <= ANGLE_TOL and width_error <= WIDTH_RTOL
    return good / starts


def test_the_cell_enables_a_delta_below_every_default_parts_separation():
    """App. A.1 needs 0 < delta < min |stable - unstable| for the parts in use."""
    assert CELL.modified_grasp_delta > 0
    for name, outline in default_part_set().items():
        squeeze = SqueezeFunction.from_outline(outline)
        gaps = wrap_signed(squeeze.unstable_orientations[:, None]
                           - squeeze.stable_orientations[None, :])
        assert CELL.modified_grasp_delta < np.abs(gaps).min() / 10, name


@pytest.mark.parametrize('start_deg, stop_deg', [(100.0, 90.0), (160.0, 180.0)])
def test_triangle_stopped_at_zero_torque_needs_the_modified_grasp(start_deg, stop_deg):
    """A single squeeze from these starts turns the triangle onto a leg (its vertex over the
    other leg's end) and stops there; Gamma says the hypotenuse.  The two stops are reached from
    opposite sides, so the one-sided slope points opposite ways: the squeeze at beta - delta
    moves one on, the final squeeze at beta the other."""
    squeeze = SqueezeFunction.from_outline(TRIANGLE)
    phi0 = math.radians(start_deg)
    single = _squeeze_from(GripperConfig(), TRIANGLE, phi0)[1]
    assert single.settled
    assert abs(float(wrap_signed(single.relative_orientation - math.radians(stop_deg)))) \
        < ANGLE_TOL                                             # stopped on the leg ...
    assert _error(single, squeeze, phi0)[0] > math.radians(30)   # ... not where Gamma says
    _, modified, _ = _squeeze_from(CELL, TRIANGLE, phi0)
    angle_error, width_error = _error(modified, squeeze, phi0)
    assert modified.settled
    assert angle_error <= ANGLE_TOL and width_error <= WIDTH_RTOL


@pytest.mark.slow
def test_triangle_from_random_starts_ends_where_gamma_says():
    without = _random_starts(GripperConfig(), STARTS // 4)
    with_grasp = _random_starts(CELL, STARTS)
    print(f'\ntriangle_345: ends at Gamma without the modified grasp {without:.1%} '
          f'({STARTS // 4} starts), with delta {math.degrees(CELL.modified_grasp_delta):.2f} '
          f'deg {with_grasp:.1%} ({STARTS} starts)')
    assert without < REQUIRED_RATE
    assert with_grasp >= REQUIRED_RATE


@pytest.mark.parametrize('outline, phi0', [(rectangle(0.03, 0.01), 0.5),
                                           (regular_polygon(5, 0.015), 0.2)])
def test_a_regular_part_ends_as_with_a_single_squeeze(outline, phi0):
    sim_a, single, _ = _squeeze_from(GripperConfig(), outline, phi0)
    sim_b, modified, states = _squeeze_from(CELL, outline, phi0)
    assert single.settled and modified.settled
    assert abs(float(wrap_signed(modified.relative_orientation
                                 - single.relative_orientation))) < math.radians(0.1)
    assert modified.width == pytest.approx(single.width, rel=1e-4)
    assert modified.gripper_angle == single.gripper_angle == sim_b.gripper_angle
    # Three closes with two openings between them, all reported under one step index.
    phases = [s.phase for s in states]
    closes = sum(a != b and b == 'close' for a, b in zip(['open'] + phases, phases))
    assert closes == 3 and {s.step_index for s in states} == {0}
    assert modified.steps == len(states) > single.steps
    assert modified.sim_time == pytest.approx(modified.steps * CELL.time_step)


def test_modified_grasp_is_deterministic():
    config = CELL.replace(sensor_noise=1e-5, seed=3)
    runs = []
    for _ in range(2):
        sim = GripperSim(config)
        sim.place_part(TRIANGLE, (0.001, 0.0, 0.3))
        widths = []
        execution = sim.execute_plan([0.3, 1.4], on_step=lambda s: widths.append(s.jaw_width))
        runs.append((execution, widths))
    assert runs[0] == runs[1]


@pytest.mark.parametrize('delta', [-0.01, math.radians(6.0), float('nan')])
def test_bad_deltas_are_refused(delta):
    with pytest.raises(InputError, match='modified_grasp_delta'):
        GripperConfig().replace(modified_grasp_delta=delta)
