"""Bounded recognition planning: the budget hook, the size bounds, and the pseudo-twin filter.

The planner checks its ``PlanningBudget`` as it works, so a deadline or a cancel request stops it
soon after, with a reason; ``max_total_faces`` and ``min_width`` refuse requests before any
planning.  ``unseparated_pairs`` lets the pseudo-twin report (Rao 1993, Sec. 2.2.1, Lemma 6) scan
only the pairs that some rotation does not already separate: the report must be the one the
exact scan of every pair gives.
"""

import math
import time

import numpy as np
from hypothesis import given, settings, strategies as st
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.planning.recognition import plan_from_sensors, plan_recognition, SensorFunction
from orienter_nodes.planning.recognition.budget import (
    BudgetExceeded, PlanningBudget, PlanningCancelled)
from orienter_nodes.planning.recognition.stable_graph import StableDiameterGraph
from orienter_nodes.planning.recognition.twins import pseudo_twin_pairs, unseparated_pairs

STOP_WITHIN = 2.0        # s after the deadline or cancel: a few ms of work between checks, and
                         # slack for a busy machine (the whole plan would take minutes)


def round_parts(count, vertices, seed=2026, radius=0.02):
    """``count`` convex parts, ``vertices`` points at random angles on one circle (m): all their
    stable widths lie within a fraction of a millimetre, the planner's worst case."""
    rng = np.random.default_rng(seed)
    out = {}
    for k in range(count):
        t = np.sort(rng.uniform(0, 2 * math.pi, vertices))
        out[f'gon{k}'] = np.stack([radius * np.cos(t), radius * np.sin(t)], axis=1)
    return out


def test_a_deadline_stops_the_planner_soon_after_with_the_reason():
    parts = round_parts(40, 64)
    start = time.monotonic()
    with pytest.raises(BudgetExceeded, match=r'budget of 0.3 s \(parameter recognition_budget\)'
                       r': 40 parts with') as info:
        plan_recognition(parts, tolerance=1e-4, max_parts=50, max_total_faces=10_000,
                         budget=PlanningBudget(0.3, parameter='recognition_budget'))
    assert time.monotonic() - start < 0.3 + STOP_WITHIN, info.value
    assert isinstance(info.value, InputError)          # a refusal with a reason


def test_a_cancel_stops_the_planner_soon_after():
    parts = round_parts(40, 64)
    asked = time.monotonic() + 0.2
    start = time.monotonic()
    with pytest.raises(PlanningCancelled, match='cancelled after'):
        plan_recognition(parts, tolerance=1e-4, max_total_faces=10_000,
                         budget=PlanningBudget(cancelled=lambda: time.monotonic() > asked))
    assert time.monotonic() - start < 0.2 + STOP_WITHIN


@pytest.mark.parametrize('planner', ['suboptimal', 'optimal'])
def test_a_budget_that_suffices_changes_nothing(planner):
    parts = {name: poly for name, poly in round_parts(4, 6, seed=3).items()}
    free = plan_recognition(parts, tolerance=1e-4, planner=planner)
    bounded = plan_recognition(parts, tolerance=1e-4, planner=planner,
                               budget=PlanningBudget(60.0, cancelled=lambda: False))
    assert bounded.tree.to_plain() == free.tree.to_plain()
    assert bounded.pseudo_twins == free.pseudo_twins and bounded.groups == free.groups
    bounded.graph.breaking_set(0, 1)                   # the graph outlives its budget


def test_a_budget_must_be_positive():
    for seconds in (0.0, -1.0, math.nan):
        with pytest.raises(InputError, match='positive number of seconds'):
            PlanningBudget(seconds)


def test_the_total_faces_are_bounded_before_planning():
    parts = round_parts(10, 64)
    with pytest.raises(InputError, match='10 parts have 640 convex-hull faces in all; the '
                                         'limit is max_total_faces=600'):
        plan_recognition(parts, tolerance=1e-4, max_total_faces=600)
    with pytest.raises(InputError, match='max_total_faces must be a positive integer'):
        plan_recognition(parts, max_total_faces=0)


def test_parts_thinner_than_the_minimum_width_are_refused_by_name():
    parts = {'square': [(0, 0), (0.02, 0), (0.02, 0.02), (0, 0.02)],
             'sliver': [(0, 0), (0.03, 0), (0.03, 1e-9), (0, 1e-9)]}
    with pytest.raises(InputError, match=r"part 'sliver': the part is only 1e-09 m wide .* "
                                         r'minimum part width 0.001 m'):
        plan_recognition(parts, tolerance=1e-4, min_width=1e-3)
    assert plan_recognition(parts, tolerance=1e-4).n_stable >= 2    # geometry alone plans it


def exact_pseudo_twins(graph):
    """Every pair of different parts in one component with R(e) empty, by the exact scan."""
    return [(u, v) for comp in graph.components for i, u in enumerate(comp)
            for v in comp[i + 1:]
            if graph.part[u] != graph.part[v] and graph.breaking_set(u, v).empty]


def step_sensor(rng, steps, widths):
    """A random step function over [0, pi) whose fixed points read one of a few ``widths``,
    so that many pairs of different parts are pseudo-twins."""
    starts = np.sort(rng.choice(np.arange(36), size=steps, replace=False)) * (math.pi / 36)
    ends = np.append(starts[1:], starts[0] + math.pi)
    fixed = starts + (ends - starts) * rng.uniform(0.2, 0.8, steps)
    return SensorFunction.from_steps(starts, fixed, rng.choice(widths, size=steps))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 6), st.integers(2, 8))
def test_the_filtered_pseudo_twin_report_is_the_exact_one_on_step_functions(seed, parts, steps):
    rng = np.random.default_rng(seed)
    sensors = [step_sensor(rng, steps, (1.0, 2.0, 3.0)) for _ in range(parts)]
    graph = StableDiameterGraph(sensors, 0.1)
    names = [f'P{i}' for i in range(parts)]
    exact = exact_pseudo_twins(graph)
    assert len(pseudo_twin_pairs(graph, names)) == len(exact)
    for comp in graph.components:
        assert set(exact) & {(u, v) for u, v in unseparated_pairs(graph, comp)} == \
            {(u, v) for u, v in exact if u in comp}
    plan = plan_from_sensors(names, sensors, tolerance=0.1)
    assert [(t.part_a, t.orientation_a, t.part_b, t.orientation_b) for t in plan.pseudo_twins] \
        == [(names[graph.part[u]], float(graph.orientation[u]),
             names[graph.part[v]], float(graph.orientation[v])) for u, v in exact]


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(2, 8), st.sampled_from([1e-3, 1e-2, 5e-2]))
def test_the_filtered_pseudo_twin_report_is_the_exact_one_on_polygons(seed, parts, tolerance):
    rng = np.random.default_rng(seed)
    polys = {f'p{i}': random_convex_polygon(int(rng.integers(3, 9)), rng) for i in range(parts)}
    plan = plan_recognition(polys, tolerance=tolerance)
    graph, names = plan.graph, plan.names
    assert [(t.part_a, t.orientation_a, t.part_b, t.orientation_b) for t in plan.pseudo_twins] \
        == [(names[graph.part[u]], float(graph.orientation[u]),
             names[graph.part[v]], float(graph.orientation[v]))
            for u, v in exact_pseudo_twins(graph)]
