"""The dissertation's recognition examples on the recognition core.

Rao 1993: the triangle, house and square of Sec. 2.2 (Figs. 2.7, 2.9, 2.10), the pseudo-twins of
Sec. 2.2.6 (Fig. 2.11), the triangle and hexagon with one diameter function of Sec. 2.1.3
(Figs. 2.2-2.3) and the two minimal polygons of Sec. 2.1.4 (Thm 6, Fig. 2.5).
"""

import math

import numpy as np
import pytest

from orienter_nodes.planning.recognition import (
    AnalyticGripper, SensorFunction, from_rao_angle, identify, plan_from_sensors,
    plan_recognition, run_plan)
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph
from orienter_nodes.planning.recognition.twins import (
    migration_range, second_grasp_breaking_set)
from orienter_nodes.planning.squeeze import SqueezeFunction
from support import fig_2_7_parts, triangle_and_hexagon

DEG = math.pi / 180
D1, D2 = 1.0, 1.5


def arc_matches(arcs, lo_deg, hi_deg, tol=1e-6):
    """True when an IntervalSet is the single arc (lo, hi) degrees, taken mod 180."""
    if arcs.lo.size != 1:
        return False
    lo = (lo_deg * DEG) % math.pi
    return (abs(arcs.lo[0] - lo) < tol
            and abs((arcs.hi[0] - arcs.lo[0]) - (hi_deg - lo_deg) * DEG) < tol)


def ends_in_right_leaf(plan, outlines, initial):
    """Run the plan analytically from ``initial`` orientations of every part; check the leaves."""
    for name, outline in outlines.items():
        g = SqueezeFunction.from_outline(outline)
        for psi in initial(g):
            gripper = AnalyticGripper(g, psi)
            result = run_plan(plan.tree, gripper)
            truth = [c for c in result.candidates if c.part == name]
            assert truth, (name, psi, result.candidates)
            period = truth[0].period
            off = [(gripper.relative - c.orientation) % period for c in truth]
            assert min(min(o, period - o) for o in off) < 1e-7, (name, psi, off)


# ------------------------------------------------------------- Sec. 2.2, Figs. 2.7, 2.9, 2.10
def test_fig_2_7_triangle_house_square_grasp_rotate_90_grasp():
    parts = fig_2_7_parts(D1, D2)
    plan = plan_recognition(parts)
    tree = plan.tree
    assert plan.n_stable == 7                       # v1..v7 of Fig. 2.9
    assert plan.depth == 2 and len(tree.nodes) == 7  # complete binary tree of depth 2
    root = tree.nodes[0]
    assert len(root.branch_child) == 2
    for child in root.branch_child:
        node = tree.nodes[child]
        assert len(node.branch_child) == 2
        # the dissertation's 90 deg lies inside the node's admissible rotation range
        off = abs((node.rotate_by - math.pi / 2 + math.pi / 2) % math.pi - math.pi / 2)
        assert off < node.margin
    assert identify(tree, [D1, D1]).part == 'triangle'
    assert identify(tree, [D2, D2]).part == 'square'
    assert identify(tree, [D1, D2]).part == 'house'
    assert identify(tree, [D2, D1]).part == 'house'
    assert plan.groups == []
    ends_in_right_leaf(plan, parts, lambda g: np.linspace(0, 2 * math.pi, 37))


def test_fig_2_7_optimal_planner_gives_the_same_depth():
    plan = plan_recognition(fig_2_7_parts(D1, D2), planner='optimal')
    assert plan.depth == 2
    assert identify(plan.tree, [D1, D1]).part == 'triangle'
    assert identify(plan.tree, [D2, D1]).part == 'house'


# ------------------------------------------------------------------------ Sec. 2.2.6, Fig. 2.11
A_WIDTH, B_WIDTH = 1.0, 1.3


def fig_2_11_sensors():
    """Our reading of Rao 1993, Sec. 2.2.6, Fig. 2.11: no polygon is given, so step functions.

    The caption prints the fixed points ({0, 90, 130} and {0, 60, 120} deg) and the text the
    migration ranges M(u, w) = [20, 110), M(v, x) = [20, 90), M(u, u) = [-20, 20), which fix
    Gamma_1: [-20, 20) -> 0, [20, 110) -> 90, [110, 160) -> 130; Gamma_2: [-20, 20) -> 0,
    [20, 90) -> 60, [90, 160) -> 120 (degrees, period 180).  The widths are not printed; the
    caption's 4-clique makes the four other stable orientations share one: d(0) = A, every other
    step reads B.
    """
    p1 = SensorFunction.from_steps(np.array([20, 110, 160]) * DEG, np.array([90, 130, 180]) * DEG,
                                   [B_WIDTH, B_WIDTH, A_WIDTH])
    p2 = SensorFunction.from_steps(np.array([20, 90, 160]) * DEG, np.array([60, 120, 180]) * DEG,
                                   [B_WIDTH, B_WIDTH, A_WIDTH])
    return p1, p2


def class_at(sensor, degrees):
    return int(np.argmin(np.abs(sensor.class_orientation - (degrees * DEG) % math.pi)))


def test_fig_2_11_pseudo_twins_and_migration_ranges():
    p1, p2 = fig_2_11_sensors()
    g = StableDiameterGraph([p1, p2])
    u, v = g.vertex(0, class_at(p1, 0)), g.vertex(1, class_at(p2, 0))
    w, x = g.vertex(0, class_at(p1, 90)), g.vertex(1, class_at(p2, 60))
    assert g.breaking_set(u, v).empty                         # pseudo-twins, witnesses 0 and 0
    comps = g.clusters(range(g.n_vertices))
    assert sorted(len(c) for c in comps) == [2, 4]
    big = next(c for c in comps if len(c) == 4)
    assert all(not g.breaking_set(a, b).empty for i, a in enumerate(big) for b in big[i + 1:])
    # Rao's alpha ranges become gripper rotations delta = -alpha: [a, b) -> (-b, -a]
    assert arc_matches(migration_range(g, u, w), -110, -20)  # M(u, w) = [20, 110)
    assert arc_matches(migration_range(g, v, x), -90, -20)   # M(v, x) = [20, 90)
    assert arc_matches(migration_range(g, u, u), -20, 20)    # M(u, u) = [-20, 20)
    both = migration_range(g, u, w).intersect(migration_range(g, v, x))
    assert arc_matches(both, -90, -20)                       # M(u, w, v, x) = [20, 90)
    r2 = second_grasp_breaking_set(g, u, v)
    assert r2.contains(from_rao_angle(80 * DEG), from_rao_angle(75 * DEG))
    assert not r2.contains(from_rao_angle(10 * DEG), from_rao_angle(75 * DEG))  # stays at 0, 0


def test_fig_2_11_sequence_80_then_75_separates_u_and_v():
    p1, p2 = fig_2_11_sensors()
    readings = []
    for sensor in (p1, p2):
        gripper = AnalyticGripper.from_sensor(sensor, psi=0.0)
        readings.append([gripper(from_rao_angle(a * DEG)) for a in (80, 75)])
    assert readings[0][0] == readings[1][0] == B_WIDTH        # 80: u -> 90, v -> 60
    assert readings[0][1] == A_WIDTH and readings[1][1] == B_WIDTH   # 75: u -> 180, v -> 120


@pytest.mark.parametrize('planner', ['suboptimal', 'optimal'])
def test_fig_2_11_plan_separates_the_pseudo_twins_with_two_grasps(planner):
    p1, p2 = fig_2_11_sensors()
    plan = plan_from_sensors(['P1', 'P2'], [p1, p2], planner=planner)
    assert plan.groups == []
    assert [(t.part_a, t.part_b, t.separable) for t in plan.pseudo_twins] == [('P1', 'P2', True)]
    r2 = second_grasp_breaking_set(plan.graph, 0, plan.graph.offset[1])
    one_branch = [n for n in plan.tree.nodes if len(n.branch_child) == 1 and len(n.parts) == 2]
    assert one_branch                                         # an R2 pair's first grasp
    for first in one_branch:
        assert {(c.part, c.orientation) for c in first.candidates} == {('P1', 0.0), ('P2', 0.0)}
        second = plan.tree.nodes[first.branch_child[0]]
        assert r2.contains(first.rotate_by, second.rotate_by)
    for name, sensor in (('P1', p1), ('P2', p2)):
        for psi in np.linspace(0, 2 * math.pi, 73) + 1e-3:
            gripper = AnalyticGripper.from_sensor(sensor, psi)
            result = run_plan(plan.tree, gripper)
            assert result.parts == (name,)
            assert abs((gripper.relative - result.orientation + 1) % math.pi - 1) < 1e-9


# ------------------------------------------------ Sec. 2.1.3, Figs. 2.2-2.3; Sec. 2.1.4, Fig. 2.5
def assert_indistinguishable(plan, names):
    assert any(set(names) <= set(g.parts) and g.exact and 'Theorem 4' in g.reason
               for g in plan.groups), plan.groups
    for i in plan.tree.leaves():
        assert set(plan.tree.nodes[i].parts) == set(names)


@pytest.mark.parametrize('x', [0.15, 0.4, 0.5, 0.85])
def test_fig_2_3_triangle_and_hexagon_are_indistinguishable(x):
    tri, hexagon = triangle_and_hexagon(x)
    plan = plan_recognition({'triangle': tri, 'hexagon': hexagon})
    assert_indistinguishable(plan, ['triangle', 'hexagon'])
    ends_in_right_leaf(plan, {'triangle': tri, 'hexagon': hexagon},
                       lambda g: np.linspace(0, 2 * math.pi, 19) + 0.01)


def test_fig_2_3_hexagon_is_not_confused_with_a_perturbed_triangle():
    tri, hexagon = triangle_and_hexagon(0.4)
    other = tri.copy()
    other[0, 0] += 0.05
    plan = plan_recognition({'triangle': other, 'hexagon': hexagon})
    assert plan.groups == []


def test_fig_2_5_minimal_hexagons_are_indistinguishable():
    """Our reading of Rao 1993, Sec. 2.1.4, Thm 6, Fig. 2.5.

    The figure's seven labelled points plus two it leaves unlabelled, (-1, 1) and (8, 6), give two
    minimal hexagons with the same edge directions and the same d.
    """
    p = [(-4, 9), (-1, 1), (0, 0), (3, 2), (7, 7), (0, 10)]
    q = [(-3, 8), (0, 0), (4, 1), (8, 6), (7, 7), (0, 10)]
    plan = plan_recognition({'P': p, 'Q': q})
    assert_indistinguishable(plan, ['P', 'Q'])
    turned = np.asarray(q, float) @ np.array([[0.6, 0.8], [-0.8, 0.6]])   # Q rotated: still
    plan = plan_recognition({'P': p, 'Q turned': turned})
    assert_indistinguishable(plan, ['P', 'Q turned'])
