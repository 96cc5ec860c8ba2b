"""Recognition plans do not depend on where the catalogue's outlines sit.

A catalogue sent to ``/plan_recognition`` (or in a ``/recognize_part`` goal) at any rigid pose,
its coordinates rounded to float32 as ``geometry_msgs/Point32`` carries them, gets the plan it
gets at the origin: the same tree depth, stable orientations, pseudo-twin pairs and
indistinguishable groups (Rao 1993, Sec. 2.2; Thm 4 for the true twins).  The request goes
through the services' own conversion (``conversions.recognition_arguments``, with the
parameters' defaults), which plans within the planner's ``length_tolerance`` raised to cover
the rounding (docs/conventions.md, 'Tolerances'); without it, symmetric parts sent at an angle
gain spurious stable orientations.
"""

import math

from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np

from orienter_nodes.geometry.shapes import default_part_set, rectangle, regular_polygon
from orienter_nodes.nodes import recognition_params
from orienter_nodes.nodes.conversions import part_msg, recognition_arguments
from orienter_nodes.planning.recognition import plan_recognition
from support import triangle_and_hexagon

SENSOR_TOLERANCE = 1e-4            # m
DEFAULTS = {p.name: p.default for p in recognition_params.PARAMS}
TRIANGLE, HEXAGON = (0.03 * o for o in triangle_and_hexagon(0.4))   # true twins (Thm 4)
PARTS = {**default_part_set(0.04), 'octagon': regular_polygon(8, 0.015),
         'dodecagon': regular_polygon(12, 0.02), 'bar': rectangle(0.05, 0.01),
         'twin_triangle': TRIANGLE, 'twin_hexagon': HEXAGON}
CATALOGUES = (
    ('square', 'rectangle_2to1', 'regular_hexagon'),
    ('regular_triangle', 'regular_pentagon', 'octagon', 'dodecagon'),
    ('l_shape', 'triangle_345', 'isosceles_trapezoid', 'bar'),
    ('twin_triangle', 'twin_hexagon', 'square'),
    ('random_12gon', 'regular_hexagon', 'octagon'),
)


def rigid(outline, angle: float, offset) -> np.ndarray:
    """``outline`` turned by ``angle`` about the origin, moved by ``offset``, rounded to float32
    as a ``geometry_msgs/Point32`` carries it."""
    c, s = math.cos(angle), math.sin(angle)
    moved = np.asarray(outline, dtype=float) @ np.array([[c, s], [-s, c]]) + np.asarray(offset)
    return moved.astype(np.float32).astype(np.float64)


def summary(outlines: dict, **overrides):
    """What a plan of ``outlines`` (sent as part messages) is made of, for comparison;
    ``overrides`` replace arguments of ``plan_recognition``."""
    msgs = [part_msg(name, outline) for name, outline in outlines.items()]
    plan = plan_recognition(**{**recognition_arguments(msgs, SENSOR_TOLERANCE, '', DEFAULTS),
                               **overrides})
    groups = sorted((tuple(sorted(g.parts)), g.exact) for g in plan.groups)
    return plan.depth, plan.n_stable, len(plan.pseudo_twins), groups


def at_origin(catalogue, **overrides):
    return summary({n: rigid(PARTS[n], 0.0, (0.0, 0.0)) for n in catalogue}, **overrides)


ORIGIN = {c: at_origin(c) for c in CATALOGUES}


@settings(max_examples=1000)
@given(catalogue=st.sampled_from(CATALOGUES), angles=st.lists(
    st.floats(0, 2 * math.pi), min_size=4, max_size=4), offsets=st.lists(st.tuples(
        st.floats(-0.5, 0.5), st.floats(-0.5, 0.5)), min_size=4, max_size=4))
def test_a_catalogue_at_any_pose_gets_the_plan_it_gets_at_the_origin(catalogue, angles,
                                                                     offsets):
    moved = {n: rigid(PARTS[n], a, o) for n, a, o in zip(catalogue, angles, offsets)}
    assert summary(moved) == ORIGIN[catalogue]


def test_the_true_twins_stay_twins_and_symmetric_parts_gain_none():
    depth, n_stable, pseudo, groups = ORIGIN[CATALOGUES[3]]
    assert groups == [(('twin_hexagon', 'twin_triangle'), True)]
    assert ORIGIN[CATALOGUES[1]][3] == [] and ORIGIN[CATALOGUES[1]][2] == 0


def test_without_the_length_tolerance_parts_at_an_angle_gain_stable_orientations():
    """The property above can fail: planned as if the float32 outlines were exact (no length
    tolerance), the symmetric catalogue at random poses gets other plans than at the origin."""
    catalogue = CATALOGUES[1]
    rng = np.random.default_rng(5)
    exact = at_origin(catalogue, length_tol=0.0)
    changed = 0
    for _ in range(10):
        moved = {n: rigid(PARTS[n], float(rng.uniform(0, 2 * math.pi)), rng.uniform(-0.5, 0.5, 2))
                 for n in catalogue}
        changed += summary(moved, length_tol=0.0) != exact
        assert summary(moved) == ORIGIN[catalogue]
    assert changed >= 5
