"""Is the part in the catalogue?  The width residuals of ``planning.recognition.residual``.

A recognition tree (Rao 1993, Sec. 2.2.4) ends at a leaf for any readings that fall in its ranges;
the residual check compares the readings with what the identified part reads at the grasps made.
Catalogue parts, held at any pose and rounded to float32, always fit; readings farther than the
tolerance from every width the part has never do; the gripper's angular accuracy widens what a
grasp near a step boundary may read.
"""

import functools
import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.shapes import default_part_set
from orienter_nodes.geometry.tolerances import (
    covering_length_tol, DEFAULT_LENGTH_TOL, FLOAT32_RTOL)
from orienter_nodes.planning.recognition import (
    AnalyticGripper, catalogue_fit, check_in_catalogue, Identification, NotInCatalogue,
    plan_recognition, run_plan, SensorFunction)
from orienter_nodes.planning.recognition.residual import (
    best_fit, reachable_classes, residual_tolerance)
from orienter_nodes.planning.squeeze import SqueezeFunction

SQUARE = [(0.0, 0.0), (0.02, 0.0), (0.02, 0.02), (0.0, 0.02)]
RECT = [(0.0, 0.0), (0.04, 0.0), (0.04, 0.02), (0.0, 0.02)]
L_SHAPE = [(0.0, 0.0), (0.04, 0.0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0.0, 0.03)]
TOLERANCE = 1e-4                   # m, the plans' sensor tolerance eps
PARTS = default_part_set(0.04)
CATALOGUES = (('square', 'rectangle_2to1'), ('l_shape', 'triangle_345', 'isosceles_trapezoid'),
              ('regular_triangle', 'regular_pentagon', 'regular_hexagon', 'square'),
              tuple(sorted(PARTS)))


@functools.lru_cache(maxsize=None)
def catalogue_plan(names):
    return plan_recognition([(n, PARTS[n]) for n in names], tolerance=TOLERANCE,
                            length_tol=DEFAULT_LENGTH_TOL)


def held(outline, angle, offset, float32=True):
    """The squeeze function of ``outline`` turned by ``angle`` and moved by ``offset``, as the
    gripper holds it (coordinates rounded to float32 when asked), known to the length tolerance
    that covers the rounding: the same part, whose orientations where an edge is flush and the
    opposite vertex over its end (Rao 1993, Sec. 1.4.4) stay unstable."""
    c, s = math.cos(angle), math.sin(angle)
    moved = np.asarray(outline, dtype=float) @ np.array([[c, s], [-s, c]]) + np.asarray(offset)
    if float32:
        moved = moved.astype(np.float32).astype(np.float64)
    length_tol = covering_length_tol(DEFAULT_LENGTH_TOL, float(np.abs(moved).max()),
                                     FLOAT32_RTOL)
    return SqueezeFunction(convex_hull(moved), length_tol=length_tol)


def test_the_l_shape_among_square_and_rect_is_not_in_the_catalogue():
    plan = plan_recognition({'square': SQUARE, 'rect': RECT}, tolerance=TOLERANCE)
    ident = run_plan(plan.tree, AnalyticGripper(held(L_SHAPE, 0.0, (0, 0), False), psi=0.0))
    assert ident.part == 'rect'                          # what the tree alone concludes
    with pytest.raises(NotInCatalogue) as refusal:
        check_in_catalogue(plan, ident, gripper_angles=[0.0] * ident.grasps)
    fit = refusal.value.fit
    lying = np.ptp(np.asarray(L_SHAPE)[:, 1])             # 30 mm across the jaws at psi = 0
    rect_widths = (np.ptp(np.asarray(RECT)[:, 0]), np.ptp(np.asarray(RECT)[:, 1]))
    assert fit.worst.grasp == 0 and fit.worst.measured == pytest.approx(lying)
    assert fit.worst.value == pytest.approx(min(abs(lying - w) for w in rect_widths))
    message = str(refusal.value)
    assert 'not in the catalogue' in message and "'rect'" in message
    assert f'{fit.worst.value * 1e3:.4f} mm at grasp 0 (gripper at 0.00 deg)' in message


@settings(max_examples=1000)
@given(catalogue=st.sampled_from(CATALOGUES), pick=st.integers(0, 100),
       psi=st.floats(0, 2 * math.pi), beta=st.floats(0, 2 * math.pi),
       angle=st.floats(0, 2 * math.pi), offset=st.tuples(st.floats(-0.1, 0.1),
                                                         st.floats(-0.1, 0.1)))
def test_a_catalogue_part_at_any_pose_fits_its_prediction(catalogue, pick, psi, beta, angle,
                                                         offset):
    plan = catalogue_plan(catalogue)
    name = catalogue[pick % len(catalogue)]
    ident = run_plan(plan.tree, AnalyticGripper(held(PARTS[name], angle, offset), psi, beta))
    assert name in ident.parts
    fit = check_in_catalogue(plan, ident)
    assert fit.fits and fit.worst.value < 1e-6, fit.describe()


@settings(max_examples=1000)
@given(catalogue=st.sampled_from(CATALOGUES), pick=st.integers(0, 100),
       psi=st.floats(0, 2 * math.pi), grasp=st.integers(0, 100),
       error=st.floats(0.0, 0.01), sign=st.sampled_from((-1.0, 1.0)))
def test_readings_off_every_width_of_the_part_are_not_in_the_catalogue(catalogue, pick, psi,
                                                                       grasp, error, sign):
    plan = catalogue_plan(catalogue)
    name = catalogue[pick % len(catalogue)]
    ident = run_plan(plan.tree, AnalyticGripper(held(PARTS[name], 0.0, (0, 0), False), psi))
    k = grasp % ident.grasps
    widths = list(ident.widths)
    widths[k] += sign * error
    wrong = Identification(ident.candidates, tuple(widths), ident.rotations, ident.leaf)
    tolerance = residual_tolerance(plan.tolerance)
    fit = catalogue_fit(plan, wrong)
    if error <= tolerance:                  # the true sequence still fits
        assert fit.fits
    off_every = min(abs(widths[k] - w) for p in ident.parts
                    for w in plan.graph.sensors[plan.names.index(p)].class_width)
    if off_every > tolerance:
        with pytest.raises(NotInCatalogue):
            check_in_catalogue(plan, wrong)
        assert fit.worst.value >= off_every


# --------------------------------------------------------------------------- the pieces
TWO_STEPS = SensorFunction.from_steps([0.0, math.pi / 2], [math.pi / 4, 3 * math.pi / 4],
                                      [1.0, 2.0])
"""Two classes: pi/4 (width 1) from [0, pi/2), 3 pi/4 (width 2) from [pi/2, pi)."""


def test_a_grasp_within_the_angular_accuracy_of_a_step_boundary_may_read_either_width():
    near = math.pi / 4 - 0.01               # class 0 is then 0.01 rad past the boundary at 0
    assert list(reachable_classes(TWO_STEPS, 0, near)) == [0]
    assert list(reachable_classes(TWO_STEPS, 0, near, slack=0.02)) == [0, 1]
    readings, rotations = [1.0, 2.0], [0.0, near]
    assert best_fit(TWO_STEPS, readings, rotations).value == pytest.approx(1.0)
    assert best_fit(TWO_STEPS, readings, rotations, slack=0.02).value == 0.0


@settings(max_examples=1000)
@given(name=st.sampled_from(sorted(PARTS)), cls=st.integers(0, 100),
       delta=st.floats(-2 * math.pi, 2 * math.pi), slack=st.floats(0.0, 0.2),
       within=st.floats(-1.0, 1.0))
def test_reachable_classes_hold_every_outcome_within_the_slack(name, cls, delta, slack, within):
    sensor = catalogue_plan(tuple(sorted(PARTS))).graph.sensors[sorted(PARTS).index(name)]
    c = cls % sensor.n_classes
    reached = set(reachable_classes(sensor, c, delta, slack).tolist())
    assert set(reachable_classes(sensor, c, delta).tolist()) == {int(sensor.grasp_class(c,
                                                                                        delta))}
    assert int(sensor.grasp_class(c, delta + within * slack)) in reached


def test_the_tolerance_is_half_the_sensor_tolerance_or_the_reading_error():
    assert residual_tolerance(1e-4) == 5e-5
    assert residual_tolerance(1e-4, 2e-5) == 5e-5
    assert residual_tolerance(1e-8, 2e-5) == 2e-5
