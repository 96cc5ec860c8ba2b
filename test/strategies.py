"""Hostile-input fuzzing of the cell's interfaces: request strategies and answer oracles.

Not a test module: ``test_fuzz_nodes`` and ``test_hostile_reproducers`` import it (pytest puts
``test/`` on the path), and so may any other test.  Everything here speaks the interfaces only
(``orienter_interfaces`` and ``geometry_msgs`` messages, the nodes' ROS parameters); nothing
imports a node or a core module, so the suite keeps working while those move.

Strategies draw one request (or action goal) message per example, mixing three kinds:

* valid: what the cell's own clients send (parts of 1-6 cm, angles of a few radians, ...);
* near-valid: what a careless but honest client sends: outlines in millimetres by mistake,
  duplicate points, exactly collinear outlines and ones that float32 rounding makes barely
  non-collinear, slivers 1e-9 m wide, parts far off the origin, poses out of reach, angles of
  1e17, unknown or empty enum strings (``''`` means the default: squeeze, suboptimal, ...);
* hostile: NaN, +-inf, 1e+-300 and subnormals in any field, empty strings and arrays, huge
  counts (bounded so that the test process stays small: 10^6 points at most, and rarely).

Oracles judge an answer without a core module: a refusal must give a reason a person can act
on (``assert_clean_refusal``); an answer must be internally consistent and physically possible
(``check_*``), as far as that is cheap to check from the message alone.
"""

from __future__ import annotations

import math
import re

from geometry_msgs.msg import Point, Point32, Polygon, Pose2D
from hypothesis import strategies as st
import numpy as np
from orienter_interfaces.action import ExecutePlan, Reconfigure, RecognizePart
from orienter_interfaces.msg import HexCell, PartShape
from orienter_interfaces.srv import (
    CapturePose, CheckAdmissible, CheckCatalogue, GraspTwoAxis, PlacePart, PlanOrientation,
    PlanRecognition, PlanRegistrationMark, SetRegistrationMark)

TWO_PI = 2 * math.pi

# ----------------------------------------------------------------------------- known parts
#: Parts of the cell's default set (config/cell.yaml), metres, part frame.
SQUARE = ((0.0, 0.0), (0.02, 0.0), (0.02, 0.02), (0.0, 0.02))          # 20 mm square
RECT = ((0.0, 0.0), (0.04, 0.0), (0.04, 0.02), (0.0, 0.02))            # 40 x 20 mm
TRIANGLE_345 = ((0.0, 0.0), (0.04, 0.0), (0.0, 0.03))
L_SHAPE = ((0.0, 0.0), (0.04, 0.0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03), (0.0, 0.03))
TRAPEZOID = ((0.0, 0.0), (0.04, 0.0), (0.03, 0.02), (0.01, 0.02))
CATALOGUE = {'square': SQUARE, 'rect': RECT, 'triangle_345': TRIANGLE_345, 'l_shape': L_SHAPE,
             'trapezoid': TRAPEZOID}
#: Collinear points that float32 rounding (geometry_msgs/Point32) makes barely non-collinear.
FLOAT32_COLLINEAR = ((0.0, 0.0), (0.1, 0.07), (0.3, 0.21), (0.2, 0.14))

#: The swarm scenario's default 12-module goal (a random goal, seed 21) in the canonical frame of
#: Walter-Welch-Amato, Sec. V (chain (0,0)..(0,11), touching cell (0,0)), and the substrate path
#: hex_world finds for it.
DEFAULT_GOAL = ((0, 0), (0, -1), (1, -1), (2, -2), (2, -3), (3, -2), (3, -1), (4, -4), (4, -3),
                (4, -2), (5, -4), (6, -4))
DEFAULT_GOAL_PATH = ((0, 1), (0, 0), (1, -1), (2, -2), (3, -2), (4, -3), (5, -4), (6, -4))
#: Axial offsets of the six lattice directions NE, N, NW, SW, S, SE.
HEX_DIRECTIONS = ((1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1))
INT32 = (-2 ** 31, 2 ** 31 - 1)
UINT32_MAX = 2 ** 32 - 1

#: Floats that break careless arithmetic: non-finite, overflowing when squared or summed,
#: subnormal, too large for float32 (inf on the wire of a Point32), angles beyond float
#: resolution.
HOSTILE_FLOATS = (math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, -1e-300, 1e305, 1e30,
                  -1e30, 1e17, -1e17, 5e-324, -0.0, 3.4028235e38, 1e39, 1.7976931348623157e308)
#: Counts of outline points beyond the nodes' limits (512 gripper, 1000 camera, 10^4 per
#: recognition part, 10^5 planner); the largest is drawn rarely.
HUGE_COUNTS = (513, 1_001, 10_001, 100_001, 1_000_000)


# ----------------------------------------------------------------------------- messages
def polygon(points, z: float = 0.0) -> Polygon:
    """``geometry_msgs/Polygon`` from (x, y) pairs or an (n, 2) array, metres."""
    return Polygon(points=[Point32(x=float(x), y=float(y), z=z) for x, y in points])


def part_shape(name: str, points, z: float = 0.0) -> PartShape:
    """``orienter_interfaces/PartShape`` from a name and an outline (metres, part frame)."""
    return PartShape(name=name, outline=polygon(points, z))


def pose2d(x: float, y: float, theta: float) -> Pose2D:
    return Pose2D(x=float(x), y=float(y), theta=float(theta))


def cells(pairs) -> list[HexCell]:
    """``HexCell[]`` from (x, y) lattice indices."""
    return [HexCell(x=int(x), y=int(y)) for x, y in pairs]


def outline_of(shape: PartShape) -> np.ndarray:
    """The outline as the node receives it: (n, 2), float32-rounded as Point32 carries it."""
    pts = shape.outline.points
    with np.errstate(over='ignore'):            # beyond float32: inf, as on the wire
        return np.array([(p.x, p.y) for p in pts], dtype=np.float32).reshape(-1, 2).astype(float)


def extent_outline(shape: PartShape) -> np.ndarray:
    """Points whose extent bounds the part's: ``outline_of`` for a polygon, and for a part with
    arcs (non-zero bulges the cell accepted) points along its arcs too, every 0.5 deg."""
    outline = outline_of(shape)
    if not any(b != 0.0 for b in shape.bulges):
        return outline
    from orienter_nodes.geometry.gp_part import GPPart
    return GPPart.from_bulges(outline, list(shape.bulges)).sample(720)


def diameter_bound(points: np.ndarray) -> float:
    """An upper bound of the largest distance between two points (m), at most 0.03 % above it:
    the widest of 64 projections, over cos(pi / 128) (the true diameter's direction is at most
    pi / 128 from one of them); 0 for fewer than two points."""
    if len(points) < 2:
        return 0.0
    a = np.linspace(0, math.pi, 64, endpoint=False)
    widths = np.ptp(points @ np.stack([np.cos(a), np.sin(a)]), axis=0)
    return float(widths.max()) / math.cos(math.pi / 128)


# ----------------------------------------------------------------------------- mixing
def weighted(*pairs):
    """One of the strategies, drawn with the given integer weights (shrinks to the first)."""
    choices = [strategy for weight, strategy in pairs for _ in range(weight)]
    return st.sampled_from(choices).flatmap(lambda strategy: strategy)


def hostile_floats():
    return st.sampled_from(HOSTILE_FLOATS) | st.floats()


def reals(low: float, high: float, near=(), valid_weight: int = 4):
    """Mostly a float in [low, high]; else one of ``near`` or a hostile float."""
    near_values = st.sampled_from(tuple(near)) if near else hostile_floats()
    return weighted((valid_weight, st.floats(low, high)), (1, near_values), (1, hostile_floats()))


def angles():
    """Gripper or part angle, rad: mostly a few turns, else multiples of pi, 1e17, NaN, ..."""
    return reals(-TWO_PI, TWO_PI, near=(0.0, math.pi, -math.pi, TWO_PI, 100.0, 1e6, 1e17, 1e30))


def names():
    return weighted((6, st.sampled_from(('part', 'p', 'square', 'l_shape'))),
                    (1, st.just('')),
                    (1, st.text(st.characters(blacklist_categories=('Cs',),
                                              blacklist_characters='\x00'), max_size=12)),
                    (1, st.just('x' * 10_000)))


def enum(valid: str, *others: str):
    """An enum string: mostly ``valid``, else ``''`` (the default), other values, junk."""
    return weighted((6, st.just(valid)),
                    (2, st.sampled_from(('',) + others)),
                    (1, st.sampled_from((valid.upper(), ' ' + valid, valid + '\n', 'throw',
                                         'é', valid * 100))))


# ----------------------------------------------------------------------------- outlines
@st.composite
def convex_outlines(draw, vertices=(3, 12), radius=(0.008, 0.03)):
    """A jittered regular polygon around a point near the origin, metres (convex or slightly
    star-shaped: the nodes use the hull)."""
    n = draw(st.integers(*vertices))
    r = draw(st.floats(*radius))
    jitter = draw(st.lists(st.floats(-0.35, 0.35), min_size=n, max_size=n))
    radial = draw(st.lists(st.floats(0.8, 1.0), min_size=n, max_size=n))
    cx, cy = draw(st.floats(-0.005, 0.005)), draw(st.floats(-0.005, 0.005))
    t = (np.arange(n) + np.asarray(jitter)) * TWO_PI / n
    rr = r * np.asarray(radial)
    return np.stack([cx + rr * np.cos(t), cy + rr * np.sin(t)], axis=1)


def valid_outlines():
    return weighted((3, convex_outlines()), (1, st.sampled_from(tuple(CATALOGUE.values()))
                                             .map(np.asarray)))


@st.composite
def rotated(draw, points):
    a = draw(st.floats(0, TWO_PI))
    c, s = math.cos(a), math.sin(a)
    return np.asarray(points, dtype=float) @ np.array([[c, s], [-s, c]])


@st.composite
def slivers(draw):
    """A rectangle 1-5 cm long and 1e-9..1e-4 m wide, at any angle."""
    length = draw(st.floats(0.01, 0.05))
    width = draw(st.sampled_from((1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4)))
    return draw(rotated([(0, 0), (length, 0), (length, width), (0, width)]))


@st.composite
def collinear_outlines(draw):
    """Points on one line: exactly, or as float32 rounding leaves the cell's example."""
    if draw(st.booleans()):
        scale = draw(st.sampled_from((1.0, 0.1, 0.3, 3.0)))
        return np.asarray(FLOAT32_COLLINEAR) * scale
    n = draw(st.integers(3, 8))
    a = draw(st.floats(0, TWO_PI))
    steps = np.sort(np.asarray(draw(st.lists(st.floats(0, 0.05), min_size=n, max_size=n))))
    return np.stack([steps * math.cos(a), steps * math.sin(a)], axis=1)


@st.composite
def near_valid_outlines(draw):
    """What an honest client gets wrong."""
    base = draw(valid_outlines())
    kind = draw(st.sampled_from(('millimetres', 'duplicates', 'all_equal', 'collinear',
                                 'sliver', 'tiny', 'huge', 'far', 'few', 'bow_tie', 'many',
                                 'reversed')))
    if kind == 'millimetres':
        return base * 1000.0
    if kind == 'duplicates':
        return np.repeat(base, draw(st.integers(2, 4)), axis=0)
    if kind == 'all_equal':
        return np.repeat(base[:1], draw(st.integers(3, 6)), axis=0)
    if kind == 'collinear':
        return draw(collinear_outlines())
    if kind == 'sliver':
        return draw(slivers())
    if kind == 'tiny':
        return base * draw(st.sampled_from((1e-3, 1e-5, 1e-7)))
    if kind == 'huge':
        return base * draw(st.sampled_from((10.0, 100.0, 1e4)))
    if kind == 'far':
        offset = draw(st.sampled_from((1.0, 1000.0, -1000.0, 1e5)))
        return base + np.array([offset, draw(st.sampled_from((0.0, offset)))])
    if kind == 'few':
        return base[:draw(st.integers(0, 2))]
    if kind == 'bow_tie':
        return np.array([(0, 0), (0.03, 0.02), (0.03, 0), (0, 0.02)], dtype=float)
    if kind == 'many':
        n = draw(st.integers(100, 2_000))
        t = np.linspace(0, TWO_PI, n, endpoint=False)
        return 0.02 * np.stack([np.cos(t), np.sin(t)], axis=1)
    return base[::-1]


@st.composite
def hostile_outlines(draw):
    """Non-finite or overflowing coordinates, and (rarely) huge point counts."""
    kind = draw(weighted((6, st.just('value')), (1, st.just('huge_count'))))
    if kind == 'huge_count':
        n = draw(weighted((8, st.sampled_from(HUGE_COUNTS[:-1])), (1, st.just(HUGE_COUNTS[-1]))))
        rng = np.random.default_rng(draw(st.integers(0, 2 ** 32 - 1)))
        return rng.normal(scale=0.01, size=(n, 2))
    base = np.array(draw(valid_outlines()), dtype=float)
    bad = draw(hostile_floats())
    i, j = draw(st.integers(0, len(base) - 1)), draw(st.integers(0, 1))
    if draw(st.booleans()):
        base[i, j] = bad
    else:
        base[:, j] = bad
    return base


def outlines(valid_weight: int = 4):
    return weighted((valid_weight, valid_outlines()), (2, near_valid_outlines()),
                    (1, hostile_outlines()))


def z_values():
    return weighted((9, st.just(0.0)), (1, hostile_floats()))


@st.composite
def part_shapes(draw, valid_weight: int = 4):
    shape = part_shape(draw(names()), draw(outlines(valid_weight)), z=draw(z_values()))
    shape.bulges = draw(bulge_lists(len(shape.outline.points)))
    return shape


def bulge_lists(n: int):
    """Bulges for an outline of n points: mostly none (a polygon), else one arc-ish number per
    point (DXF convention), else hostile (wrong count, NaN, inf, huge)."""
    if n > 1000:                                # huge outlines: one bulge repeated
        per_point = reals(-0.6, 0.6, near=(0.0, 1.0)).map(lambda b: [b] * n)
    else:
        per_point = st.lists(reals(-0.6, 0.6, near=(0.0, 1.0, -1.0, 1e3)), min_size=n,
                             max_size=n)
    return weighted((6, st.just([])), (2, per_point),
                    (1, st.lists(hostile_floats(), min_size=0, max_size=min(n, 1000) + 2)))


# ----------------------------------------------------------------------------- poses
@st.composite
def poses(draw, reach: float = 0.02):
    """A Pose2D: mostly within ``reach`` m of the origin, else out of reach or hostile."""
    x = draw(reals(-reach, reach, near=(0.15, -0.5, 1.0, 1000.0, 1e-300)))
    y = draw(reals(-reach, reach, near=(0.15, -0.5, 1.0, 1000.0, 1e-300)))
    return pose2d(x, y, draw(angles()))


def pose_lists(max_valid: int = 6):
    """Known poses: a few (usually distinct), none, one repeated, or too many."""
    return weighted((5, st.lists(poses(0.05), min_size=1, max_size=max_valid)),
                    (1, st.just([])),
                    (1, poses(0.05).map(lambda p: [p, p])),
                    (1, st.integers(17, 70).map(lambda k: [pose2d(0.001 * i, 0.0, 0.1 * i)
                                                          for i in range(k)])))


# ----------------------------------------------------------------------------- planner
@st.composite
def plan_orientation_requests(draw):
    return PlanOrientation.Request(
        part=draw(part_shapes()),
        action=draw(enum('squeeze', 'push_grasp')),
        angular_tolerance=draw(reals(0.0, 0.3, near=(0.0, -0.1, 0.5, 0.6, 3.0, 1e-12))))


def recognition_parts():
    """Candidate parts: 1-4 small distinct ones, else duplicates, hostile outlines, none, or one
    more than the recognition_max_parts limit (50)."""
    small = part_shapes_of(convex_outlines(vertices=(3, 8)))
    return weighted(
        (5, st.lists(small, min_size=1, max_size=4, unique_by=lambda p: p.name)),
        (1, st.lists(part_shapes(valid_weight=1), min_size=1, max_size=3)),
        (1, st.just([])),
        (1, small.map(lambda p: [p, p])),
        (1, st.just([part_shape(f'p{i}', TRIANGLE_345) for i in range(51)])))


@st.composite
def part_shapes_of(draw, outline_strategy):
    """PartShape named p0..p9 (so sets of them have distinct names often) from ``outline``."""
    return part_shape(f'p{draw(st.integers(0, 9))}', draw(outline_strategy))


@st.composite
def plan_recognition_requests(draw):
    return PlanRecognition.Request(
        parts=draw(recognition_parts()),
        sensor_tolerance=draw(sensor_tolerances()),
        planner=draw(enum('suboptimal', 'optimal')))


@st.composite
def check_catalogue_requests(draw):
    """A catalogue check: the recognition request's parts (hostile ones, none, duplicates, 51
    copies of one part), tolerances in and out of range."""
    return CheckCatalogue.Request(
        parts=draw(recognition_parts()),
        sensor_tolerance=draw(sensor_tolerances()),
        angular_tolerance=draw(reals(0.0, 0.1, near=(-0.1, 0.5, 1.0, 1e-12))))


def check_catalogue_answer(request, response) -> None:
    """A CheckCatalogue answer: one verdict per part in order, numbers finite (an angle error
    may be inf: any), marks within the parts' reach, groups of the request's parts."""
    names = [p.name for p in request.parts]
    assert [v.part for v in response.verdicts] == names
    for v in response.verdicts:
        assert v.reason
        assert all_finite(v.grasp_quality, v.mark_position.x, v.mark_position.y,
                          v.mark_separation), v
        assert 0 <= v.grasp_quality <= math.pi and v.mark_separation >= 0
        for error in (v.squeeze_max_angle_error, v.push_grasp_max_angle_error):
            assert error >= 0 and not math.isnan(error)
    for group in response.indistinguishable:
        assert len(group.parts) >= 2 and set(group.parts) <= set(names)
    assert response.report.startswith('# ') and response.message


def sensor_tolerances():
    return reals(1e-5, 1e-3, near=(0.0, -1e-4, 0.01, 0.02, 1.0, 1e-12))


@st.composite
def plan_registration_mark_requests(draw):
    outline = draw(weighted((6, valid_outlines()),
                            (1, st.just(np.array([(0.0, 0.0), (0.03, 0.0)]))),   # a rod
                            (2, near_valid_outlines()), (1, hostile_outlines())))
    given = draw(weighted((1, st.just([])), (1, pose_lists())))
    return PlanRegistrationMark.Request(
        part=part_shape(draw(names()), outline),
        poses=given,
        gripper_angle=draw(angles()),
        axis_angle=draw(reals(0.2, math.pi - 0.2,
                              near=(math.pi / 2, 0.0, math.pi, 1e-9, 1e17))),
        gripper_centre=Point(x=draw(reals(-0.01, 0.01, near=(1.0, 1000.0))),
                             y=draw(reals(-0.01, 0.01, near=(1.0, 1000.0))),
                             z=draw(z_values())),
        sensor_accuracy=draw(reals(0.0, 0.002, near=(-1e-3, 1.0, 2.0, 100.0))),
        mark_radius=draw(reals(0.0, 0.002, near=(-1e-3, 0.05, 1.0, 2.0))))


# ----------------------------------------------------------------------------- camera
@st.composite
def set_registration_mark_requests(draw):
    mark = Point(x=draw(reals(-0.01, 0.04, near=(1.0, 1e305, -1e305))),
                 y=draw(reals(-0.01, 0.04, near=(1.0, 1e305, -1e305))),
                 z=draw(z_values()))
    return SetRegistrationMark.Request(mark=mark, poses=draw(pose_lists()))


def capture_pose_requests():
    """CapturePose has no request fields: the hostile part is the state set before it."""
    return st.builds(CapturePose.Request)


# ----------------------------------------------------------------------------- gripper
@st.composite
def place_part_requests(draw):
    return PlacePart.Request(part=draw(part_shapes()), pose=draw(poses()))


@st.composite
def grasp_two_axis_requests(draw):
    return GraspTwoAxis.Request(
        gripper_angle=draw(angles()),
        axis_angle=draw(reals(0.3, math.pi - 0.3, near=(math.pi / 2, 0.0, math.pi, 1e-9,
                                                         1e17, -math.pi / 2))))


def gripper_angle_lists():
    return weighted((6, st.lists(angles(), min_size=1, max_size=5)),
                    (1, st.just([])),
                    (1, st.sampled_from((100, 101, 10_000)).map(
                        lambda n: [0.3 * i for i in range(n)])),
                    (1, st.lists(st.sampled_from((1e17, -1e17, 1e30, 5e-324)), min_size=1,
                                 max_size=3)))


@st.composite
def execute_plan_goals(draw):
    return ExecutePlan.Goal(gripper_angles=draw(gripper_angle_lists()),
                            action=draw(enum('squeeze', 'push_grasp')))


# ----------------------------------------------------------------------------- recognizer
@st.composite
def recognize_part_goals(draw):
    """Candidate sets around the cell's catalogue (so the part in the gripper is often one of
    them), else the hostile sets of ``recognition_parts``."""
    catalogue = st.lists(st.sampled_from(sorted(CATALOGUE)), min_size=1, max_size=3,
                         unique=True).map(lambda ns: [part_shape(n, CATALOGUE[n]) for n in ns])
    parts = draw(weighted((3, catalogue), (2, recognition_parts())))
    return RecognizePart.Goal(parts=parts,
                              sensor_tolerance=draw(reals(5e-5, 1e-3, near=(
                                  0.0, -1e-4, 0.01, 0.02, 1e-12))),
                              planner=draw(enum('suboptimal', 'optimal')))


# ----------------------------------------------------------------------------- swarm
def rotate_cell(cell, turns: int):
    """Rotate a lattice cell by ``turns`` x 60 degrees counter-clockwise about (0, 0)."""
    x, y = cell
    for _ in range(turns % 6):
        x, y = -y, x + y
    return x, y


@st.composite
def grown_goals(draw, sizes=(2, 12)):
    """A connected goal of n cells grown from the touching cell (0, 0), clear of the chain
    (0, 0)..(0, n-1): well-formed, admissible or not."""
    n = draw(st.integers(*sizes))
    goal, taken = [(0, 0)], {(0, y) for y in range(n)}
    while len(goal) < n:
        frontier = sorted({(x + dx, y + dy) for x, y in goal for dx, dy in HEX_DIRECTIONS}
                          - taken)
        cell = draw(st.sampled_from(frontier))
        goal.append(cell)
        taken.add(cell)
    return goal


@st.composite
def placed_goals(draw):
    """(goal, chain): a goal with the canonical chain (chain []), or both moved by a lattice
    rotation and translation (chain listed)."""
    goal = draw(weighted((1, st.just(list(DEFAULT_GOAL))), (3, grown_goals())))
    if draw(st.booleans()):
        return goal, []
    turns, dx, dy = draw(st.integers(0, 5)), draw(st.integers(-20, 20)), draw(st.integers(-20, 20))

    def move(c):
        x, y = rotate_cell(c, turns)
        return x + dx, y + dy
    return [move(c) for c in goal], [move((0, y)) for y in range(len(goal))]


@st.composite
def malformed_goals(draw):
    """(goal, chain) a client gets wrong, or hostile cell values and counts."""
    goal = list(draw(grown_goals()))
    kind = draw(st.sampled_from(('duplicate', 'disconnected', 'overlap', 'empty', 'single',
                                 'extreme', 'beyond_chain', 'short_chain', 'too_many',
                                 'huge')))
    if kind == 'duplicate':
        return goal + [goal[-1]], []
    if kind == 'disconnected':
        return goal + [(40, -40)], []
    if kind == 'overlap':
        return goal + [(0, 2)], []
    if kind == 'empty':
        return [], draw(st.sampled_from(([], [(0, 0), (0, 1)])))
    if kind == 'single':
        return [(0, 0)], []
    if kind == 'extreme':
        return goal + [(draw(st.sampled_from(INT32)), draw(st.sampled_from(INT32)))], []
    if kind == 'beyond_chain':
        return goal[:-1] + [(0, len(goal) + 1)], []
    if kind == 'short_chain':
        return goal, [(0, y) for y in range(len(goal) - 1)]
    if kind == 'too_many':
        return [(x, -y) for x in range(1, 34) for y in range(31)][:1001] + [(0, 0)], []
    return [(x, -y) for x in range(1, 301) for y in range(334)] + [(0, 0)], []


def goals_and_chains():
    return weighted((3, placed_goals()), (2, malformed_goals()))


def module_counts():
    return weighted((6, st.just(0)), (1, st.sampled_from((1, 2, 13, 1001, 100_001,
                                                          UINT32_MAX))))


@st.composite
def check_admissible_requests(draw):
    goal, chain = draw(goals_and_chains())
    return CheckAdmissible.Request(goal=cells(goal), chain=cells(chain), n=draw(module_counts()),
                                   heuristic=draw(heuristics()))


def heuristics():
    return enum('prefer_se', 'prefer_ne', 'balance', 'straight', 'lookahead_balance',
                'lookahead_shortest', 'lookahead_longest')


@st.composite
def reconfigure_goals(draw):
    goal, chain = draw(goals_and_chains())
    return Reconfigure.Goal(goal=cells(goal), chain=cells(chain), heuristic=draw(heuristics()),
                            max_rounds=draw(weighted((6, st.just(0)), (1, st.sampled_from(
                                (1, 3, 50, UINT32_MAX))))))


# ----------------------------------------------------------------------------- oracles
#: A Python exception or traceback leaking into a reason meant for a person.
EXCEPTION_NAME = re.compile(r'Traceback|\b[A-Z][A-Za-z]*(Error|Exception)\b')
NON_FINITE_WORD = re.compile(r'\b(nan|inf)\b', re.IGNORECASE)
#: A reason that names the minimum width (of a part, or the jaws' smallest opening).
MINIMUM_WIDTH = re.compile(r'min(imum)?[ _]?(part[ _])?(jaw[ _])?width', re.IGNORECASE)


def assert_clean_refusal(message: str, request=None) -> None:
    """A refusal's reason: non-empty, not an internal error, no Python exception or traceback;
    and when every number of ``request`` was finite on the wire, no 'nan' / 'inf' the node
    made up itself."""
    assert message.strip(), 'refused without a reason'
    assert 'internal error' not in message.lower(), message
    assert not EXCEPTION_NAME.search(message), message
    if request is not None and wire_finite(request):
        assert not NON_FINITE_WORD.search(message), \
            f'every number of the request was finite, yet the reason says: {message}'


def wire_finite(msg) -> bool:
    """True when every float of ``msg`` is finite as it travels (float32 fields rounded)."""
    with np.errstate(over='ignore'):            # beyond float32: inf, as on the wire
        return _wire_finite(msg)


def _wire_finite(msg) -> bool:
    for name, kind in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        if kind in ('float', 'double'):
            if not math.isfinite(np.float32(value) if kind == 'float' else value):
                return False
        elif kind.startswith(('sequence<float', 'sequence<double', 'float[', 'double[')):
            if not np.all(np.isfinite(np.asarray(value, dtype=np.float32 if kind.startswith(
                    ('sequence<float>', 'float[')) else float))):
                return False
        elif hasattr(value, 'get_fields_and_field_types'):
            if not _wire_finite(value):
                return False
        elif kind.startswith('sequence<') and len(value) and \
                hasattr(value[0], 'get_fields_and_field_types') and not _finite_items(value):
            return False
    return True


def _finite_items(items) -> bool:
    """``wire_finite`` of a message sequence; vectorised for messages of floats only
    (Point32[] of a 10^6-point outline), skipped for messages of integers (HexCell[])."""
    kinds = items[0].get_fields_and_field_types()
    if not any(k in ('float', 'double') or '/' in k or '<' in k for k in kinds.values()):
        return True
    if not all(k in ('float', 'double') for k in kinds.values()):
        return all(_wire_finite(item) for item in items)
    for name, kind in kinds.items():
        column = np.fromiter((getattr(item, name) for item in items), dtype=float,
                             count=len(items))
        if not np.all(np.isfinite(column.astype(np.float32) if kind == 'float' else column)):
            return False
    return True


def all_finite(*values) -> bool:
    return bool(np.all(np.isfinite(np.asarray(
        [float(v) for value in values for v in np.atleast_1d(value)], dtype=float))))


def check_orientation_plan(request, response) -> None:
    """A PlanOrientation answer: a plan of finite angles ending in the orientations of one
    period, with a final width the part can have (at most its diameter); for a part of
    constant width (arcs) no action at all."""
    outline = extent_outline(request.part)
    n = response.plan_length
    curved = any(b != 0.0 for b in request.part.bulges)
    if curved and n == 0:
        assert response.period == 0.0 and not response.final_orientations
        assert 'always oriented' in response.message, response.message
        return
    assert n >= 1 and len(response.gripper_angles) == n == len(response.step_margins)
    assert all_finite(response.gripper_angles, response.final_orientations, response.period,
                      response.final_width)
    assert 0 < response.period <= TWO_PI + 1e-9
    k = len(response.final_orientations)
    assert k >= 1 and abs(k * response.period - TWO_PI) < 1e-6 * k, (k, response.period)
    assert all(0 <= o < TWO_PI + 1e-9 for o in response.final_orientations)
    slack = 1e-4 if curved else 1e-6     # the chords at 0.5 deg lie inside the arcs
    assert 0 < response.final_width <= diameter_bound(outline) * (1 + slack) + 1e-9, \
        (response.final_width, diameter_bound(outline))
    assert math.isinf(response.step_margins[0]) and response.step_margins[0] > 0
    assert all(m >= 0 and math.isfinite(m) for m in response.step_margins[1:])
    points = len(request.part.outline.points)     # arcs add at most one hull feature each
    assert (1 <= response.hull_vertices <= 2 * points if curved
            else 3 <= response.hull_vertices <= points)


def check_recognition_plan(request, response) -> None:
    """A PlanRecognition answer: a tree (every node but the root is the child of a branch)
    whose ranges are sorted and disjoint, widths the parts can have (within the sensor
    tolerance), candidates among the requested parts with orientations within their period."""
    names = {p.name for p in request.parts}
    widest = max(diameter_bound(outline_of(p)) for p in request.parts)
    nodes = response.nodes
    assert nodes, 'success without a tree'
    assert all_finite(response.planning_time) and response.planning_time >= 0
    children = []
    for i, node in enumerate(nodes):
        assert len(node.candidate_parts) == len(node.candidate_orientations) \
            == len(node.candidate_periods) >= 1, i
        assert set(node.candidate_parts) <= names, (i, list(node.candidate_parts))
        for phi, period in zip(node.candidate_orientations, node.candidate_periods):
            assert all_finite(phi, period) and 0 < period <= math.pi + 1e-9, (i, period)
            assert -1e-9 <= phi < period + 1e-9, (i, phi, period)
        if node.is_leaf:
            assert not node.branch_lo and not node.branch_child, i
            continue
        assert all_finite(node.rotate_by, node.margin) and node.margin >= 0, i
        assert -math.pi / 2 - 1e-9 <= node.rotate_by < math.pi / 2 + 1e-9, (i, node.rotate_by)
        lo, hi = np.asarray(node.branch_lo), np.asarray(node.branch_hi)
        assert len(lo) == len(hi) == len(node.branch_child) >= 1, i
        assert all_finite(lo, hi) and np.all(lo < hi) and np.all(hi[:-1] <= lo[1:]), (i, lo, hi)
        assert 0 < hi[-1] <= widest + request.sensor_tolerance + 1e-6, (i, hi[-1], widest)
        children.extend(node.branch_child)
    assert set(children) == set(range(1, len(nodes))), children
    assert response.depth <= len(nodes)


def check_registration_mark(request, response) -> None:
    """A PlanRegistrationMark answer: a finite mark on the part whose images under the poses
    are where T_i p puts them, the closest two at min_separation."""
    outline = outline_of(request.part)
    mark = np.array([response.mark.x, response.mark.y])
    assert all_finite(mark, response.min_separation), (mark, response.min_separation)
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    slack = 1e-6 * max(1.0, float(np.abs(outline).max()))
    assert np.all(mark >= lo - slack) and np.all(mark <= hi + slack), (mark, lo, hi)
    k = len(response.poses)
    assert k >= 1 and len(response.mark_images) == k
    if request.poses:
        assert k == len(request.poses)
    else:
        assert len(response.pose_fractions) == k
        assert all(0 <= f <= 1 for f in response.pose_fractions)
        assert abs(sum(response.pose_fractions) - 1) < 1e-6
    images = []
    for pose, image in zip(response.poses, response.mark_images):
        assert all_finite(pose.x, pose.y, pose.theta, image.x, image.y)
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        expect = (c * mark[0] - s * mark[1] + pose.x, s * mark[0] + c * mark[1] + pose.y)
        scale = 1e-6 * max(1.0, abs(pose.x), abs(pose.y), float(np.abs(mark).max()))
        assert math.dist(expect, (image.x, image.y)) <= scale, (expect, image)
        images.append(expect)
    if k >= 2:
        pts = np.asarray(images)
        d = np.sqrt(((pts[:, None] - pts[None]) ** 2).sum(-1))[np.triu_indices(k, 1)]
        assert abs(d.min() - response.min_separation) <= 1e-6 * max(1.0, d.max()), \
            (d.min(), response.min_separation)
    assert len(response.closest_pairs) % 2 == 0
    assert all(i < k for i in response.closest_pairs)
    assert response.admissible == (response.min_separation > request.sensor_accuracy)
    # A raster estimate: its share of the part's exact area may overshoot 1 by raster error.
    assert 0 <= response.admissible_fraction <= 1.01 and response.admissible_area >= 0


def check_in_workspace(pose, reach: float) -> None:
    """A ground-truth pose the gripper can hold: finite, within ``reach`` m of the centre,
    theta in [0, 2 pi)."""
    assert all_finite(pose.x, pose.y, pose.theta), pose
    assert math.hypot(pose.x, pose.y) <= reach, (pose.x, pose.y, reach)
    assert 0 <= pose.theta < TWO_PI + 1e-9, pose.theta


def check_widths(widths, most: float) -> None:
    """Jaw widths a part can be squeezed to: finite, positive, at most ``most`` m."""
    assert all_finite(widths), list(widths)
    assert all(0 < w <= most for w in widths), (list(widths), most)


def node_parameters(node, node_name: str, names, timeout: float = 10.0) -> dict:
    """The current values of ``names`` on the node ``node_name``, through its get_parameters
    service (rcl_interfaces)."""
    from rcl_interfaces.srv import GetParameters
    from rclpy.parameter import parameter_value_to_python
    from orienter_nodes.orchestrator.ros_client import call_service
    client = node.create_client(GetParameters, f'{node_name}/get_parameters')
    try:
        response = call_service(node, client, GetParameters.Request(names=list(names)),
                                timeout=timeout)
    finally:
        node.destroy_client(client)
    return {n: parameter_value_to_python(v) for n, v in zip(names, response.values)}
