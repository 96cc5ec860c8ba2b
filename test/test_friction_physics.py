"""Plans under friction against the simulated gripper's Coulomb contacts (Rao 1993, Sec. 3.5),
a seeded subset of ``bench/friction.py``: guaranteed plans reach their predicted orientation,
frictionless plans executed with friction do not always, and polygons wedge where their contact
chord lies in the friction cones, also where the rule of Sec. 3.5.1 misses it."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.friction import (GUARANTEED, deterministic_function,
                                              friction_orientations, in_friction_orientation)
from orienter_nodes.planning.part_plan import plan_part_with_friction
from orienter_nodes.planning.step_ramp import squeeze_function
from orienter_nodes.planning.wedging import periodic_orientations, wedging_orientations
from orienter_nodes.sim import GripperConfig
from orienter_nodes.sim.trials import plan_finals
from support import bench_module

CONFIG = GripperConfig.from_params_file(Path(__file__).resolve().parents[1] / 'config'
                                        / 'gripper.yaml')
SEPTAGON = np.array([
    [-0.011837062764556198, 0.011329200271280052], [-0.0035864255520907436, -0.006038601643145907],
    [0.00182360814646792, -0.011478330581343836], [0.005903043535601881, -0.011473047457134225],
    [0.01152524159260076, -0.0041899937329402245], [0.00782685398205803, 0.00763544775911297],
    [-0.011655258940081662, 0.014215325384171173]])
"""A random part whose edge 5-6 is flush at phi = 198.6 deg without being stable: past it the
chord from vertex 5 to vertex 2 is 1.5 deg from the jaw normal."""


@pytest.fixture(scope='module')
def bench():
    return bench_module('friction')


@pytest.mark.slow
@pytest.mark.parametrize('mu', [0.1, 0.3])
def test_guaranteed_plans_reach_the_predicted_orientation_and_frictionless_ones_do_not(
        bench, mu):
    got = bench.plan_trials(CONFIG, mu, parts=4, trials=24,
                            rng=np.random.default_rng([14, round(mu * 1000)]))
    assert got['guaranteed'].all(), got['guaranteed']
    assert got['frictionless'].mean() <= 0.9, got['frictionless']


@pytest.mark.slow
def test_the_septagon_wedges_past_an_unstable_flush_edge_as_the_chord_model_says():
    mu = 0.05
    fn = squeeze_function(GPPart.from_bulges(SEPTAGON))[0]
    zones = wedging_orientations(convex_hull(SEPTAGON), math.atan(mu))
    x, beta = math.radians(174.98), math.radians(228.97)
    assert not in_friction_orientation(fn, mu, x)
    final = plan_finals(bench_module('friction').simulator(CONFIG, mu), SEPTAGON, [beta],
                        [beta + x])[0]
    chord = float(deterministic_function(fn, mu, zones)(x))
    rao = float(deterministic_function(fn, mu)(x))
    assert abs(final - chord) < math.radians(1.0)
    assert abs(final - rao) > math.radians(30.0)
    assert math.degrees(chord) == pytest.approx(198.6, abs=0.1)


def _flush_orientations(hull) -> np.ndarray:
    """Relative orientations (rad) at which an edge of ``hull`` lies flush with a jaw."""
    edges = np.roll(hull, -1, axis=0) - hull
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    return np.mod(np.concatenate((-gamma, math.pi - gamma)), TWO_PI)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), mu=st.floats(0.01, 0.6), angle=st.floats(0.0, TWO_PI),
       scale=st.floats(0.2, 5.0))
def test_chord_orientations_surround_every_step_end_at_any_pose_and_float32(seed, mu, angle,
                                                                           scale):
    """Where d is largest the chord is normal to the jaws and turns with the part until the
    next flush edge, so every orientation within alpha of a step end and before the nearest
    flush orientation is a chord orientation (the rule of Rao 1993, Sec. 3.5.1 holds there).
    A turned, scaled, moved, float32-rounded copy has the same orientations, turned by
    -angle."""
    rng = np.random.default_rng(seed)
    points = random_convex_polygon(int(rng.integers(3, 9)), rng, 0.02)
    c, s = math.cos(angle), math.sin(angle)
    moved = scale * points @ np.array([[c, -s], [s, c]]).T + (0.3, -0.2)
    moved = moved.astype(np.float32).astype(np.float64)
    alpha = math.atan(mu)
    hull = convex_hull(points)
    fn = squeeze_function(GPPart.from_bulges(points))[0]
    zones = wedging_orientations(hull, alpha)
    flush = _flush_orientations(hull)
    for end in fn.starts:
        gap = np.abs(np.mod(flush - end + math.pi, TWO_PI) - math.pi).min()
        reach = min(alpha, gap) * (1.0 - 1e-6)
        probe = end + np.linspace(-reach, reach, 9)
        assert in_friction_orientation(fn, mu, probe, zones).all(), math.degrees(end)
    moved_zones = wedging_orientations(convex_hull(moved), alpha)
    xs = rng.uniform(0.0, TWO_PI, 400)
    inside = in_friction_orientation(fn, mu, xs, zones)
    near_edge = np.min(np.abs(np.mod(xs[:, None] - zones.ravel()[None, :] + math.pi, TWO_PI)
                              - math.pi), axis=1) < 1e-5
    assert np.array_equal(inside[~near_edge],
                          in_friction_orientation(fn, mu, xs - angle, moved_zones)[~near_edge])


def test_a_rectangle_wedges_only_where_sec_3_5_1_says():
    rectangle = np.array([[0.0, 0.0], [0.02, 0.0], [0.02, 0.01], [0.0, 0.01]])
    fn = squeeze_function(GPPart.from_bulges(rectangle))[0]
    for mu in (0.1, 0.24, 0.6):
        assert np.allclose(wedging_orientations(rectangle, math.atan(mu)),
                           friction_orientations(fn, mu), atol=1e-12)


def test_symmetric_zones_stay_and_a_sensed_square_keeps_its_period_under_friction():
    """The chord zones of an exactly symmetric hull are already periodic; a square whose
    corners a sensor moved by a few micrometres is planned, as without friction, with the
    square's period (90 deg): its zones are rounded to the symmetry the planner found, and
    nearly every such square gets a guaranteed plan at mu = 0.1 and the cell's tolerance."""
    hexagon = np.array([(math.cos(t), math.sin(t)) for t in np.arange(6) * math.pi / 3])
    zones = wedging_orientations(hexagon, math.atan(0.2))
    assert np.allclose(periodic_orientations(zones, math.pi / 3), zones, atol=1e-12)
    rng = np.random.default_rng(11)
    square = 0.02 * np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    cases = []
    for _ in range(8):
        sensed = square + rng.normal(scale=2e-5, size=square.shape)
        answer, _ = plan_part_with_friction(sensed[:, 0], sensed[:, 1], friction=0.1,
                                            angle_tolerance=0.03, symmetry_tol=0.01,
                                            length_tol=2e-4)
        assert answer.plan.period == pytest.approx(math.pi / 2)
        cases.append(answer.case)
    assert cases.count(GUARANTEED) >= 6, cases
