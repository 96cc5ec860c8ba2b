"""The viewer's scene (``viz.scene``) against the simulator's own state, its markers and its
Foxglove stream: parts where the physics has them, jaws on the part, the lattice's cells."""

import json
import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import rectangle, regular_polygon
from orienter_nodes.sim import GripperConfig, GripperSim, LiveGripper
from orienter_nodes.swarm.lattice import cartesian, neighbours
from orienter_nodes.viz import foxglove_view, scene as sc


def live_view(sim: GripperSim, name='gripper') -> sc.GripperView:
    """What the cell_view node knows of a gripper: its joint states' values, the part's pose."""
    live = LiveGripper(sim, real_time=False, feedback_period=1.0)
    width, pose = live.sample()[0], live.part_pose()
    beta, dx, dy = live.jaw_frame()
    return sc.GripperView(name, sim.home, sim.config.jaw_length, sim.config.jaw_thickness,
                          width=width, angle=beta, offset=(dx, dy), outline=OUTLINE, pose=pose)


OUTLINE = np.array([(0.0, 0.0), (0.04, 0.0), (0.04, 0.01), (0.01, 0.01), (0.01, 0.03),
                    (0.0, 0.03)])      # an L, not convex


def world_hull(sim: GripperSim) -> np.ndarray:
    """The simulated part's hull corners in the world, from pymunk's own shape."""
    shape = sim._part_shape
    return np.array([tuple(shape.body.local_to_world(v)) for v in shape.get_vertices()])


def in_gripper_frame(points, view: sc.GripperView) -> np.ndarray:
    """Points (cell frame) in the frame of the jaw pair: x along the jaws, y closing."""
    c, s = math.cos(view.angle), math.sin(view.angle)
    rel = np.asarray(points)[:, :2] - sc.pair_centre(view)
    return rel @ np.array([[c, -s], [s, c]])


@pytest.mark.parametrize('seed', range(4))
def test_outline_and_jaws_are_where_the_simulation_has_them(seed):
    rng = np.random.default_rng(seed)
    centre = tuple(rng.uniform(-0.3, 0.3, 2))
    sim = GripperSim(GripperConfig(), centre=centre)
    sim.place_part(OUTLINE, (centre[0] + rng.uniform(-0.01, 0.01),
                             centre[1] + rng.uniform(-0.01, 0.01), rng.uniform(0, 2 * math.pi)))
    beta = float(rng.uniform(0, 2 * math.pi))
    sim.squeeze(beta)
    view = live_view(sim)
    scene = sc.build_scene([view])
    (outline,) = scene.in_namespace('part')
    drawn = np.array(outline.points)[:, :2]
    assert np.allclose(drawn[0], drawn[-1]) and len(drawn) == len(OUTLINE) + 1
    # Every corner of the simulated hull is a corner of the drawn outline.
    hull = world_hull(sim)
    assert max(np.min(np.linalg.norm(drawn - p, axis=1)) for p in hull) < 1e-9
    # The jaws hold the part: their faces touch its extremes across the jaws (at rest).
    low, high = scene.in_namespace('jaws')
    y = in_gripper_frame(drawn, view)[:, 1]
    faces = [in_gripper_frame([item.position], view)[0, 1] for item in (low, high)]
    t = sim.config.jaw_thickness
    assert faces[0] + t / 2 == pytest.approx(y.min(), abs=2e-5)
    assert faces[1] - t / 2 == pytest.approx(y.max(), abs=2e-5)
    assert faces[1] - faces[0] - t == pytest.approx(sim.jaw_width(), abs=1e-12)
    assert low.yaw == high.yaw == pytest.approx(beta)
    assert (low.size[0], low.size[1]) == (sim.config.jaw_length, t)
    # The jaw bodies of the simulation are at the drawn faces.
    for item, body, sign in ((low, sim.jaws.low, 1), (high, sim.jaws.high, -1)):
        face = np.array(item.position[:2]) + sign * (t / 2) * np.array(
            [-math.sin(beta), math.cos(beta)])
        assert np.allclose(face, tuple(body.position), atol=1e-9)
    (label,) = scene.in_namespace('jaw_width')
    assert f'{sim.jaw_width() * 1000:.3f} mm' in label.text
    (arrow,) = scene.in_namespace('gripper_angle')
    (x0, y0, _), (x1, y1, _) = arrow.points
    assert math.atan2(y1 - y0, x1 - x0) == pytest.approx(math.atan2(math.sin(beta),
                                                                    math.cos(beta)))
    assert f'{math.degrees(beta):.2f} deg' in arrow.text
    frames = {f.child: f for f in scene.frames}
    assert (frames['gripper/part'].x, frames['gripper/part'].y) == sim.part_pose()[:2]


def test_a_gripper_before_its_first_reading_draws_no_jaws():
    scene = sc.build_scene([sc.GripperView('station_0/gripper', (0.2, 0.0))])
    assert scene.items == [] and [f.child for f in scene.frames] == ['station_0/gripper']


def test_gripper_views_need_one_centre_per_gripper():
    views = sc.gripper_views(['/gripper', '/station_0/gripper'], [0.0, 0.2], [0.0, 0.0], 0.2,
                             0.005)
    assert [(v.name, v.centre) for v in views] == [('gripper', (0.0, 0.0)),
                                                   ('station_0/gripper', (0.2, 0.0))]
    with pytest.raises(InputError, match='one centre per gripper'):
        sc.gripper_views(['/gripper'], [0.0, 0.2], [0.0], 0.2, 0.005)


def test_camera_field_mark_belt_and_stations():
    camera = sc.CameraView((0.01, -0.02), (0.32, 0.24), mark=(0.015, -0.01))
    part = regular_polygon(5, 0.02)
    belt = sc.BeltView((0.0, 0.0), [(0.2, 0.0), (0.4, 0.0)], ['station_0', 'station_1'],
                       arrival=(7, part, (0.001, 0.002, 0.5)), last_report='part 6: delivered')
    scene = sc.build_scene([], [camera], belt)
    (field,) = scene.in_namespace('camera_field')
    corners = np.array(field.points)[:-1, :2]
    assert np.allclose(corners.min(axis=0), (0.01 - 0.16, -0.02 - 0.12))
    assert np.allclose(corners.max(axis=0), (0.01 + 0.16, -0.02 + 0.12))
    (mark,) = scene.in_namespace('camera_mark')
    assert mark.position[:2] == (0.015, -0.01)
    assert 'camera' in {f.child for f in scene.frames}
    (strip,) = scene.in_namespace('belt')
    assert strip.position[0] - strip.size[0] / 2 < 0.0 and strip.position[0] + \
        strip.size[0] / 2 > 0.4
    names = [item.text for item in scene.in_namespace('station_names')]
    assert names == ['sensing spot', 'station_0', 'station_1']
    squares = [np.array(item.points)[:-1, :2].mean(axis=0)
               for item in scene.in_namespace('stations')]
    assert np.allclose(squares, [(0.0, 0.0), (0.2, 0.0), (0.4, 0.0)])
    (arrived,) = scene.in_namespace('belt_part')
    c, s = math.cos(0.5), math.sin(0.5)
    expected = part @ np.array([[c, s], [-s, c]]) + (0.001, 0.002)
    assert arrived.ident == 7 and np.allclose(np.array(arrived.points)[:-1, :2], expected)
    assert [item.text for item in scene.in_namespace('part_report')] == ['part 6: delivered']


def test_the_lattice_draws_each_module_and_goal_cell_once_at_its_centre():
    rng = np.random.default_rng(3)
    cells = [(0, k) for k in range(8)]
    goal = sorted({n for c in cells[:3] for n in neighbours(c)} - set(cells))
    radius, origin = 0.01, (0.05, -0.3)
    view = sc.LatticeView(origin, radius,
                          {int(k): cartesian(c, radius) for k, c in
                           zip(rng.permutation(len(cells)), cells)},
                          [cartesian(c, radius) for c in goal], 'run 1')
    scene = sc.build_scene([], lattice=view)
    (modules,) = scene.in_namespace('hex_modules')
    triangles = np.array(modules.points)[:, :2].reshape(len(cells), 6, 3, 2)
    centres = triangles[:, :, 0].mean(axis=1)     # each hexagon: six triangles from its centre
    expected = np.array([cartesian(c, radius) for c in cells]) + origin
    assert sorted(map(tuple, np.round(centres, 12))) == sorted(map(tuple, np.round(expected, 12)))
    (outlines,) = scene.in_namespace('hex_goal')
    segments = np.array(outlines.points)[:, :2].reshape(len(goal), 12, 2)
    assert np.allclose(segments.mean(axis=1), np.array([cartesian(c, radius) for c in goal])
                       + origin)
    # Neighbouring goal hexagons share an edge: the corners are the lattice's.
    assert np.allclose(np.linalg.norm(segments[:, 0] - segments.mean(axis=1), axis=1), radius)


def test_the_foxglove_update_has_one_entity_per_namespace_and_deletes_the_rest():
    sim = GripperSim(GripperConfig())
    sim.place_part(rectangle(0.04, 0.02), (0.0, 0.0, 0.3))
    scene = sc.build_scene([live_view(sim)])
    update = foxglove_view.scene_update(scene, 1_700_000_000_123_456_789)
    payload = update.encode()
    for namespace in ('part', 'jaws', 'jaw_width', 'gripper_angle'):
        assert namespace.encode() in payload
    assert f'{sim.jaw_width() * 1000:.3f} mm'.encode() in payload
    assert sc.CELL_FRAME.encode() in payload
    assert set(sc.gripper_states([live_view(sim)])['/gripper/state']) == {
        'jaw_width_m', 'gripper_angle_rad', 'part_pose'}
    json.dumps(sc.gripper_states([live_view(sim)]))    # plain values: JSON for the stream
    lattice = sc.LatticeView((0.0, 0.0), 0.01, {0: (0.0, 0.0), 1: (0.015, 0.0)}, [(0.0, 0.0)],
                             'swarm run 1: 2 modules, round 3')
    belt = sc.BeltView((0.0, 0.0), [], last_report='part 4 (square): delivered')
    topics = sc.key_topics([live_view(sim)], belt, lattice)
    assert topics['/hex/progress'] == {'text': 'swarm run 1: 2 modules, round 3', 'modules': 2,
                                       'goal_cells': 1}
    assert topics['/cell/last_report'] == {'text': 'part 4 (square): delivered'}
    assert set(sc.key_topics([sc.GripperView('g', (0.0, 0.0))])) == set()


def test_each_camera_gets_its_field_mark_and_frame():
    cameras = sc.camera_views(['/camera', '/cell/camera'], [0.0, 0.4], [0.0, 0.01], [0.32, 0.1],
                              [0.75, 0.5])
    cameras[1].mark = (0.41, 0.0)
    scene = sc.build_scene([], cameras)
    fields = {item.ident: np.array(item.points)[:-1, :2]
              for item in scene.in_namespace('camera_field')}
    assert sorted(fields) == [0, 1]
    assert np.allclose(fields[1].min(axis=0), (0.4 - 0.05, 0.01 - 0.025))
    assert np.allclose(fields[1].max(axis=0), (0.4 + 0.05, 0.01 + 0.025))
    (mark,) = scene.in_namespace('camera_mark')
    assert mark.ident == 1 and mark.position[:2] == (0.41, 0.0)
    frames = {f.child: f for f in scene.frames}
    assert (frames['cell/camera'].x, frames['cell/camera'].y) == (0.4, 0.01)
    with pytest.raises(InputError, match='one of each per camera'):
        sc.camera_views(['/camera'], [0.0, 0.4], [0.0], [0.32], [0.75])
    with pytest.raises(InputError, match='positive'):
        sc.camera_views(['/camera'], [0.0], [0.0], [0.0], [0.75])
