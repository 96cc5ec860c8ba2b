"""Outlines, parts, poses: ``geometry_msgs/Polygon``, ``PartShape``, ``Pose2D`` <-> arrays."""

from __future__ import annotations

from geometry_msgs.msg import Point32, Polygon, Pose2D
import numpy as np
from orienter_interfaces.msg import PartShape

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart

DRAWN_POINTS_PER_TURN = 720
"""Points per full turn of an arc drawn or rendered as a polygon (0.5 deg chords)."""


def polygon_coordinates(polygon, what: str = 'outline', max_points: int | None = None,
                        param: str = 'max_outline_points') -> tuple[list[float], list[float]]:
    """The x and y coordinates of a ``geometry_msgs/Polygon`` as lists, bounding its size first
    (``max_points``, the value of the node parameter named ``param``)."""
    points = polygon.points
    n = len(points)
    if max_points is not None and n > max_points:
        raise InputError(f'the {what} has {n} points; at most {max_points} are accepted '
                         f'(parameter {param})')
    return [p.x for p in points], [p.y for p in points]


def polygon_to_array(polygon, what: str = 'outline', max_points: int | None = None,
                     param: str = 'max_outline_points') -> np.ndarray:
    """Convert a ``geometry_msgs/Polygon`` to an (n, 2) float64 array, bounding its size first."""
    return np.array(polygon_coordinates(polygon, what, max_points, param),
                    dtype=np.float64).T.copy()


def polygon_msg(points) -> Polygon:
    """``geometry_msgs/Polygon`` from an (n, 2) array of metres."""
    return Polygon(points=[Point32(x=float(x), y=float(y), z=0.0) for x, y in points])


def part_msg(name: str, points, bulges=()) -> PartShape:
    """``orienter_interfaces/PartShape`` from a name, an outline (metres, part frame) and its
    per-vertex bulges (DXF convention; empty for a polygon)."""
    return PartShape(name=name, outline=polygon_msg(points),
                     bulges=[float(b) for b in bulges])


def part_bulges(part, n_points: int) -> list[float]:
    """The bulges of a ``PartShape`` whose outline has ``n_points`` points: empty (a polygon)
    or one finite number per point."""
    bulges = [float(b) for b in part.bulges]
    if bulges and len(bulges) != n_points:
        raise InputError(f"part '{part.name}' has {n_points} outline points but {len(bulges)} "
                         'bulges: give one bulge per point (0 for a straight edge) or none')
    if not all(np.isfinite(bulges)):
        raise InputError(f"the bulges of part '{part.name}' must be finite numbers")
    return bulges


def part_geometry(part, what: str, max_points: int,
                  param: str = 'max_outline_points') -> tuple[np.ndarray, list[float]]:
    """The outline of a ``PartShape`` as an (n, 2) array (at most ``max_points``, the value of
    the parameter ``param``) and its bulges (``part_bulges``)."""
    points = polygon_to_array(part.outline, what, max_points, param)
    return points, part_bulges(part, len(points))


def drawn_outline(part, what: str, max_points: int) -> np.ndarray:
    """The outline of a ``PartShape`` as an (n, 2) array for drawing and rendering: the polygon,
    or for a part with arcs a polygon through points of them (``DRAWN_POINTS_PER_TURN``)."""
    points, bulges = part_geometry(part, what, max_points)
    if not any(b != 0.0 for b in bulges):
        return points
    return GPPart.from_bulges(points, bulges).sample(DRAWN_POINTS_PER_TURN)


def refuse_arcs(part, service: str) -> None:
    """InputError when the ``PartShape`` has arcs (a non-zero bulge) and ``service`` plans or
    handles polygons only."""
    if any(b != 0.0 for b in part.bulges):
        raise InputError(f"part '{part.name}' has arcs (non-zero bulges): arcs are not "
                         f'supported by {service} yet; give its outline as a polygon')


def poses_from_msgs(poses, max_poses: int, param: str) -> np.ndarray:
    """(k, 3) array of (x, y, theta) from ``geometry_msgs/Pose2D[]``, finite and at most
    ``max_poses`` (the value of the node parameter named ``param``)."""
    if len(poses) > max_poses:
        raise InputError(f'{len(poses)} poses given; at most {max_poses} are accepted '
                         f'(parameter {param})')
    arr = np.array([(p.x, p.y, p.theta) for p in poses], dtype=float).reshape(-1, 3)
    bad = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))
    if len(bad):
        raise InputError(f'poses[{int(bad[0])}] must have a finite x, y (m) and theta (rad)')
    return arr


def pose_msgs(poses: np.ndarray) -> list[Pose2D]:
    """``geometry_msgs/Pose2D[]`` from rows (x, y, theta)."""
    return [Pose2D(x=float(x), y=float(y), theta=float(t)) for x, y, t in poses]
