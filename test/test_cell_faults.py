"""Fault test of the feeding cell: kill -9 a station, the recognizer and the planner mid-run.

A 50-part SHAPE+POSE run (recognition at station 0, orienting at station 1): after 10, 25 and
40 reports the test SIGKILLs the process group of station 1's gripper, of station 0's
recognizer and of the cell's planner.  The orchestrator's restart policy (config/cell.yaml)
starts each again; the run completes, every arrival has exactly one report, the parts caught
in a dead node are rejected with a reason, and the restarts are in the orchestrator's report.
"""

import pytest

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.ros_client import run_action
from conftest import REPO_ROOT

pytestmark = [pytest.mark.ros, pytest.mark.slow]

NODES = ('cell_planner', 'station_0', 'station_1', 'station_0_recognizer', 'cell_camera',
         'belt', 'cell_controller_shape_pose')
KILLS = {10: 'station_1', 25: 'station_0_recognizer', 40: 'cell_planner'}
PARTS = 50


def test_the_cell_survives_three_kills_and_reports_every_part_once(ros_node, start_nodes):
    from orienter_interfaces.action import FeedParts
    from rclpy.action import ActionClient
    from orienter_nodes.nodes.qos import ACTION_QOS

    specs = {s.name: s for s in cell_config.load(REPO_ROOT / 'config' / 'cell.yaml').nodes}
    cell = start_nodes(*(specs[n] for n in NODES), timeout=90.0)
    client = ActionClient(ros_node, FeedParts, '/shape_pose/cell/feed', **ACTION_QOS)
    reports, killed = [], []

    def on_feedback(msg):
        reports.append(msg.feedback.report)
        victim = KILLS.get(msg.feedback.done)
        if victim and victim not in killed:
            killed.append(victim)
            cell.processes[victim].kill()          # SIGKILL to its process group

    accepted, result = run_action(ros_node, client, FeedParts.Goal(parts=PARTS), timeout=600.0,
                                  on_feedback=on_feedback)
    assert accepted and result.success, result.message if result else 'rejected'
    ids = [r.part_id for r in reports]
    assert len(ids) == PARTS and len(set(ids)) == PARTS, 'one report per arrival'
    assert result.fed == PARTS and result.delivered + result.rejected == PARTS
    rejected = [r for r in reports if r.outcome == 'rejected']
    assert all(r.reason and r.message for r in rejected)
    assert result.delivered >= PARTS - 10, [(r.part_id, r.reason, r.message) for r in rejected]
    assert killed == list(KILLS.values())
    restarted = [r.name for r in cell.restarts]
    assert sorted(restarted) == sorted(KILLS.values()), cell.restart_report()
    assert all(r.exit_code == -9 for r in cell.restarts)
    assert all(proc.returncode() is None for proc in cell.processes.values()), \
        'every node is running at the end'
    assert not cell.died
