"""Integration: ``orienter_cell --scenario swarm`` end to end (the scenario starts module hosts).

Runs the real orchestrator on a cell with only ``hex_world`` in ``nodes:``; the scenario starts
the module host processes itself. Asserts the PASS verdict, zero violations, the ASCII frames and
the contact-sheet PNG and the animated GIF (one frame per round).
"""

import re
import subprocess
import sys

from PIL import Image
import pytest

from conftest import REPO_ROOT, TEST_DOMAIN_ID

pytestmark = pytest.mark.ros

CELL = """
cell: {{seed: 1, ready_timeout: 30.0, output_dir: {out}}}
nodes:
  - name: hex_world
    module: orienter_nodes.nodes.hex_world_node
    params_file: config/hex_world.yaml
    ready_services: [/hex/check_admissible]
    ready_actions: [/hex/reconfigure]
scenarios: [swarm]
swarm: {{processes: 3, log_every: 5}}
"""


def test_swarm_scenario_reaches_default_goal(tmp_path):
    config = tmp_path / 'cell.yaml'
    config.write_text(CELL.format(out=tmp_path))
    run = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--config', str(config),
         '--domain-id', str(TEST_DOMAIN_ID + 100), '--output-dir', str(tmp_path)],
        cwd=REPO_ROOT, capture_output=True, text=True, timeout=120)
    out = run.stdout
    assert run.returncode == 0, out + run.stderr
    assert '-> PASS' in out and 'violations 0' in out
    assert 'started 3 module host process(es) for 12 module nodes' in out
    assert 'round    5:' in out and 'round 0:' in out
    assert 'replayed moves match the final cells' in out
    assert (tmp_path / 'swarm_rounds.png').stat().st_size > 10_000
    assert 'animation: ' in out and 'one frame per round' in out
    rounds = int(re.search(r'totals: rounds (\d+)', out).group(1))
    with Image.open(tmp_path / 'swarm.gif') as gif:
        assert gif.n_frames == rounds + 1
    assert 'stopped 1 node process(es) cleanly' in out
