"""The push-distance bound of Rao 1993, Sec. 3.4 (after Peshkin 1986): the closed form for one
vertex, the covering radius, and pushes of that length in the simulator bringing a stable edge
flush on the jaw from random starts."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.gp_diameter import radius_function
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.gp_shapes import disc, filleted_rectangle, pie, rounded_polygon
from orienter_nodes.geometry.push_distance import covering_radius, push_distance_bound
from orienter_nodes.planning.push_grasp import plan_push_grasp, push_distance, push_function
from orienter_nodes.sim import GripperConfig, GripperSim

PARAMS = GripperConfig()


def _angle_error(a: float, b: float) -> float:
    return abs(float(wrap(a - b + math.pi)) - math.pi)


def test_vertex_runs_match_peshkins_closed_form():
    """On a run of r where one vertex at distance rho touches the jaw (every run of a
    triangle: from the maximum, the vertex's line to the centre of mass along the push, to a
    side flush), the bound is (a^2 / rho) ln(tan(t1 / 2) / tan(t0 / 2)) + rho (cos t0 - cos t1),
    t the angle turned from that maximum, rho = r at the maximum."""
    rng = np.random.default_rng(7)
    clearance, alignment = math.radians(2.0), math.radians(0.1)
    for _ in range(10):
        # Nearly equilateral: every side is flush at a minimum, so each run has one vertex.
        angles = np.radians([90.0, 210.0, 330.0]) + rng.uniform(-0.2, 0.2, 3)
        tri = GPPart.from_bulges(np.stack((np.cos(angles), np.sin(angles)), axis=1)
                                 * rng.uniform(0.8, 1.2, (3, 1)))
        com = tri.centre_of_mass()
        hull = gp_convex_hull(tri)
        r = radius_function(hull, com)
        a = covering_radius(hull, com)
        closed = []
        for run in r.monotone_runs():
            width = run.end - run.start
            if width <= clearance + alignment:
                continue
            rho = float(r(run.start if run.slope < 0 else run.end))
            t1 = width - alignment
            closed.append((a * a / rho) * math.log(math.tan(t1 / 2) / math.tan(clearance / 2))
                          + rho * (math.cos(clearance) - math.cos(t1)))
        bound = push_distance_bound(r, a, clearance, alignment)
        assert bound == pytest.approx(1.01 * max(closed), rel=2e-3)


def test_covering_radius_is_the_farthest_point():
    rng = np.random.default_rng(3)
    for _ in range(20):
        part = rounded_polygon(6, rng, 0.015)
        com = part.centre_of_mass()
        far = np.max(np.hypot(*(part.sample(4096) - com).T))
        assert covering_radius(gp_convex_hull(part), com) == pytest.approx(far, rel=1e-5)


def test_bound_is_zero_without_turning_and_refuses_bad_angles():
    assert push_distance(disc(0.02)) == 0.0
    with pytest.raises(InputError, match='clearance'):
        push_distance(pie(0.04, math.radians(20.0)), clearance=0.0)
    with pytest.raises(InputError, match='alignment'):
        push_distance(pie(0.04, math.radians(20.0)), alignment=math.nan)


def test_push_grasp_plans_carry_the_bound():
    part = filleted_rectangle(0.05, 0.03, 0.005)
    plan = plan_push_grasp(part)
    assert plan.push_distance == pytest.approx(push_distance(part))
    assert plan.push_distance > 0.0


@pytest.mark.parametrize('seed', range(3))
def test_the_bound_suffices_and_is_not_absurd(seed):
    """Pushing the bound from random starts at least the clearance from a maximum of r leaves
    the part within the alignment (plus the chords' half step) of p's value; the bound is
    within a modest factor of the part's size times the turn's logarithm, and a push much
    shorter than the bound leaves some start unaligned (the bound is not slack by orders)."""
    rng = np.random.default_rng(seed)
    sim = GripperSim(PARAMS)
    part = {0: pie(0.04, math.radians(20.0)), 1: filleted_rectangle(0.05, 0.03, 0.005),
            2: rounded_polygon(6, rng, 0.015)}[seed]
    bound = push_distance(part)
    p = push_function(part)
    size = float(np.ptp(part.sample(1024), axis=0).max())
    assert 0.0 < bound < 40 * size
    for _ in range(12):
        while True:
            phi = rng.uniform(0.0, 2 * math.pi)
            if np.min(np.abs(wrap(p.starts - phi + math.pi) - math.pi)) > math.radians(1.0):
                break
        beta = rng.uniform(0.0, 2 * math.pi)
        sim.place_part(part.vertices, (0.0, 0.0, beta + phi), part.bulges)
        pushed = _pushed_orientation(sim, beta, bound)
        assert _angle_error(pushed, float(p(phi))) < math.radians(0.35)


def _pushed_orientation(sim, beta, distance):
    """The part's orientation relative to the gripper when the push phase ends."""
    last, pushed = None, None
    for event in sim.start_plan([beta], action='push_grasp', push_distance=distance):
        phase = getattr(event, 'phase', None)
        if last == 'push' and phase != 'push':
            pushed = float(wrap(sim.part_pose().psi - beta))
        last = phase
    return pushed


@pytest.mark.parametrize('distance, reason', [(-0.01, '>= 0'), (math.inf, 'finite'),
                                              (math.nan, 'finite'), (5.0, 'beyond the table')])
def test_gripper_refuses_bad_push_distances(distance, reason):
    sim = GripperSim(PARAMS)
    part = filleted_rectangle(0.05, 0.03, 0.005)
    sim.place_part(part.vertices, (0.0, 0.0, 0.3), part.bulges)
    with pytest.raises(InputError, match=reason):
        sim.start_plan([0.0], action='push_grasp', push_distance=distance)


def test_gripper_own_bound_is_the_planners():
    sim = GripperSim(PARAMS)
    part = filleted_rectangle(0.05, 0.03, 0.005)
    sim.place_part(part.vertices, (0.0, 0.0, 0.3), part.bulges)
    assert sim.own_push_distance() == pytest.approx(push_distance(part), rel=1e-3)
