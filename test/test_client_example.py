"""The client example of ``docs/client.md`` runs against the cell as a user would run it.

``docs/examples/client_example.py`` is started as its own process (plain rclpy, no project
helper) against a planner and a gripper; it must plan, place, execute with feedback, see the
jaw topics, and end in the predicted orientation (its exit code says so).
"""

import os
import pathlib
import subprocess
import sys

import pytest

from support import gripper_spec
from orienter_nodes.orchestrator.supervisor import NodeSpec

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / 'docs' / 'examples' / 'client_example.py'
PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ready_services=('/plan_orientation',))


def test_the_documented_client_example_runs_against_the_cell(start_nodes):
    start_nodes(PLANNER, gripper_spec(), timeout=60.0)
    run = subprocess.run([sys.executable, str(EXAMPLE)], capture_output=True, text=True,
                         timeout=300, env=dict(os.environ), cwd=ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert 'plan: part' in run.stdout and '  step 0: jaw width' in run.stdout, run.stdout
    assert 'off the prediction by' in run.stdout
    assert 'client_example.py' in (ROOT / 'docs' / 'client.md').read_text()
