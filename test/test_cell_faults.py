"""Fault test of the feeding cell: kill -9 a station, the recognizer and the planner mid-run.

A 50-part SHAPE+POSE run (recognition at station 0, orienting at station 1): after 10, 25 and
40 reports the test SIGKILLs the process group of station 1's gripper, of station 0's
recognizer and of the cell's planner.  The orchestrator's restart policy (config/cell.yaml)
starts each again; the run completes, every arrival has exactly one report, the parts caught
in a dead node are rejected with a reason, and the restarts are in the orchestrator's report.
"""

import pytest

import threading

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.ros_client import call_service, run_action, service_client
from orienter_nodes.orchestrator.supervisor import wait_until_ready
from conftest import REPO_ROOT

pytestmark = [pytest.mark.ros, pytest.mark.slow]

NODES = ('cell_planner', 'station_0', 'station_1', 'station_0_recognizer', 'cell_camera',
         'belt', 'cell_controller_shape_pose')
KILLS = {10: 'station_1', 25: 'station_0_recognizer', 40: 'cell_planner'}
PARTS = 50
REASONS = {'timeout', 'station_failure', 'unrecognized', 'indistinguishable',
           'verification_mismatch', 'unplannable'}
"""What a part caught in a dead node may be rejected for."""


def test_the_cell_survives_three_kills_and_reports_every_part_once(ros_node, start_nodes):
    from orienter_interfaces.action import FeedParts
    from orienter_interfaces.msg import PartReport
    from orienter_interfaces.srv import PlanOrientation
    from rclpy.action import ActionClient
    from orienter_nodes.cell.catalogue import load_parts
    from orienter_nodes.nodes import qos
    from orienter_nodes.nodes.conversions import part_msg

    specs = {s.name: s for s in cell_config.load(REPO_ROOT / 'config' / 'cell.yaml').nodes}
    cell = start_nodes(*(specs[n] for n in NODES), timeout=90.0)
    client = ActionClient(ros_node, FeedParts, '/shape_pose/cell/feed', **qos.ACTION_QOS)
    published, lock = [], threading.Lock()

    def keep(msg):
        with lock:
            published.append(msg.part_id)
    ros_node.create_subscription(PartReport, '/shape_pose/cell/part_reports', keep,
                                 qos.PART_REPORTS)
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
    assert all(r.reason in REASONS and r.message for r in rejected), \
        [(r.part_id, r.reason, r.message) for r in rejected]
    assert result.delivered >= PARTS - 10, [(r.part_id, r.reason, r.message) for r in rejected]
    assert killed == list(KILLS.values())
    restarted = [r.name for r in cell.restarts]
    assert sorted(restarted) == sorted(KILLS.values()), cell.restart_report()
    assert all(r.exit_code == -9 for r in cell.restarts)
    report = cell.restart_report()
    assert all(any(line.startswith(f'{name} exited with code -9; restarted') for line in report)
               for name in KILLS.values()), report

    # Still running: every node up, the restarted planner plans, a second feed delivers.
    wait_until_ready(ros_node, cell, [specs[n] for n in NODES], 90.0, progress=lambda m: None)
    assert all(proc.returncode() is None for proc in cell.processes.values()), \
        'every node is running at the end'
    assert not cell.died
    parts = load_parts(REPO_ROOT / 'config' / 'cell.yaml')
    plan = call_service(ros_node, service_client(ros_node, PlanOrientation,
                                                 '/cell/plan_orientation'),
                        PlanOrientation.Request(part=part_msg('l_shape', parts['l_shape'])),
                        timeout=60.0)
    assert plan.success and len(plan.gripper_angles) >= 1, plan.message
    accepted, again = run_action(ros_node, client, FeedParts.Goal(parts=4), timeout=300.0)
    assert accepted and again.success and again.fed == 4 and again.delivered >= 3, \
        again.message if again else 'rejected'
    with lock:
        seen = list(published)
    assert sorted(seen) == sorted(set(seen)) and set(ids) <= set(seen), \
        'each part once on /shape_pose/cell/part_reports'
