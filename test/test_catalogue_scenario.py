"""Integration: scenario ``catalogue`` of ``orienter_cell`` (make demo) against a real planner.

The scenario checks the default parts plus the twin pairs E4 and E5 through /check_catalogue,
names both pairs as indistinguishable (Theorem 4), suggests a chamfer per pair and writes
out/catalogue/report.md; the chamfered outline the report names is checked here, on its own,
with the recognition planner.
"""

import os
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from orienter_nodes.planning.design.recognizability import chamfered
from orienter_nodes.planning.design.twin_examples import e4_pair, e5_pair
from orienter_nodes.planning.recognition import plan_recognition
from support import planner_cell_file

pytestmark = pytest.mark.ros

SUGGESTION = re.compile(r"suggestion for (\S+) / (\S+): chamfer vertex (\d+) of '(\S+)' .*"
                        r'leg ([0-9.]+) mm')


def test_catalogue_scenario_names_the_twins_and_fixes_them(tmp_path):
    path = planner_cell_file(tmp_path)
    cfg = yaml.safe_load(path.read_text())
    cfg['scenarios'] = ['catalogue']
    cfg['nodes'][0]['ready_services'] = ['/check_catalogue']
    path.write_text(yaml.safe_dump(cfg))
    out = tmp_path / 'out'
    result = subprocess.run(
        [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--config', str(path),
         '--output-dir', str(out), '--domain-id', os.environ['ROS_DOMAIN_ID']],
        capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'indistinguishable (Theorem 4): e4_triangle, e4_hexagon' in result.stdout
    assert 'indistinguishable (Theorem 4): e5_p, e5_q' in result.stdout
    report = (out / 'catalogue' / 'report.md').read_text()
    assert report.count('indistinguishable (Theorem 4)') == 2
    assert (out / 'catalogue' / 'pair_e5_p_e5_q.png').exists()
    pairs = {p.name: p for p in (*e4_pair(0.4), *e5_pair())}
    found = SUGGESTION.findall(result.stdout)
    assert len(found) == 2
    for a, b, vertex, part, leg in found:
        outlines = {a: pairs[a].points, b: pairs[b].points}
        outlines[part] = chamfered(outlines[part], int(vertex), float(leg) * 1e-3)
        plan = plan_recognition(outlines, tolerance=1e-4, length_tol=1e-6)
        assert not plan.groups, plan.groups
        before = plan_recognition({a: pairs[a].points, b: pairs[b].points}, tolerance=1e-4)
        assert before.groups and set(before.groups[0].parts) == {a, b}
    assert np.isfinite(float(found[0][4]))
