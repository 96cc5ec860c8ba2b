"""Integration: ``/plan_registration_mark`` on the planner node, called over DDS.

The dissertation's four-pose experiment (Rao 1993, Sec. 3.6.6) through the service, a two-axis
grasp request checked against the App. B model and a grid search, and refusals with reasons after
which the node still answers.
"""

import math

import numpy as np
import pytest

from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.planning.two_axis import grasp_two_axis

pytestmark = pytest.mark.ros

# The dissertation's examples are unit-free (the square [0, 10]^2 of Fig. 3.33), so the planner
# takes parts of up to 100 m here instead of what a gripper holds (max_part_size, 0.5 m).
PLANNER = NodeSpec('planner', 'orienter_nodes.nodes.planner_node', 'config/planner.yaml',
                   ros_args=('-p', 'max_part_size:=100.0'),
                   ready_services=('/plan_registration_mark',))
# Rao 1993, Sec. 3.6.6: (X, Y, theta), T p = R(theta) p + (X, Y); the part is the square
# [0, 10]^2 of Fig. 3.33 (units taken as metres here).
T1234 = [(0.5, 0.5, 0.0), (-0.5, 0.5, math.pi / 2), (-0.25, -11.0, math.pi / 4 - math.pi / 36),
         (-2.0, 25.0, math.pi)]
SQUARE_10 = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
SQUARE_1 = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
L_SHAPE = [(0.0, 0.0), (0.04, 0.0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0.0, 0.03)]
# geometry_msgs/Polygon carries float32 points: what the service sees of L_SHAPE, and how far
# (m) a separation may move when the outline is rounded to float32.
L_SHAPE_F32 = np.asarray(L_SHAPE, dtype=np.float32).astype(float)
FLOAT32_TOL = 1e-8


def images(poses, point):
    """T_i p computed here from the pose definition (not by the code under test)."""
    return np.array([(x + math.cos(t) * point[0] - math.sin(t) * point[1],
                      y + math.sin(t) * point[0] + math.cos(t) * point[1]) for x, y, t in poses])


def min_gap(poses, point):
    img = images(poses, point)
    i, j = np.triu_indices(len(img), 1)
    return float(np.hypot(*(img[i] - img[j]).T).min())


def inside(point, polygon, tol=1e-9):
    """Point in (or on) a convex CCW polygon."""
    p = np.asarray(polygon, dtype=float)
    e = np.roll(p, -1, axis=0) - p
    w = np.asarray(point) - p
    return bool(np.all(e[:, 0] * w[:, 1] - e[:, 1] * w[:, 0] >= -tol))


@pytest.fixture(scope='module')
def plan(ros_node, start_nodes):
    from orienter_interfaces.srv import PlanRegistrationMark
    cell = start_nodes(PLANNER)
    client = ros_node.create_client(PlanRegistrationMark, '/plan_registration_mark')

    def call(outline, poses=None, centre=(0.0, 0.0), **fields):
        from geometry_msgs.msg import Point, Pose2D
        from orienter_nodes.nodes.conversions import part_msg
        request = PlanRegistrationMark.Request(part=part_msg('p', np.zeros((0, 2))), **fields)
        from geometry_msgs.msg import Point32
        request.part.outline.points = [Point32(x=float(x), y=float(y)) for x, y in outline]
        request.poses = [Pose2D(x=float(x), y=float(y), theta=float(t))
                         for x, y, t in (poses or [])]
        request.gripper_centre = Point(x=float(centre[0]), y=float(centre[1]))
        return call_service(ros_node, client, request, timeout=20.0)

    call.cell = cell
    return call


def test_e18_four_poses_mark_beats_the_printed_one(plan):
    response = plan(SQUARE_10, T1234)
    assert response.success, response.message
    mark = (response.mark.x, response.mark.y)
    assert inside(mark, SQUARE_10)
    # Sec. 3.6.6: M(0, 0) = 1 and M(6.15, 6.83) ~ 126.4 (squared distances).
    assert min_gap(T1234, (0.0, 0.0)) ** 2 == pytest.approx(1.0)
    printed = min_gap(T1234, (6.15, 6.83))
    assert printed ** 2 == pytest.approx(126.4, abs=0.05)
    assert response.min_separation >= printed
    assert response.min_separation == pytest.approx(min_gap(T1234, mark), rel=1e-9)
    assert response.admissible and len(response.pose_fractions) == 0
    assert np.array([(p.x, p.y) for p in response.mark_images]) == pytest.approx(
        images(T1234, mark))
    pairs = list(zip(response.closest_pairs[0::2], response.closest_pairs[1::2]))
    img = images(T1234, mark)
    assert pairs and all(math.dist(img[i], img[j]) == pytest.approx(response.min_separation)
                         for i, j in pairs)
    assert response.admissible_fraction == pytest.approx(1.0, abs=0.02)   # M > 0 almost all over
    assert response.admissible_area == pytest.approx(100.0 * response.admissible_fraction)


def test_two_axis_grasp_poses_and_mark(plan):
    beta, alpha, centre = 0.3, math.pi / 2, (0.002, -0.001)
    response = plan(L_SHAPE, gripper_angle=beta, axis_angle=alpha, centre=centre,
                    sensor_accuracy=0.005)
    assert response.success, response.message
    poses = np.array([(p.x, p.y, p.theta) for p in response.poses])
    n = len(L_SHAPE)
    assert 2 <= len(poses) <= 4 * n                      # App. B pose bound
    assert sum(response.pose_fractions) == pytest.approx(1.0)
    # Every grasp from a fine sweep of starts ends in one of the returned poses.
    finals = grasp_two_axis(L_SHAPE_F32, np.linspace(0, 2 * math.pi, 721), beta, alpha,
                            centre=centre)
    d = np.hypot(finals[:, None, 0] - poses[None, :, 0], finals[:, None, 1] - poses[None, :, 1])
    dt = np.abs(np.angle(np.exp(1j * (finals[:, None, 2] - poses[None, :, 2]))))
    assert np.all(((d < 1e-9) & (dt < 1e-9)).any(axis=1))
    # The mark is at least as good as any point of a dense grid over the part.
    mark = (response.mark.x, response.mark.y)
    assert response.min_separation == pytest.approx(min_gap(poses, mark), rel=1e-9)
    xs, ys = np.meshgrid(np.linspace(0, 0.04, 81), np.linspace(0, 0.03, 61))
    grid = [(x, y) for x, y in zip(xs.ravel(), ys.ravel()) if x <= 0.01 or y <= 0.01]
    assert response.min_separation >= max(min_gap(poses, g) for g in grid) - FLOAT32_TOL
    assert response.admissible == (response.min_separation > 0.005)
    assert 0.0 < response.admissible_fraction <= 1.0


def test_mark_radius_keeps_the_printed_mark_on_the_part(plan):
    """With mark_radius r the centre stays r from every edge (here: the two-axis L grasp)."""
    radius = 0.002
    request = {'gripper_angle': 0.3, 'axis_angle': math.pi / 2}
    point_mark = plan(L_SHAPE, **request)
    printed = plan(L_SHAPE, mark_radius=radius, **request)
    assert point_mark.success and printed.success, printed.message
    mark = np.array([printed.mark.x, printed.mark.y])
    poly = np.asarray(L_SHAPE)
    a, b = poly, np.roll(poly, -1, axis=0)
    t = np.clip(((mark - a) * (b - a)).sum(axis=1) / ((b - a) ** 2).sum(axis=1), 0, 1)
    clearance = np.hypot(*(a + t[:, None] * (b - a) - mark).T).min()
    assert clearance >= radius - 1e-9
    assert (mark[0] <= 0.01 or mark[1] <= 0.01) and mark.min() > 0        # inside the L
    assert printed.min_separation <= point_mark.min_separation
    poses = [(p.x, p.y, p.theta) for p in printed.poses]
    assert printed.min_separation == pytest.approx(min_gap(poses, mark), rel=1e-9)


@pytest.mark.parametrize('outline, poses, fields, reason', [
    (SQUARE_10, T1234, {'mark_radius': -0.1}, 'mark_radius'),
    (SQUARE_1, T1234, {'mark_radius': 0.9}, 'does not fit'),
    ([], T1234, {}, 'at least 3'),
    ([(0, 0), (1, 1), (1, 0), (0, 1)], T1234, {}, 'crosses itself'),
    ([(0, 0), (float('nan'), 0), (0, 1)], T1234, {}, 'nan'),
    (SQUARE_10, [(0, 0, 0), (float('inf'), 0, 1)], {}, 'poses[1]'),
    (SQUARE_10, [(0, 0, 0)], {}, 'at least 2 poses'),
    (SQUARE_10, [(0, 0, 0), (0, 0, 0)], {}, 'same'),
    (SQUARE_10, [(0.1 * i, 0, 0.2 * i) for i in range(17)], {}, '16'),
    (SQUARE_10, T1234, {'sensor_accuracy': -0.1}, 'sensor_accuracy'),
    (SQUARE_10, T1234, {'sensor_accuracy': float('nan')}, 'sensor_accuracy'),
    (SQUARE_10, T1234, {'sensor_accuracy': 5.0}, 'sensor_accuracy'),
    (L_SHAPE, None, {'axis_angle': 0.0}, 'parallel'),
    (L_SHAPE, None, {'gripper_angle': float('nan')}, 'gripper_angle'),
    ([(0.01 * math.cos(t), 0.01 * math.sin(t)) for t in np.linspace(0, 6.28, 201)], T1234, {},
     '200'),
])
def test_bad_requests_are_refused_with_a_reason(plan, outline, poses, fields, reason):
    response = plan(outline, poses, **fields)
    assert not response.success
    assert reason.lower() in response.message.lower(), response.message
    assert plan(SQUARE_10, T1234[:3]).success          # the node still answers
    plan.cell.check()
