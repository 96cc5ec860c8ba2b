"""Properties of recognition plans on random part sets (Rao 1993, Secs. 2.2.4-2.2.5, Thm 9)."""

import json
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.recognition import (
    AnalyticGripper, OnlineRecognizer, RecognitionTree, identify, plan_recognition, run_plan)
from orienter_nodes.planning.squeeze import SqueezeFunction


def random_set(seed, n_parts, max_faces, equal_min_width=True):
    """Random convex parts; scaled so all share their smallest stable width (one big clique)."""
    rng = np.random.default_rng(seed)
    parts = {}
    while len(parts) < n_parts:
        poly = random_convex_polygon(int(rng.integers(3, max_faces + 1)), rng)
        if equal_min_width:
            g = SqueezeFunction.from_outline(poly)
            if len(g.stable_orientations) < 4:   # one width: sigma constant, a true twin at 1
                continue
            poly = poly / float(np.min(g.diameter(g.stable_orientations)))
        parts[f'part{len(parts)}'] = poly
    return parts


def check_every_start(plan, parts, extra=5, seed=0, noise=0.0, jitter=0.0):
    """Execute the plan analytically from every stable (and a few random) orientation(s).

    ``noise`` is added to every reading; each rotation is off by up to ``jitter`` x its margin.
    """
    rng = np.random.default_rng(seed)
    groups = [set(g.parts) for g in plan.groups]
    for name, poly in parts.items():
        g = SqueezeFunction.from_outline(poly)
        starts = np.concatenate([g.stable_orientations, rng.uniform(0, 2 * math.pi, extra)])
        for psi in starts:
            gripper = AnalyticGripper(g, psi, beta=float(rng.uniform(0, 2 * math.pi)))

            run = OnlineRecognizer(plan.tree)
            while not run.finished:
                node = plan.tree.nodes[run.node]
                delta = node.rotate_by + jitter * node.margin * float(rng.uniform(-1, 1))
                run.observe(gripper(delta) + noise * float(rng.uniform(-1, 1)))
            result = run.result()
            truth = [c for c in result.candidates if c.part == name]
            assert truth, (name, psi, result.candidates)
            off = [(gripper.relative - c.orientation) % c.period for c in truth]
            assert min(min(o, truth[0].period - o) for o in off) < 1e-7
            if not result.identified:
                assert any(set(result.parts) <= grp for grp in groups), result.parts
            assert result.grasps <= plan.depth


def r2_nodes(tree):
    return sum(1 for n in tree.nodes if len(n.branch_child) == 1 and len(n.parts) > 1)


@settings(max_examples=60)
@given(seed=st.integers(0, 10 ** 6), n_parts=st.integers(2, 8), max_faces=st.integers(3, 10))
def test_suboptimal_plan_ends_in_the_right_leaf_and_is_short(seed, n_parts, max_faces):
    parts = random_set(seed, n_parts, max_faces)
    plan = plan_recognition(parts)
    assert plan.largest_clique >= n_parts          # the shared smallest width: one big clique
    check_every_start(plan, parts, jitter=0.95, seed=seed)
    assert plan.depth <= plan.n_stable
    q = plan.largest_clique
    assert plan.depth <= (q if r2_nodes(plan.tree) == 0 else 1 + 2 * (q - 1))


@settings(max_examples=25)
@given(seed=st.integers(0, 10 ** 6), n_parts=st.integers(2, 4), max_faces=st.integers(3, 6))
def test_optimal_plan_is_never_longer_than_suboptimal(seed, n_parts, max_faces):
    parts = random_set(seed, n_parts, max_faces)
    sub = plan_recognition(parts)
    opt = plan_recognition(parts, planner='optimal')
    check_every_start(opt, parts, extra=2)
    assert opt.depth <= sub.depth <= sub.n_stable


@settings(max_examples=25)
@given(seed=st.integers(0, 10 ** 6), n_parts=st.integers(2, 6))
def test_tolerance_plans_survive_reading_errors_below_half_the_tolerance(seed, n_parts):
    parts = random_set(seed, n_parts, 7, equal_min_width=False)
    tolerance = 0.02
    plan = plan_recognition(parts, tolerance=tolerance)
    for i, node in enumerate(plan.tree.nodes):      # ranges are contiguous and at least eps wide
        for lo, hi in zip(node.branch_lo, node.branch_hi):
            assert hi - lo >= tolerance * (1 - 1e-9)
        assert all(a == b for a, b in zip(node.branch_hi, node.branch_lo[1:]))
    check_every_start(plan, parts, noise=0.49 * tolerance, seed=seed)


def test_plan_round_trips_through_plain_lists():
    parts = random_set(3, 5, 8)
    plan = plan_recognition(parts)
    plain = plan.tree.to_plain()
    text = json.dumps(plain)                        # plain lists, numbers and strings only
    again = RecognitionTree.from_plain(json.loads(text))
    assert again.describe() == plan.tree.describe()
    for name, poly in parts.items():
        g = SqueezeFunction.from_outline(poly)
        for psi in g.stable_orientations:
            widths = []
            gripper = AnalyticGripper(g, psi)
            first = run_plan(plan.tree, lambda d: widths.append(gripper(d)) or widths[-1])
            second = identify(again, widths)
            assert first == second and name in first.parts


def test_online_recognizer_narrows_the_candidate_set():
    parts = random_set(11, 6, 8)
    plan = plan_recognition(parts)
    g = SqueezeFunction.from_outline(parts['part2'])
    gripper = AnalyticGripper(g, 1.234)
    run = OnlineRecognizer(plan.tree)
    sizes = [len(run.candidates)]
    while not run.finished:
        run.observe(gripper(run.next_rotation))
        sizes.append(len(run.candidates))
    assert sizes[0] == plan.n_vertices
    assert all(b <= a for a, b in zip(sizes, sizes[1:])), sizes
    assert sizes[-1] < sizes[0], 'the readings narrow the candidates'
    assert run.result().part == 'part2' and run.next_rotation is None


def test_regular_polygons_report_orientation_modulo_their_period():
    square = [(0, 0), (1, 0), (1, 1), (0, 1)]
    hexagon = [(math.cos(t), math.sin(t)) for t in np.arange(6) * math.pi / 3]
    plan = plan_recognition({'square': square, 'hexagon': hexagon})
    assert plan.depth == 1 and plan.n_vertices == 2
    periods = {c.part: c.period for n in plan.tree.nodes for c in n.candidates}
    assert math.isclose(periods['square'], math.pi / 2)
    assert math.isclose(periods['hexagon'], math.pi / 3)


def test_parts_with_one_stable_width_each_are_exact_twins_once_scaled_alike():
    rng = np.random.default_rng(1)
    single = []
    while len(single) < 2:
        poly = random_convex_polygon(6, rng)
        g = SqueezeFunction.from_outline(poly)
        if len(g.stable_orientations) == 2:         # one stable orientation per half-turn
            single.append(poly / float(g.diameter(g.stable_orientations[0])))
    plan = plan_recognition({'a': single[0], 'b': single[1]})
    assert plan.depth == 1
    assert [(g.parts, g.exact) for g in plan.groups] == [(('a', 'b'), True)]
    assert 'constant sensor function' in plan.groups[0].reason


def test_widths_that_chain_within_the_tolerance_stay_together_with_a_reason():
    eps = 0.01
    squares = {f's{k}': np.array([(0, 0), (1, 0), (1, 1), (0, 1)]) * (1 + 0.6 * eps * k)
               for k in range(3)}
    plan = plan_recognition(squares, tolerance=eps)
    assert plan.depth == 1 and len(plan.tree.leaves()) == 1   # s0 ~ s1 ~ s2: one reading
    (group,) = plan.groups
    assert set(group.parts) == set(squares) and not group.exact
    assert 'tolerance' in group.reason
    apart = plan_recognition({'a': squares['s0'], 'c': squares['s2']}, tolerance=eps)
    assert apart.groups == [] and len(apart.tree.leaves()) == 2   # 1.2 eps apart: two readings
