"""Rao 1993, Sec. 3.5 reproduced: Theorem 19's two cases on constructed parts, Fig. 3.26's
friction angle and Fig. 3.22 (the digest's E17) as far as the printed parts allow, checked in
the planner and in the simulated gripper.

Fig. 3.22 prints three parts without dimensions, so its Part 1 cannot be rebuilt; the test
takes a 2:1 rectangle for it and builds Parts 2 and 3 by Lemma 23 (the construction behind
Theorem 17) from its Gamma_f at mu = 0.1 and 0.5.  A random heptagon, whose steps do not close
the printed fan, checks the general construction in the simulator too.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap_signed
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.friction import (deterministic_function, DETERMINISTIC_ONLY,
                                              friction_angle, GUARANTEED, plan_with_friction,
                                              theorem_19_bounds)
from orienter_nodes.planning.lemma_23 import lemma_23_part
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.sim import GripperConfig, GripperSim
from orienter_nodes.sim.trials import final_errors, plan_finals

CONFIG = GripperConfig.from_params_file(Path(__file__).resolve().parents[1] / 'config'
                                        / 'gripper.yaml')
RECTANGLE = np.array([[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]])
LONG_RECTANGLE = np.array([[0.0, 0.0], [0.03, 0.0], [0.03, 0.01], [0.0, 0.01]])
"""c1 = 18.4 deg, c2 = 71.6 deg (a triangle such as the 3-4-5 one has a step of half a turn,
c2 = 90 deg, which no friction angle exceeds)."""
HALF_DEGREE = math.radians(0.5)

pytestmark = pytest.mark.slow       # the simulated gripper runs in most of them


def _sim(mu):
    return GripperSim(GripperConfig(**{**CONFIG.__dict__, 'contact_friction': mu}))


def _clear_starts(fn, n: int, seed: int) -> np.ndarray:
    """``n`` random relative orientations more than 2 deg from every boundary of ``fn``, where
    the simulator's outcome does not hang on a fraction of a degree."""
    rng, starts = np.random.default_rng(seed), []
    while len(starts) < n:
        x = rng.uniform(0.0, TWO_PI)
        if np.abs(wrap_signed(fn.starts - x)).min() > math.radians(2.0):
            starts.append(x)
    return np.array(starts)


@pytest.mark.parametrize('outline', [RECTANGLE, LONG_RECTANGLE], ids=['2to1', '3to1'])
def test_theorem_19_just_below_c1_a_plan_is_guaranteed_and_the_gripper_confirms_it(outline):
    fn, d = squeeze_function(GPPart.from_bulges(outline))
    bounds = theorem_19_bounds(fn)
    mu = math.tan(bounds.c1 - HALF_DEGREE)
    result = plan_with_friction(fn, mu, diameter=d)
    assert result.case == GUARANTEED
    above = plan_with_friction(fn, math.tan(bounds.c1 + HALF_DEGREE), diameter=d)
    assert above.case == DETERMINISTIC_ONLY and 'between c1 and c2' in above.message
    starts = np.random.default_rng(19).uniform(0.0, TWO_PI, 12)
    finals = plan_finals(_sim(mu), outline, result.plan.gripper_angles, starts)
    errors = final_errors(finals, result.plan.final_orientations, result.plan.period)
    assert np.all(errors < math.radians(1.0)), np.degrees(errors)


@pytest.mark.parametrize('outline', [RECTANGLE, LONG_RECTANGLE], ids=['2to1', '3to1'])
def test_theorem_19_just_above_c2_no_plan_and_the_gripper_wedges_the_part_everywhere(outline):
    fn, d = squeeze_function(GPPart.from_bulges(outline))
    bounds = theorem_19_bounds(fn)
    mu = math.tan(bounds.c2 + HALF_DEGREE)
    with pytest.raises(InputError, match=r'exceeds c2.*c1 = .* c2 = '):
        plan_with_friction(fn, mu, diameter=d)
    assert not deterministic_function(fn, mu).has_steps
    rng = np.random.default_rng(2)
    beta = 0.4
    starts = beta + rng.uniform(0.0, TWO_PI, 10)
    finals = plan_finals(_sim(mu), outline, [beta], starts)
    turned = np.abs(wrap_signed(finals - (starts - beta)))
    assert np.all(turned < math.radians(1.0)), np.degrees(turned)


def test_fig_3_26_mu_024_is_a_13_degree_friction_angle_below_c1_of_the_rectangle():
    assert math.degrees(friction_angle(0.24)) == pytest.approx(13.5, abs=0.05)
    fn, _ = squeeze_function(GPPart.from_bulges(RECTANGLE))
    assert friction_angle(0.24) < theorem_19_bounds(fn).c1


@pytest.mark.parametrize('mu', [0.1, 0.5])
def test_fig_3_22_a_gp_part_at_mu_0_turns_as_the_rectangle_at_mu(mu):
    """Part 2 (mu = 0.1) and Part 3 (mu = 0.5): the Lemma 23 part's frictionless Gamma is the
    rectangle's Gamma_f, and in the simulator the frictionless GP-part ends where the rectangle
    with friction does, from starts more than 2 deg from every boundary."""
    fn = squeeze_function(GPPart.from_bulges(RECTANGLE))[0]
    frictional = deterministic_function(fn, mu)
    part = lemma_23_part(frictional, radius=0.0112)
    gp_fn = squeeze_function(part)[0]
    assert np.allclose(gp_fn.starts, frictional.starts, atol=1e-7)
    assert np.array_equal(gp_fn.ramp, frictional.ramp)
    beta = 0.3
    starts = beta + _clear_starts(frictional, 6, seed=22)
    rectangle = plan_finals(_sim(mu), RECTANGLE, [beta], starts)
    curved = plan_finals(_sim(0.0), part.vertices, [beta], starts, part.bulges)
    expected = np.mod(frictional.lifted(starts - beta), TWO_PI)
    assert np.all(np.abs(wrap_signed(rectangle - expected)) < math.radians(1.0))
    assert np.all(np.abs(wrap_signed(curved - expected)) < math.radians(1.0))


def test_fig_3_22_at_infinite_friction_every_part_behaves_like_a_disc():
    for outline in (RECTANGLE, LONG_RECTANGLE):
        fn = squeeze_function(GPPart.from_bulges(outline))[0]
        assert not deterministic_function(fn, 1e3).has_steps


def test_theorem_17_the_part_built_for_a_random_polygon_turns_in_the_gripper_as_gamma_f():
    """A random polygon whose steps do not close the text's fan (the ratios cos(a - u) /
    cos(v - a) multiply to other than 1): the GP-part Lemma 23 builds from its Gamma_f at
    alpha = c_1 / 2, squeezed by frictionless jaws in the simulator, ends where Gamma_f says,
    from starts more than 2 deg from every boundary."""
    polygon = random_convex_polygon(7, np.random.default_rng(17), radius=0.015)
    fn = squeeze_function(GPPart.from_bulges(polygon))[0]
    frictional = deterministic_function(fn, math.tan(0.5 * theorem_19_bounds(fn).c1))
    f = frictional
    half = ~f.ramp & (f.starts < f.starts[0] + math.pi - 1e-9)
    fan = np.prod(np.cos(f.values[half] - f.starts[half]) / np.cos(f.ends[half] - f.values[half]))
    assert abs(fan - 1.0) > 0.05                # the printed construction would not close
    part = lemma_23_part(frictional, radius=0.012)
    assert len(part.vertices) > len(frictional.starts)     # arcs onto flush edges: not the fan
    beta = 0.3
    starts = beta + _clear_starts(frictional, 8, seed=23)
    curved = plan_finals(_sim(0.0), part.vertices, [beta], starts, part.bulges)
    expected = np.mod(frictional.lifted(starts - beta), TWO_PI)
    assert np.all(np.abs(wrap_signed(curved - expected)) < math.radians(1.0)), \
        np.degrees(wrap_signed(curved - expected))
