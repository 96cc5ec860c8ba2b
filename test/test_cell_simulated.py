"""The whole cell in one process (belt, hull sensor, planner, simulated stations), no ROS.

The parts are the default set at random poses with the hull sensor's default pixel noise and
the gripper's stated angle error; nearly every part must come out verified, and every part
that does not must say why.  A catalogue part is verified by the two-axis grasp, the camera and
its registration mark; an unknown part by its ground-truth outline.
"""

from dataclasses import replace

import pytest

from orienter_nodes.cell.belt import Belt, in_line
from orienter_nodes.cell.catalogue import load_parts
from orienter_nodes.cell.feeder import Feeder, FeedSettings, POSE, SHAPE_POSE
from orienter_nodes.cell.hull_sensing import HullSensor
from orienter_nodes.cell.simulated import SimulatedPorts
from orienter_nodes.cell.totals import feed_totals
from orienter_nodes.planning.part_plan import plan_part_with_friction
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


def test_with_jaw_friction_the_simulated_cell_plans_for_the_grippers_mu():
    """Stations whose jaws have friction mu = 0.1: the plans are made for that mu (Rao 1993,
    Sec. 3.5), as the cell controller makes them, so the parts that have a plan at that mu come
    out oriented.  A square has none that absorbs the cell's angular tolerance unless the
    sensor's noise breaks its symmetry: it is delivered, or refused before it is squeezed
    with a reason that names the friction."""
    gripper = replace(GRIPPER, contact_friction=0.1)
    belt = Belt(PARTS, arrival_rate=2.0, position_spread=0.003, layout=in_line(2), seed=21)
    ports = SimulatedPorts(belt, HullSensor(), 2, gripper=gripper, catalogue=PARTS, seed=4)
    assert ports.friction() == 0.1
    outline = PARTS['triangle_345']
    planned = ports.plan(outline).gripper_angles
    kwargs = dict(angle_tolerance=ports.angular_tolerance, symmetry_tol=ports.symmetry_tolerance,
                  length_tol=ports.length_tolerance)
    expected, _ = plan_part_with_friction(outline[:, 0], outline[:, 1], friction=0.1, **kwargs)
    frictionless, _ = plan_part_with_friction(outline[:, 0], outline[:, 1], **kwargs)
    assert planned == expected.plan.gripper_angles != frictionless.plan.gripper_angles
    reports = Feeder(ports, FeedSettings(mode=POSE, stations=2, catalogue=PARTS)).run(18)
    assert [r.part_id for r in reports] == list(range(18))
    refused = [r for r in reports if r.true_name == 'square' and r.outcome == 'rejected']
    for r in refused:
        assert r.reason == 'unplannable' and 'under jaw friction at mu = 0.1' in r.message
    failures = [(r.true_name, r.reason, r.message) for r in reports
                if r.outcome != 'delivered' and r not in refused]
    assert len(failures) <= 1, failures
    assert all(r.reason for r in reports if r.outcome == 'rejected')
