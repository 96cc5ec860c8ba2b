"""Requests the recognition core refuses, each with a reason a person can act on."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.planning.recognition import (
    OnlineRecognizer, SensorFunction, UnexpectedWidth, plan_from_sensors, plan_recognition)

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]
TRIANGLE = [(0, 0), (2, 0), (0.5, 1)]


@pytest.mark.parametrize('parts, words', [
    ({}, 'empty'),
    ([], 'empty'),
    ([('a', SQUARE), ('a', TRIANGLE)], 'duplicate part names: a'),
    ({'': SQUARE}, 'non-empty name'),
    ({'rod': [(0, 0), (1, 1), (2, 2)]}, "'rod'"),
    ({'dot': [(0, 0), (0, 0), (0, 0)]}, 'distinct point'),
    ({'bad': [(0, 0), (1, math.nan), (0, 1)]}, "'bad'"),
    ({'flat': [1, 2, 3]}, "'flat'"),
])
def test_bad_part_sets_are_refused(parts, words):
    with pytest.raises(InputError, match=words):
        plan_recognition(parts)


def test_too_many_parts_and_faces_are_refused_with_the_limit():
    parts = {f'p{k}': np.array(SQUARE) * (1 + k) for k in range(4)}
    with pytest.raises(InputError, match='4 parts requested; the limit is max_parts=3'):
        plan_recognition(parts, max_parts=3)
    circle = [(math.cos(t), math.sin(t)) for t in np.linspace(0, 2 * math.pi, 40)[:-1]]
    with pytest.raises(InputError, match='39 faces; the limit is max_faces=12'):
        plan_recognition({'disc': circle}, max_faces=12)


@pytest.mark.parametrize('kwargs, words', [
    ({'tolerance': -1.0}, 'tolerance'),
    ({'tolerance': math.inf}, 'tolerance'),
    ({'planner': 'greedy'}, 'unknown planner'),
    ({'max_parts': 0}, 'max_parts'),
])
def test_bad_options_are_refused(kwargs, words):
    with pytest.raises(InputError, match=words):
        plan_recognition({'square': SQUARE}, **kwargs)


def test_optimal_planner_refuses_cliques_above_its_limit():
    rng = np.random.default_rng(5)
    parts = {}
    for k in range(5):   # five rectangles of height 1: their width-1 orientations form a clique
        parts[f'r{k}'] = np.array([(0, 0), (2 + rng.random(), 0), (2 + rng.random(), 1), (0, 1)])
    with pytest.raises(InputError, match='limit is max_clique=3'):
        plan_recognition(parts, planner='optimal', max_clique=3)
    assert plan_recognition(parts, planner='suboptimal').depth >= 2


def test_a_width_outside_every_range_is_refused():
    plan = plan_recognition({'square': SQUARE, 'triangle': TRIANGLE})
    run = OnlineRecognizer(plan.tree)
    with pytest.raises(UnexpectedWidth, match='fits none of the expected ranges'):
        run.observe(17.0)


def test_step_models_are_validated():
    with pytest.raises(InputError, match='positive finite width'):
        SensorFunction.from_steps([0.1, 1.0], [0.5, 2.0], [1.0, -1.0])
    s = SensorFunction.from_steps([0.1, 1.0], [0.5, 2.0], [1.0, 2.0])
    with pytest.raises(InputError, match='unknown planner'):
        plan_from_sensors(['a'], [s], planner='best')


def test_optimal_planner_refuses_to_explore_beyond_its_state_budget():
    rng = np.random.default_rng(5)
    parts = {f'r{k}': np.array([(0, 0), (2 + rng.random(), 0), (2 + rng.random(), 1), (0, 1)])
             for k in range(4)}
    with pytest.raises(InputError, match='max_states=1'):
        plan_recognition(parts, planner='optimal', max_states=1)
