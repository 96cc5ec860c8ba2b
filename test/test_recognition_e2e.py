"""End to end: the recognizer runs recognition trees on the simulated gripper (``gripper`` node,
as fast as possible), over DDS.

Parts placed through ``/gripper/place_part`` at random orientations are identified on-line from
their measured widths (at least 98 % of 100 trials on a random set of 5 parts, no sensor
noise), and the ``recognition`` scenario passes on the default part set.
"""

import math
import pathlib

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import random_convex_polygon
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.orchestrator.ros_client import run_action
from support import gripper_spec, place_part, recognize_goal, recognizer_spec

pytestmark = pytest.mark.ros

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
TOLERANCE = 5e-5           # m: the physics reads widths within ~2e-6 m of d
ORIENTATION_TOL = 0.01     # rad: the physics settles within ~1e-3 rad of the stable orientation
TRIALS = 100
MIN_RATE = 0.98


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    return start_nodes(gripper_spec(), recognizer_spec(), timeout=60.0)


def random_part_set(seed, n=5):
    """n random convex parts of 2-4 cm, names part0..."""
    rng = np.random.default_rng(seed)
    return {f'part{k}': random_convex_polygon(int(rng.integers(3, 10)), rng, 0.02)
            for k in range(n)}


@pytest.mark.slow
def test_random_set_of_five_parts_is_identified_in_98_percent_of_100_trials(
        ros_node, cell, recognize_part_action):
    from orienter_nodes.orchestrator.scenarios.recognition import judge
    parts = random_part_set(2026)
    names = list(parts)
    rng = np.random.default_rng(7)
    feedback = []
    good, failures = 0, []
    for trial in range(TRIALS):
        name = names[int(rng.integers(len(names)))]
        place_part(ros_node, name, parts[name],
                   centred_pose(parts[name], float(rng.uniform(0, 2 * math.pi))))
        accepted, result = run_action(
            ros_node, recognize_part_action,
            recognize_goal(list(parts.items()), sensor_tolerance=TOLERANCE),
            timeout=60.0, on_feedback=lambda f: feedback.append(f.feedback))
        assert accepted
        ok, why = judge(result, name, ORIENTATION_TOL)
        good += ok
        if not ok:
            failures.append((trial, name, why))
        assert result.grasps == len(result.widths) == len(result.gripper_angles) >= 1
    cell.check()
    assert good >= MIN_RATE * TRIALS, failures
    assert len(feedback) >= TRIALS
    assert all(f.remaining_states >= 1 for f in feedback)


@pytest.mark.slow
def test_recognition_scenario_reports_identity_orientation_and_grasps(ros_node, cell, tmp_path):
    from orienter_nodes.orchestrator import config as cell_config
    from orienter_nodes.orchestrator.scenarios import ScenarioContext, load
    cfg = cell_config.load(REPO_ROOT / 'config' / 'cell.yaml')
    ctx = ScenarioContext(node=ros_node, cell=cell, config=cfg, rng=np.random.default_rng(3),
                          out_dir=tmp_path, log=lambda m: None, plots=False)
    result = load('recognition').run(ctx)
    assert result.ok, '\n'.join(result.lines)
    rows = result.lines[1:-1]
    assert len(rows) == cfg.sections['recognition']['trials']
    assert all('match' in row for row in rows)
