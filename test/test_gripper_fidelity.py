"""Fidelity over DDS, the way a user drives the cell: place, plan, execute, compare.

Parts a user might send: random convex and non-convex parts, regular 3- to 24-gons and
near-degenerate parts (slivers, nearly parallel edges, nearly collinear vertices), each drawn in
a frame of its own (a random rotation and an offset of up to 5 cm, coordinates rounded to
float32 as ``geometry_msgs/Point32`` carries them).  Each part is planned once through
``/plan_orientation`` with the gripper's own ``angular_accuracy`` as ``angular_tolerance`` (read
through the gripper's parameter service), then placed at several random poses through
``/gripper/place_part``, where ``/gripper/part_pose`` must read back the pose asked for, and the
plan is run through ``/gripper/execute_plan``; physics alone decides every squeeze.  The final
orientation relative to the last gripper angle, modulo the period, must be within 1 degree of
the plan's prediction and the last jaw width within 0.5% of its final width (Goldberg 1993;
Rao 1993, Sec. 3.1.1) on at least 99% of the trials.

Where the shortest plan (``angular_tolerance`` 0) has smaller margins than the gripper's
accuracy, it is run too, for the table only: the printed table gives the agreement as a function
of the plan's smallest step margin.
"""

from __future__ import annotations

import collections
import math

import numpy as np
import pytest

from orienter_nodes.geometry.shapes import random_convex_polygon, regular_polygon
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.nodes.conversions import part_msg
from orienter_nodes.orchestrator.ros_client import (
    action_client, call_service, get_parameter, run_action, service_client)
from orienter_nodes.orchestrator.scenarios.gripper import orientation_check
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.sim import GripperConfig
from sim_trials import random_part
from support import PartPoseReader, star_polygon

pytestmark = [pytest.mark.ros, pytest.mark.slow]

NODES = (NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                  ready_services=('/plan_orientation',)),
         NodeSpec('gripper', 'orienter_nodes.nodes.gripper_node', 'config/gripper.yaml',
                  ros_args=('-p', 'real_time:=false'),
                  ready_services=('/gripper/place_part',),
                  ready_actions=('/gripper/execute_plan',)))

SEED = 20261224
POSES_PER_PART = 3
FAMILY_SIZES = {'convex': 16, 'non-convex': 12, 'regular': 22, 'sliver': 8,
                'nearly parallel': 8, 'nearly collinear': 8}
"""Parts per family (the regular family is one k-gon for each k = 3 ... 24)."""
ANGLE_TOL = math.radians(1.0)
WIDTH_RTOL = 0.005
REQUIRED_RATE = 0.99
POSITION_TOL = 1e-4                     # m: part_pose reads back the placed pose
POSE_ANGLE_TOL = math.radians(0.1)
DRAWING_OFFSET = 0.05                   # m: farthest a part's own frame puts it from its origin
START_OFFSET = 0.003                    # m: farthest a placement is from the gripper centre
PLANNED = 'the gripper accuracy'
SHORTEST = 'tolerance 0 (table only)'
"""The two ways a part is planned: with angular_tolerance = the gripper's angular_accuracy
(asserted), and the shortest plan where its margins are smaller (reported only)."""
MARGIN_BINS = (0.0, 0.5, 1.0, 2.0, 5.0, 10.0)
"""Lower ends (deg) of the table's rows of smallest step margin; one-squeeze plans are a row of
their own."""


def drawn(outline: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The outline as a drawing might hold it: turned, moved, rounded to float32."""
    theta, direction = rng.uniform(0.0, 2.0 * math.pi, 2)
    c, s = math.cos(theta), math.sin(theta)
    moved = outline @ np.array([[c, s], [-s, c]]) + rng.uniform(0.0, DRAWING_OFFSET) * np.array(
        [math.cos(direction), math.sin(direction)])
    return moved.astype(np.float32).astype(np.float64)


def sliver(rng: np.random.Generator) -> np.ndarray:
    """A thin triangle or parallelogram: 3-6 cm long, 1.5-3 mm thick."""
    length, width = rng.uniform(0.03, 0.06), rng.uniform(0.0015, 0.003)
    apex = rng.uniform(0.2, 0.8) * length
    if rng.random() < 0.5:
        return np.array([(0.0, 0.0), (length, 0.0), (apex, width)])
    return np.array([(0.0, 0.0), (length, 0.0), (length + apex / 4, width), (apex / 4, width)])


def nearly_parallel(rng: np.random.Generator) -> np.ndarray:
    """A trapezoid whose top edge is 1e-6 ... 1e-3 rad off parallel to its base."""
    length, height = rng.uniform(0.02, 0.05), rng.uniform(0.01, 0.03)
    inset = rng.uniform(0.0, 0.3) * length
    tilt = 10.0 ** rng.uniform(-6.0, -3.0)
    top = height + (length - 2 * inset) * math.tan(tilt)
    return np.array([(0.0, 0.0), (length, 0.0), (length - inset, top), (inset, height)])


def nearly_collinear(rng: np.random.Generator) -> np.ndarray:
    """A random convex part with an extra vertex near the middle of each of two edges, 10 nm
    to 10 um off the edge, outward or inward."""
    hull = random_convex_polygon(int(rng.integers(3, 9)), rng, float(rng.uniform(0.012, 0.025)))
    points = list(hull)
    for i in sorted(rng.choice(len(hull), 2, replace=False), reverse=True):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / np.hypot(*edge)      # outward for a CCW hull
        offset = 10.0 ** rng.uniform(-8.0, -5.0) * (1.0 if rng.random() < 0.5 else -1.0)
        points.insert(i + 1, a + rng.uniform(0.3, 0.7) * edge + offset * normal)
    return np.array(points)


def parts(rng: np.random.Generator, config: GripperConfig):
    """(family, name, outline in its drawing frame) for every part of the test."""
    makers = {
        'convex': lambda i: random_part(rng, config),
        'non-convex': lambda i: star_polygon(rng, int(rng.integers(5, 11)), 0.4)
        * rng.uniform(0.012, 0.025),
        'regular': lambda i: regular_polygon(3 + i, rng.uniform(0.008, 0.025)),
        'sliver': lambda i: sliver(rng),
        'nearly parallel': lambda i: nearly_parallel(rng),
        'nearly collinear': lambda i: nearly_collinear(rng),
    }
    for family, count in FAMILY_SIZES.items():
        for i in range(count):
            yield family, f'{family} {i}', drawn(makers[family](i), rng)


def smallest_margin(margins) -> float:
    """The plan's smallest finite step margin (rad); inf for a one-squeeze plan."""
    return min((m for m in margins if math.isfinite(m)), default=math.inf)


def margin_row(margin: float) -> str:
    if math.isinf(margin):
        return 'one squeeze'
    low = max(b for b in MARGIN_BINS if math.degrees(margin) >= b)
    higher = [b for b in MARGIN_BINS if b > low]
    return f'{low:g}-{higher[0]:g} deg' if higher else f'>= {low:g} deg'


class Cell:
    """The test's clients of the planner and the gripper."""

    def __init__(self, ros_node) -> None:
        from orienter_interfaces.action import ExecutePlan
        from orienter_interfaces.srv import PlacePart, PlanOrientation
        self.node = ros_node
        self.planner = service_client(ros_node, PlanOrientation, '/plan_orientation')
        self.place_client = service_client(ros_node, PlacePart, '/gripper/place_part')
        self.action = action_client(ros_node, ExecutePlan, '/gripper/execute_plan')
        self.poses = PartPoseReader(ros_node)

    def plan(self, name, outline, tolerance):
        from orienter_interfaces.srv import PlanOrientation
        return call_service(self.node, self.planner, PlanOrientation.Request(
            part=part_msg(name, outline), angular_tolerance=tolerance), timeout=30.0)

    def place(self, name, outline, pose):
        """Place the part; (success message or refusal, pose read back or None)."""
        from geometry_msgs.msg import Pose2D
        from orienter_interfaces.srv import PlacePart
        response = call_service(self.node, self.place_client, PlacePart.Request(
            part=part_msg(name, outline), pose=Pose2D(x=pose[0], y=pose[1], theta=pose[2])))
        return response, (self.poses.current() if response.success else None)

    def execute(self, plan):
        from orienter_interfaces.action import ExecutePlan
        goal = ExecutePlan.Goal(gripper_angles=list(plan.gripper_angles),
                                action=ExecutePlan.Goal.ACTION_SQUEEZE)
        return run_action(self.node, self.action, goal, timeout=120.0)


@pytest.fixture(scope='module')
def cell(ros_node, start_nodes):
    nodes = start_nodes(*NODES, timeout=60.0)
    clients = Cell(ros_node)
    yield clients
    clients.poses.close()
    nodes.check()


def pose_error(reported, asked) -> tuple[float, float]:
    """(position error m, angle error rad) of a read-back pose."""
    return (math.hypot(reported.x - asked[0], reported.y - asked[1]),
            abs(math.remainder(reported.theta - asked[2], 2.0 * math.pi)))


def run_trial(cell, name, outline, plan, pose):
    """One placement and execution; (placement error or None, outcome dict)."""
    placed, reported = cell.place(name, outline, pose)
    assert placed.success, f'{name}: place_part refused a part within its limits: ' \
                           f'{placed.message}'
    assert reported is not None, f'{name}: no /gripper/part_pose after the place'
    accepted, result = cell.execute(plan)
    assert accepted, f'{name}: execute_plan rejected the goal'
    outcome = {'ok': False, 'angle': math.inf, 'width': math.inf, 'why': result.message}
    if result.success:
        _, _, angle = orientation_check(result.final_pose.theta, plan.gripper_angles[-1],
                                        plan.final_orientations, plan.period)
        width = abs(result.measured_widths[-1] - plan.final_width) / plan.final_width
        outcome.update(ok=angle <= ANGLE_TOL and width <= WIDTH_RTOL, angle=angle, width=width,
                       why=f'off {math.degrees(angle):.3f} deg, width {width:.2%}')
    return pose_error(reported, pose), outcome


def print_tables(trials) -> None:
    """Agreement by family and by the plan's smallest step margin."""
    for title, key in (('family', 'family'), ('smallest step margin', 'row')):
        rows = collections.defaultdict(list)
        for t in trials:
            rows[(t['tolerance'], t[key])].append(t)
        print(f'\nagreement by {title} (orientation within 1 deg and last width within 0.5%)')
        print(f'| planned with | {title} | trials | agree | worst angle (deg) | worst width |')
        print('|---|---|---|---|---|---|')
        for (tolerance, row), group in sorted(rows.items(), key=lambda kv: (
                kv[0][0] != PLANNED, kv[1][0]['margin'] if key == 'row' else 0, kv[0][1])):
            ok = sum(t['ok'] for t in group)
            print(f'| {tolerance} | {row} | {len(group)} | '
                  f'{ok / len(group):.1%} | {max(math.degrees(t["angle"]) for t in group):.3f} '
                  f'| {max(t["width"] for t in group):.2e} |')


def test_plans_run_on_the_gripper_end_where_they_say(ros_node, cell):
    accuracy = get_parameter(ros_node, '/gripper', 'angular_accuracy')
    config = GripperConfig()
    rng = np.random.default_rng(SEED)
    trials, refused, placements, failures = [], [], [], []
    for family, name, outline in list(parts(rng, config)):
        plan = cell.plan(name, outline, accuracy)
        if not plan.success:
            refused.append(f'{name}: {plan.message}')
            continue
        plans = [(PLANNED, plan)]
        shortest = cell.plan(name, outline, 0.0)
        assert shortest.success, f'{name}: {shortest.message}'
        if smallest_margin(shortest.step_margins) < accuracy:
            plans.append((SHORTEST, shortest))
        for _ in range(POSES_PER_PART):
            psi = float(rng.uniform(0.0, 2.0 * math.pi))
            x, y, _ = centred_pose(outline, psi)
            pose = (x + rng.uniform(-START_OFFSET, START_OFFSET),
                    y + rng.uniform(-START_OFFSET, START_OFFSET), psi)
            for tolerance, p in plans:
                placement, outcome = run_trial(cell, name, outline, p, pose)
                placements.append((name, *placement))
                margin = smallest_margin(p.step_margins)
                trials.append({'family': family, 'tolerance': tolerance, 'margin': margin,
                               'row': margin_row(margin), **outcome})
                if tolerance == PLANNED and not outcome['ok']:
                    failures.append(f"{name} at {pose}: {outcome['why']}")
    print_tables(trials)
    planned = [t for t in trials if t['tolerance'] == PLANNED]
    rate = sum(t['ok'] for t in planned) / len(planned)
    print(f'\n{len(planned)} trials planned with the gripper accuracy '
          f'{math.degrees(accuracy):.3f} deg: {rate:.1%} agree; refused parts: {len(refused)}')
    print('\n'.join(failures + refused))
    worst_position = max(p[1] for p in placements)
    worst_angle = max(p[2] for p in placements)
    assert worst_position <= POSITION_TOL and worst_angle <= POSE_ANGLE_TOL, (
        worst_position, math.degrees(worst_angle))
    assert len(refused) <= 0.05 * sum(FAMILY_SIZES.values()), refused
    assert rate >= REQUIRED_RATE, failures
