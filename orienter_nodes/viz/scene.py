"""The cell as a 3-D viewer shows it: plain shapes in one fixed frame, ROS-free.

What RViz (``visualization_msgs/MarkerArray`` on ``/cell/markers``) and Foxglove (a
``SceneUpdate``) draw is built here once, from what the cell publishes: each gripper's part
outline at its pose, the two jaws at the measured width and the gripper angle beta, each camera's
field and the mark it found, the belt with its sensing spot and stations, and the hex lattice
with its modules and goal cells.  The node converts the items to messages; the tests compare
them with the simulator's own state.

Frames.  Every item is expressed in ``CELL_FRAME`` (``cell``), the world frame of the
conventions (x right along the belt, y up, z out of the table, metres): a viewer needs no
transform to draw the scene.  ``Scene.frames`` gives the frames a viewer may want besides
(each gripper at its centre turned by beta, each part at its pose, each camera, the belt and
the lattice), as parent -> child poses in the plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.transforms import posed_outline

CELL_FRAME = 'cell'
"""The one fixed frame of the scene (the cell's world frame)."""

LINE_WIDTH = 0.001
"""m, width of outlines."""

JAW_HEIGHT = 0.01
"""m, height of a jaw above the table (the scene is planar; the jaws get a little depth)."""

TEXT_HEIGHT = 0.008
"""m, height of labels."""

BELT_WIDTH = 0.08
"""m, width of the belt strip drawn under the sensing spot and the stations."""

Point = tuple[float, float, float]


@dataclass(frozen=True)
class Colour:
    """RGBA, each in [0, 1]."""

    r: float
    g: float
    b: float
    a: float = 1.0


PART = Colour(0.95, 0.55, 0.1)
JAW = Colour(0.3, 0.35, 0.45)
ANGLE = Colour(0.1, 0.6, 0.2)
CAMERA = Colour(0.2, 0.5, 0.95)
MARK = Colour(0.9, 0.1, 0.1)
BELT = Colour(0.55, 0.55, 0.55, 0.6)
STATION = Colour(0.3, 0.3, 0.3)
MODULE = Colour(0.25, 0.45, 0.85, 0.9)
GOAL = Colour(0.9, 0.2, 0.6)
LABEL = Colour(0.1, 0.1, 0.1)

LINE_STRIP, LINE_LIST, CUBE, CYLINDER, ARROW, TEXT, TRIANGLE_LIST = (
    'line_strip', 'line_list', 'cube', 'cylinder', 'arrow', 'text', 'triangle_list')
"""Item kinds, one per marker type they become."""


@dataclass(frozen=True)
class SceneItem:
    """One drawable: ``points`` (cell frame, m) for lines, triangles and arrows (tail, head);
    ``position``, ``yaw`` and ``size`` (m: x, y, z extent; for an arrow shaft and head
    diameters; for text its height) for solids and text."""

    namespace: str
    ident: int
    kind: str
    colour: Colour
    points: tuple[Point, ...] = ()
    position: Point = (0.0, 0.0, 0.0)
    yaw: float = 0.0
    size: Point = (LINE_WIDTH, LINE_WIDTH, LINE_WIDTH)
    text: str = ''


@dataclass(frozen=True)
class FramePose:
    """Frame ``child`` in frame ``parent``: translation (x, y) m and rotation ``yaw`` rad."""

    parent: str
    child: str
    x: float
    y: float
    yaw: float = 0.0


@dataclass
class Scene:
    """Everything a viewer draws now: the items and the frames."""

    items: list[SceneItem] = field(default_factory=list)
    frames: list[FramePose] = field(default_factory=list)

    def in_namespace(self, namespace: str) -> list[SceneItem]:
        """The items of one namespace, in order."""
        return [item for item in self.items if item.namespace == namespace]


@dataclass
class GripperView:
    """One parallel-jaw gripper as its node reports it (joint states, part shape and pose)."""

    name: str                              # frame name, e.g. 'gripper' or 'station_0/gripper'
    centre: tuple[float, float]            # m, cell frame
    jaw_length: float = 0.2                # m (the simulator's GripperConfig default)
    jaw_thickness: float = 0.005           # m
    width: float | None = None             # m, None until the first joint state
    angle: float = 0.0                     # rad, beta
    offset: tuple[float, float] = (0.0, 0.0)   # m, jaw pair's centre from ``centre``
    outline: np.ndarray | None = None      # (n, 2) part frame, m
    pose: tuple[float, float, float] | None = None   # part pose (x, y, psi), cell frame


@dataclass
class CameraView:
    """An overhead camera: its field (width x height, m) about ``centre``, the mark found, and
    the name of its frame (its namespace without the leading slash)."""

    centre: tuple[float, float]
    field: tuple[float, float]
    mark: tuple[float, float] | None = None
    name: str = 'camera'


@dataclass
class BeltView:
    """The belt's sensing spot and stations (cell frame, m) and the part last arrived."""

    sensing_spot: tuple[float, float]
    stations: Sequence[tuple[float, float]]
    station_names: Sequence[str] = ()
    arrival: tuple[int, np.ndarray, tuple[float, float, float]] | None = None   # id, outline, pose
    last_report: str = ''


@dataclass
class LatticeView:
    """The hex lattice drawn at ``origin`` (cell frame): module and goal cell centres in the
    lattice frame (m) and the hexagons' circumradius; ``caption`` names the run and round."""

    origin: tuple[float, float]
    radius: float
    modules: dict[int, tuple[float, float]] = field(default_factory=dict)
    goal: Sequence[tuple[float, float]] = ()
    caption: str = ''


def _rotate(yaw: float, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return c * x - s * y, s * x + c * y


def _closed(points: np.ndarray, z: float = 0.0) -> tuple[Point, ...]:
    """A closed line strip: the points and the first again."""
    pts = [(float(x), float(y), z) for x, y in points]
    return tuple(pts + pts[:1])


def pair_centre(view: GripperView) -> tuple[float, float]:
    """The point midway between the jaw faces, cell frame."""
    return view.centre[0] + view.offset[0], view.centre[1] + view.offset[1]


def jaw_centres(view: GripperView) -> tuple[tuple[float, float], tuple[float, float]]:
    """Centres of the lower and upper jaw (cell frame): each jaw's face is ``width / 2`` from
    the pair's centre along the gripper y axis (docs/conventions.md), the jaw behind it."""
    offset = (view.width or 0.0) / 2 + view.jaw_thickness / 2
    cx, cy = pair_centre(view)
    (lx, ly), (ux, uy) = _rotate(view.angle, 0.0, -offset), _rotate(view.angle, 0.0, offset)
    return (cx + lx, cy + ly), (cx + ux, cy + uy)


def gripper_items(view: GripperView, ident: int) -> list[SceneItem]:
    """The part outline, both jaws, the width label and the gripper angle of one gripper."""
    items = []
    if view.outline is not None and view.pose is not None:
        items.append(SceneItem('part', ident, LINE_STRIP, PART,
                               _closed(posed_outline(view.outline, view.pose))))
    if view.width is None:
        return items
    for k, centre in enumerate(jaw_centres(view)):
        items.append(SceneItem('jaws', 2 * ident + k, CUBE, JAW, position=(*centre, 0.0),
                               yaw=view.angle,
                               size=(view.jaw_length, view.jaw_thickness, JAW_HEIGHT)))
    cx, cy = pair_centre(view)
    lx, ly = _rotate(view.angle, view.jaw_length / 2 + 0.01, 0.0)
    items.append(SceneItem('jaw_width', ident, TEXT, LABEL, position=(cx + lx, cy + ly, 0.0),
                           size=(0.0, 0.0, TEXT_HEIGHT),
                           text=f'{view.name}: width {view.width * 1000:.3f} mm'))
    hx, hy = _rotate(view.angle, view.jaw_length / 4, 0.0)
    items.append(SceneItem('gripper_angle', ident, ARROW, ANGLE,
                           points=((cx, cy, 0.0), (cx + hx, cy + hy, 0.0)),
                           size=(0.002, 0.004, 0.006),
                           text=f'beta {math.degrees(view.angle):.2f} deg'))
    return items


def gripper_views(namespaces: Sequence[str], xs: Sequence[float], ys: Sequence[float],
                  jaw_length: float, jaw_thickness: float) -> list[GripperView]:
    """One view per gripper namespace (``/station_0/gripper`` -> frame ``station_0/gripper``)
    centred at (xs[k], ys[k]); InputError unless the three lists have one entry per gripper."""
    if not len(namespaces) == len(xs) == len(ys):
        raise InputError(f'{len(namespaces)} gripper(s) but {len(xs)} x and {len(ys)} y '
                         'centre(s): give one centre per gripper')
    return [GripperView(ns.strip('/'), (float(x), float(y)), jaw_length, jaw_thickness)
            for ns, x, y in zip(namespaces, xs, ys)]


def camera_views(namespaces, xs, ys, fields_of_view, aspects) -> list[CameraView]:
    """One ``CameraView`` per camera namespace from parallel lists of centres (m), fields of
    view (m across) and aspects (height / width); ``InputError`` if the lists differ in length."""
    lists = (xs, ys, fields_of_view, aspects)
    if any(len(values) != len(namespaces) for values in lists):
        raise InputError(f'{len(namespaces)} camera(s) but {", ".join(str(len(v)) for v in lists)}'
                         ' centre x, centre y, field and aspect value(s): give one of each per '
                         'camera')
    sizes = np.array([fields_of_view, aspects], dtype=float).reshape(2, -1)
    if not np.all(np.isfinite(sizes) & (sizes > 0.0)):
        raise InputError('every camera field of view and aspect must be a positive number')
    return [CameraView((float(x), float(y)), (float(f), float(f) * float(a)),
                       name=ns.strip('/'))
            for ns, x, y, f, a in zip(namespaces, xs, ys, fields_of_view, aspects)]


def camera_items(view: CameraView, ident: int = 0) -> list[SceneItem]:
    """The camera's field as a rectangle and the mark it found as a disc (marker id ``ident``)."""
    w, h = view.field
    corners = np.array([(-w / 2, -h / 2), (w / 2, -h / 2), (w / 2, h / 2), (-w / 2, h / 2)])
    items = [SceneItem('camera_field', ident, LINE_STRIP, CAMERA,
                       _closed(corners + view.centre))]
    if view.mark is not None:
        items.append(SceneItem('camera_mark', ident, CYLINDER, MARK,
                               position=(*view.mark, 0.0), size=(0.004, 0.004, 0.002)))
    return items


def _square(centre: tuple[float, float], side: float) -> np.ndarray:
    return np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], dtype=float) * side / 2 + centre


def belt_items(view: BeltView) -> list[SceneItem]:
    """The belt strip, the sensing spot and each station (outlined, named), the part last
    arrived at the sensing spot and the last part report."""
    xs = [view.sensing_spot[0]] + [x for x, _ in view.stations]
    y = view.sensing_spot[1]
    length = max(xs) - min(xs) + BELT_WIDTH
    items = [SceneItem('belt', 0, CUBE, BELT, position=((max(xs) + min(xs)) / 2, y, -0.002),
                       size=(length, BELT_WIDTH, 0.002))]
    names = list(view.station_names) or [f'station_{k}' for k in range(len(view.stations))]
    for k, (centre, name) in enumerate(zip([view.sensing_spot, *view.stations],
                                           ['sensing spot', *names])):
        items.append(SceneItem('stations', k, LINE_STRIP, STATION,
                               _closed(_square(centre, BELT_WIDTH * 0.9))))
        items.append(SceneItem('station_names', k, TEXT, LABEL,
                               position=(centre[0], centre[1] - BELT_WIDTH * 0.6, 0.0),
                               size=(0.0, 0.0, TEXT_HEIGHT), text=name))
    if view.arrival is not None:
        part_id, outline, pose = view.arrival
        items.append(SceneItem('belt_part', part_id, LINE_STRIP, PART,
                               _closed(posed_outline(outline, pose))))
    if view.last_report:
        items.append(SceneItem('part_report', 0, TEXT, LABEL,
                               position=(view.sensing_spot[0], y + BELT_WIDTH * 0.7, 0.0),
                               size=(0.0, 0.0, TEXT_HEIGHT), text=view.last_report))
    return items


def hexagon(centre: tuple[float, float], radius: float) -> np.ndarray:
    """The six corners of a flat-topped hexagon (the lattice's cells) about ``centre``."""
    angles = np.arange(6) * math.pi / 3
    return np.column_stack([np.cos(angles), np.sin(angles)]) * radius + centre


def lattice_items(view: LatticeView) -> list[SceneItem]:
    """The modules as filled hexagons (one triangle list), the goal cells as hexagon outlines
    (one line list), both shifted to the lattice's origin, and the caption."""
    origin = np.asarray(view.origin, dtype=float)
    triangles, outlines = [], []
    for ident in sorted(view.modules):
        centre = np.asarray(view.modules[ident]) + origin
        corners = hexagon(centre, view.radius * 0.95)
        for k in range(6):
            for x, y in (centre, corners[k], corners[(k + 1) % 6]):
                triangles.append((float(x), float(y), 0.0))
    for centre in view.goal:
        corners = hexagon(np.asarray(centre) + origin, view.radius)
        for k in range(6):
            for x, y in (corners[k], corners[(k + 1) % 6]):
                outlines.append((float(x), float(y), 0.001))
    items = []
    if triangles:
        items.append(SceneItem('hex_modules', 0, TRIANGLE_LIST, MODULE, tuple(triangles),
                               size=(1.0, 1.0, 1.0)))
    if outlines:
        items.append(SceneItem('hex_goal', 0, LINE_LIST, GOAL, tuple(outlines)))
    if view.caption:
        items.append(SceneItem('hex_caption', 0, TEXT, LABEL,
                               position=(float(origin[0]), float(origin[1]) - 2 * view.radius,
                                         0.0),
                               size=(0.0, 0.0, TEXT_HEIGHT), text=view.caption))
    return items


def gripper_states(grippers: Sequence[GripperView]) -> dict[str, dict]:
    """Each reporting gripper's state as plain values (a live view's key topic), by topic
    ``/<name>/state``."""
    return {f'/{view.name}/state': {
        'jaw_width_m': view.width, 'gripper_angle_rad': view.angle,
        'part_pose': list(view.pose) if view.pose is not None else None}
        for view in grippers if view.width is not None}


def key_topics(grippers: Sequence[GripperView], belt: BeltView | None = None,
               lattice: LatticeView | None = None) -> dict[str, dict]:
    """What a live view shows beside the scene, as plain values by topic: each gripper's state
    (``gripper_states``), the last part report (``/cell/last_report``) and the swarm's progress
    (``/hex/progress``: the caption and the modules drawn)."""
    topics = gripper_states(grippers)
    if belt is not None and belt.last_report:
        topics['/cell/last_report'] = {'text': belt.last_report}
    if lattice is not None and lattice.caption:
        topics['/hex/progress'] = {'text': lattice.caption, 'modules': len(lattice.modules),
                                   'goal_cells': len(lattice.goal)}
    return topics


def build_scene(grippers: Sequence[GripperView], cameras: Sequence[CameraView] = (),
                belt: BeltView | None = None, lattice: LatticeView | None = None) -> Scene:
    """The scene of the whole cell: every item in ``CELL_FRAME`` and the frames beside it."""
    scene = Scene()
    for ident, view in enumerate(grippers):
        scene.items += gripper_items(view, ident)
        scene.frames.append(FramePose(CELL_FRAME, view.name, *pair_centre(view), view.angle))
        if view.pose is not None:
            scene.frames.append(FramePose(CELL_FRAME, f'{view.name}/part', *view.pose))
    for ident, camera in enumerate(cameras):
        scene.items += camera_items(camera, ident)
        scene.frames.append(FramePose(CELL_FRAME, camera.name, *camera.centre))
    if belt is not None:
        scene.items += belt_items(belt)
        scene.frames.append(FramePose(CELL_FRAME, 'belt', *belt.sensing_spot))
    if lattice is not None:
        scene.items += lattice_items(lattice)
        scene.frames.append(FramePose(CELL_FRAME, 'hex_lattice', *lattice.origin))
    return scene
