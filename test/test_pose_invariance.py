"""Plans, recognition and two-axis poses do not depend on where the outline sits.

A part and any rotated, translated copy of it (parts up to 0.5 m, offsets up to 1 m), with its
coordinates in float64 or rounded to float32 as a ``geometry_msgs/Point32`` outline carries them,
get the same plan length, period and final width (to the length tolerance), through the
service's path ``plan_outline`` with the planner's defaults (docs/conventions.md,
'Tolerances').  Families: random convex parts, regular 3- to 24-gons, rectangles, isosceles
trapezoids, centrally symmetric parts (several parallel edge pairs) and r-fold symmetric
alternating 2r-gons.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL, FLOAT32_RTOL
from orienter_nodes.planning.fast_plan import plan_outline
from orienter_nodes.planning.orient import apply_plan, plan_orientation
from orienter_nodes.planning.recognition import plan_recognition
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.symmetry import squeeze_period
from orienter_nodes.planning.two_axis import grasp_two_axis, two_axis_poses

TWO_PI = 2 * math.pi
SYMMETRY_TOL = 1e-5                     # the planner's default symmetry_tolerance
STARTS = np.linspace(0.0, TWO_PI, 720, endpoint=False)

HEX_NUT = [(0.007368, 0.001432), (0.002444, 0.007097), (-0.004924, 0.005665),
           (-0.007368, -0.001432), (-0.002444, -0.007097), (0.004924, -0.005665)]
"""A hexagon nut 13 mm across flats, centred, its coordinates rounded to 1 um by the CAD."""


def centrally_symmetric(directions, lengths):
    """Convex 2m-gon with edges e_1..e_m (sorted directions in [0, pi)) then -e_1..-e_m: m
    pairs of parallel edges."""
    e = np.asarray(lengths)[:, None] * np.stack([np.cos(directions), np.sin(directions)], 1)
    v = np.cumsum(np.concatenate([e, -e]), axis=0)
    return v - v.mean(axis=0)


def alternating(r, short):
    """Convex 2r-gon with edges 1, short, 1, ... at turns of pi / r: exactly r-fold."""
    d = np.arange(2 * r) * math.pi / r
    e = np.array([1.0, short] * r)[:, None] * np.stack([np.cos(d), np.sin(d)], axis=1)
    v = np.cumsum(e, axis=0)
    return v - v.mean(axis=0)


unit = st.floats(0.2, 1.0)


def parallel_pairs(m):
    """m edge directions in [0, pi) at least 0.05 rad apart (also across pi) and m lengths."""
    directions = st.lists(st.floats(0.0, 3.0), min_size=m, max_size=m, unique=True).map(
        sorted).filter(lambda d: np.diff(d).min() > 0.05 and d[-1] - d[0] < math.pi - 0.05)
    return st.tuples(directions, st.lists(unit, min_size=m, max_size=m))


parts = st.one_of(
    st.builds(lambda n, seed: ('random', shapes.random_convex_polygon(
        n, np.random.default_rng(seed))), st.integers(3, 12), st.integers(0, 2**32 - 1)),
    st.builds(lambda k: (f'regular {k}', shapes.regular_polygon(k)), st.integers(3, 24)),
    st.builds(lambda a: ('rectangle', shapes.rectangle(1.0, a)), st.floats(0.2, 0.95)),
    st.builds(lambda top, h: ('trapezoid', shapes.isosceles_trapezoid(1.0, top, h)),
              st.floats(0.2, 0.9), unit),
    st.integers(2, 6).flatmap(parallel_pairs).map(
        lambda t: ('parallel pairs', centrally_symmetric(np.array(t[0]), t[1]))),
    st.builds(lambda r, short: (f'alternating {r}', alternating(r, short)),
              st.integers(2, 6), st.floats(0.3, 0.9)),
)
poses = st.tuples(st.floats(0.01, 0.5),                  # size (m): longest extent
                  st.floats(0.0, TWO_PI),                # rotation
                  st.floats(0.0, 1.0), st.floats(0.0, TWO_PI),   # offset: distance, direction
                  st.booleans())                         # rounded to float32


def placed(outline, size, theta=0.0, distance=0.0, direction=0.0, float32=False):
    """The outline scaled to ``size``, rotated by theta, moved ``distance`` along
    ``direction``, optionally rounded to float32."""
    v = np.asarray(outline, dtype=np.float64)
    v = v * (size / np.ptp(v, axis=0).max())
    c, s = math.cos(theta), math.sin(theta)
    v = v @ np.array([[c, s], [-s, c]]) + distance * np.array([math.cos(direction),
                                                               math.sin(direction)])
    return v.astype(np.float32).astype(np.float64) if float32 else v


def service_plan(points, float32, **kw):
    """``plan_outline`` as the planner calls it (default parameters)."""
    pts = np.asarray(points, dtype=np.float64)
    return plan_outline(pts[:, 0].tolist(), pts[:, 1].tolist(), symmetry_tol=SYMMETRY_TOL,
                        length_tol=DEFAULT_LENGTH_TOL,
                        coordinate_rtol=FLOAT32_RTOL if float32 else 0.0, **kw)[0]


def with_parts(part):
    name, outline = part
    return name, np.asarray(outline, dtype=np.float64)


@settings(max_examples=1000)
@given(parts.map(with_parts), poses)
def test_plan_does_not_depend_on_the_pose(part, pose):
    name, outline = part
    size = pose[0]
    at_origin = service_plan(placed(outline, size), False)
    moved = service_plan(placed(outline, *pose), pose[-1])
    assert moved.length == at_origin.length, name
    assert moved.period == pytest.approx(at_origin.period, abs=1e-12), name
    assert moved.final_width == pytest.approx(at_origin.final_width, abs=2 * DEFAULT_LENGTH_TOL)
    if name.startswith('regular'):
        k = int(name.split()[1])
        assert moved.length == 1
        assert moved.period == pytest.approx(squeeze_period(k), abs=1e-12)


@settings(max_examples=1000)
@given(parts.map(with_parts), poses)
def test_every_plan_leaves_one_orientation_modulo_its_period(part, pose):
    name, outline = part
    points = placed(outline, *pose)
    plan = service_plan(points, pose[-1])
    squeeze = SqueezeFunction.from_outline(points, symmetry_tol=SYMMETRY_TOL,
                                           length_tol=DEFAULT_LENGTH_TOL)
    final = apply_plan(squeeze, plan.gripper_angles, STARTS) - plan.gripper_angles[-1]
    offset = np.remainder(final - final[0] + plan.period / 2, plan.period) - plan.period / 2
    assert np.abs(offset).max() < 1e-9, name
    assert np.isclose(squeeze.period, plan.period, atol=1e-12)


@settings(max_examples=300)
@given(st.integers(3, 24), poses)
def test_float32_rounding_far_out_is_covered_even_by_a_tiny_length_tolerance(k, pose):
    """The length tolerance is raised to cover the coordinates' rounding, which grows with the
    distance from the origin, not with the part."""
    points = placed(shapes.regular_polygon(k), *pose[:4], float32=True)
    plan, _ = plan_outline(points[:, 0].tolist(), points[:, 1].tolist(), length_tol=1e-12,
                           coordinate_rtol=FLOAT32_RTOL)
    assert plan.length == 1
    assert plan.period == pytest.approx(squeeze_period(k), abs=1e-12)


@pytest.mark.parametrize('float32', [False, True])
def test_cad_rounded_hex_nut_is_one_squeeze(float32):
    """13 mm across flats, coordinates rounded to 1 um: one squeeze, period 60 deg, so any
    gripper-angle error is absorbed."""
    points = np.array(HEX_NUT)
    for theta, distance in ((0.0, 0.0), (1.234, 0.4), (4.0, 0.9)):
        plan = service_plan(placed(points, np.ptp(points, axis=0).max(), theta, distance, 2.0,
                                   float32), float32, angle_tolerance=0.01)
        assert plan.length == 1
        assert plan.period == pytest.approx(math.pi / 3, abs=1e-12)
        assert plan.final_width == pytest.approx(0.013, abs=2e-6)


def test_hex_nut_needs_the_length_tolerance_not_a_symmetry_tolerance():
    """The 1 um CAD rounding turns the nut's corners by up to 3e-5 rad; without a length
    tolerance no angular symmetry tolerance below that reads the symmetry."""
    xs, ys = zip(*HEX_NUT)
    with pytest.raises(InputError, match='largest tolerance that works'):
        plan_outline(list(xs), list(ys), symmetry_tol=1e-5, angle_tolerance=0.01)


def test_near_regular_square_gets_a_plan():
    """Edge lengths equal to 4e-10 m and corners to 1e-9 rad: Algorithm A has no first stage
    unless the steps are read as periodic (it raised TypeError before)."""
    square = np.array([[-0.7325354619877122, 0.1757603917164125],
                       [-0.6278503570255858, -0.1368814522218066],
                       [-0.31520851338259537, -0.032196347143432544],
                       [-0.4198936184609694, 0.28044549649955786]])
    plan = plan_orientation(square)
    assert plan.length == 1 and plan.period == pytest.approx(math.pi / 2)


# --------------------------------------------------------------------------- recognition
def e4_twin():
    """A 12-gon with no symmetry whose d is that of a regular 12-gon of side 1 (Rao 1993, Sec.
    2.1, Thm 4)."""
    directions = np.arange(12) * math.pi / 6
    e = np.stack([np.cos(directions[:6]), np.sin(directions[:6])])
    free = np.array([0.4, -0.3, 0.1])
    delta = np.concatenate([free, np.linalg.solve(e[:, 3:5], -e[:, :3] @ free), [0.0]])
    lengths = np.concatenate([1 + delta / 2, 1 - delta / 2])
    v = np.cumsum(lengths[:, None] * np.stack([np.cos(directions), np.sin(directions)], 1), 0)
    return v - v.mean(axis=0)


CATALOGUE = {**shapes.default_part_set(0.03),
             'twin_a': e4_twin() * 0.003,
             'twin_b': shapes.regular_polygon(12, 0.0015 / math.sin(math.pi / 12)),
             'alternating_3': alternating(3, 0.6) * 0.02}


def recognition_summary(parts):
    plan = plan_recognition(parts, length_tol=DEFAULT_LENGTH_TOL)
    groups = sorted((tuple(sorted(g.parts)), g.exact) for g in plan.groups)
    return plan.depth, groups, plan.n_stable, len(plan.pseudo_twins)


RECOGNITION_AT_ORIGIN = recognition_summary(CATALOGUE)


def test_catalogue_at_the_origin_finds_the_theorem_4_twins():
    depth, groups, _, _ = RECOGNITION_AT_ORIGIN
    assert groups == [(('twin_a', 'twin_b'), True)]
    assert depth >= 2


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1), st.booleans())
def test_recognition_does_not_depend_on_the_poses(seed, float32):
    rng = np.random.default_rng(seed)
    moved = {name: placed(outline, np.ptp(outline, axis=0).max(), rng.uniform(0, TWO_PI),
                          rng.uniform(0, 1.0), rng.uniform(0, TWO_PI), float32)
             for name, outline in CATALOGUE.items()}
    assert recognition_summary(moved) == RECOGNITION_AT_ORIGIN


# --------------------------------------------------------------------------- two-axis poses
def grasp_poses(points, float32, **kw):
    """``two_axis_poses`` as ``plan_registration_mark`` calls it (the planner's default
    ``length_tolerance``, raised for float32 coordinates)."""
    return two_axis_poses(points, 0.3, 1.2, length_tol=DEFAULT_LENGTH_TOL,
                          coordinate_rtol=FLOAT32_RTOL if float32 else 0.0, **kw)


@settings(max_examples=1000)
@given(parts.map(with_parts), poses)
def test_two_axis_pose_count_does_not_depend_on_the_pose(part, pose):
    """One pose per step of Gamma: a part anywhere, in float64 and rounded to float32, leaves a
    two-axis grasp in as many poses as at the origin, and every initial orientation ends in one
    of them (Rao 1993, App. B)."""
    name, outline = part
    size = pose[0]
    at_origin = grasp_poses(placed(outline, size), False)
    for float32 in (False, True):
        moved = placed(outline, *pose[:4], float32)
        grasp = grasp_poses(moved, float32, centre=(0.01, -0.02))
        assert len(grasp.poses) == len(at_origin.poses), (name, float32)
        assert sum(p.fraction for p in grasp.poses) == pytest.approx(1.0)
        finals = grasp_two_axis(moved, STARTS[::8], 0.3, 1.2, centre=(0.01, -0.02),
                                length_tol=DEFAULT_LENGTH_TOL,
                                coordinate_rtol=FLOAT32_RTOL if float32 else 0.0)
        listed = grasp.pose_array()
        for final in finals:
            assert final == pytest.approx(listed[grasp.index_of(final[2])], abs=1e-9), name
