"""Integration: the feeding cell over DDS, its nodes started as in config/cell.yaml.

A small POSE run (10 unknown parts, 2 stations) and a small SHAPE+POSE run: every part fed
gets exactly one report on /cell/part_reports, the action's totals agree with the reports, and
nearly every part is delivered verified: a catalogue part by the camera over station 1, an
unknown one by the belt's ground truth.  Goals the controller cannot run are rejected.
"""

import threading

import pytest

from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.ros_client import run_action
from conftest import REPO_ROOT

pytestmark = pytest.mark.ros

CELL_NODES = ('cell_planner', 'station_0', 'station_1', 'station_0_recognizer', 'cell_camera',
              'belt', 'hull_sensor', 'cell_controller', 'cell_controller_shape_pose')


@pytest.fixture(scope='module')
def cell(start_nodes):
    specs = {s.name: s for s in cell_config.load(REPO_ROOT / 'config' / 'cell.yaml').nodes}
    return start_nodes(*(specs[n] for n in CELL_NODES), timeout=90.0)


@pytest.fixture(scope='module')
def reports(ros_node):
    """Every PartReport published during the module, by controller-independent arrival."""
    from orienter_interfaces.msg import PartReport
    from orienter_nodes.nodes import qos
    got, lock = [], threading.Lock()

    def keep(msg):
        with lock:
            got.append(msg)
    ros_node.create_subscription(PartReport, '/cell/part_reports', keep, qos.PART_REPORTS)
    ros_node.create_subscription(PartReport, '/shape_pose/cell/part_reports', keep,
                                 qos.PART_REPORTS)
    return got


def feed(ros_node, action, **goal):
    from orienter_interfaces.action import FeedParts
    from rclpy.action import ActionClient
    from orienter_nodes.nodes.qos import ACTION_QOS
    client = ActionClient(ros_node, FeedParts, action, **ACTION_QOS)
    feedback = []
    accepted, result = run_action(ros_node, client, FeedParts.Goal(**goal), timeout=300.0,
                                  on_feedback=lambda m: feedback.append(m.feedback))
    return accepted, result, feedback


def wait_for_reports(ros_node, reports, count, timeout=10.0):
    import time
    import rclpy
    deadline = time.monotonic() + timeout
    while len(reports) < count and time.monotonic() < deadline:
        rclpy.spin_once(ros_node, timeout_sec=0.1)


@pytest.mark.parametrize('action,parts,min_delivered', [('/cell/feed', 10, 9),
                                                        ('/shape_pose/cell/feed', 4, 3)])
def test_every_arrival_gets_exactly_one_report_and_nearly_all_are_delivered(
        ros_node, cell, reports, action, parts, min_delivered):
    before = len(reports)
    accepted, result, feedback = feed(ros_node, action, parts=parts)
    assert accepted and result.success, result.message if result else 'rejected'
    wait_for_reports(ros_node, reports, before + parts)
    mine = reports[before:]
    ids = [r.part_id for r in mine]
    assert len(ids) == parts and len(set(ids)) == parts, ids
    assert sorted(f.report.part_id for f in feedback) == sorted(ids)
    assert result.fed == parts and result.delivered + result.rejected == parts
    delivered = [r for r in mine if r.outcome == 'delivered']
    assert len(delivered) == result.delivered >= min_delivered, \
        [(r.true_part, r.reason, r.message) for r in mine if r.outcome != 'delivered']
    assert sum(result.reject_counts) == result.rejected
    for r in delivered:
        assert r.verified and len(r.gripper_angles) == len(r.plan_stations) >= 1
        assert set(r.plan_stations) <= {0, 1} and len(r.outline.outline.points) >= 3
        assert set(r.stage_names) >= {'plan', 'execute', 'verify'}
        if action == '/cell/feed':
            assert r.identity == '' and r.identity_source == 'hull_sensor'
            assert r.verification.startswith('ground truth')
        else:
            assert r.identity == r.true_part and r.identity_source == 'recognizer'
            assert r.verification.startswith('camera and registration mark'), r.verification
            assert r.station_ids[-1] == 1      # the two-axis grasp under the camera
    assert set(result.stage_names) >= {'plan', 'execute', 'verify'}
    assert all(p99 >= p50 >= 0 for p50, p99 in zip(result.stage_p50, result.stage_p99))


@pytest.mark.parametrize('goal', [{}, {'duration': -1.0}, {'parts': 20_000}])
def test_goals_the_controller_cannot_run_are_rejected(ros_node, cell, goal):
    accepted, result, _ = feed(ros_node, '/cell/feed', **goal)
    assert not accepted and result is None


@pytest.mark.parametrize('request_fields,reason', [
    ({'part_id': 99_999, 'to_station': 0}, 'no part 99999'),
    ({'part_id': 0, 'to_station': 7}, 'no station 7'),
    ({'part_id': 0, 'to_station': -1}, 'no station -1'),
    ({'part_id': 0, 'to_station': 0, 'from_station': 5}, 'no station 5'),
])
def test_the_belt_refuses_transfers_it_cannot_make_with_the_reason(ros_node, cell,
                                                                  request_fields, reason):
    from orienter_interfaces.srv import NextPart, TransferPart
    from orienter_nodes.orchestrator.ros_client import call_service, service_client
    drawn = call_service(ros_node, service_client(ros_node, NextPart, '/belt/next_part'),
                         NextPart.Request())
    assert drawn.success and len(drawn.arrival.part.outline.points) >= 3
    answer = call_service(ros_node, service_client(ros_node, TransferPart, '/belt/transfer'),
                          TransferPart.Request(**request_fields))
    assert not answer.success and reason in answer.message
