"""The whole cell in one process (belt, hull sensor, planner, simulated stations), no ROS.

The parts are the default set at random poses with the hull sensor's default pixel noise and
the gripper's stated angle error; nearly every part must come out verified, and every part
that does not must say why.  A catalogue part is verified by the two-axis grasp, the camera and
its registration mark; an unknown part by its ground-truth outline.
"""

import pytest

from orienter_nodes.cell.belt import Belt, in_line
from orienter_nodes.cell.catalogue import load_parts
from orienter_nodes.cell.feeder import Feeder, FeedSettings, POSE, SHAPE_POSE
from orienter_nodes.cell.hull_sensing import HullSensor
from orienter_nodes.cell.simulated import SimulatedPorts
from orienter_nodes.cell.totals import feed_totals
from orienter_nodes.sim import GripperConfig
from conftest import REPO_ROOT

PARTS = load_parts(REPO_ROOT / 'config' / 'cell.yaml')
GRIPPER = GripperConfig(modified_grasp_delta=0.0017453292519943296,
                        angular_accuracy=0.017453292519943295)


@pytest.mark.parametrize('mode,stations,parts', [(POSE, 2, 18), (SHAPE_POSE, 3, 12)])
def test_the_simulated_cell_delivers_nearly_every_part(mode, stations, parts):
    belt = Belt(PARTS, arrival_rate=2.0, position_spread=0.003, layout=in_line(stations),
                seed=21)
    ports = SimulatedPorts(belt, HullSensor(), stations, gripper=GRIPPER, catalogue=PARTS,
                           seed=4)
    feeder = Feeder(ports, FeedSettings(mode=mode, stations=stations, catalogue=PARTS))
    reports = feeder.run(parts)
    assert [r.part_id for r in reports] == list(range(parts))
    totals = feed_totals(reports, 1.0)
    failures = [(r.true_name, r.reason, r.message) for r in reports if r.outcome != 'delivered']
    assert totals.delivered >= parts - 1, failures
    assert all(r.reason for r in reports if r.outcome == 'rejected')
    types = len(PARTS) * (1 if mode == POSE else 2)      # a plan, and a mark per catalogue part
    assert feeder.cache.misses <= types + 2 and feeder.cache.hits >= 1
    for r in reports:
        if r.outcome == 'delivered':
            assert r.verified and set(r.plan_stations) <= set(range(stations))
            assert r.identity == ('' if mode == POSE else r.true_name)
            assert r.verification.startswith('ground truth' if mode == POSE else
                                             'camera and registration mark')
