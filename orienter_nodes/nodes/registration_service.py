"""The ``plan_registration_mark`` service: a thin wrapper around the mark-placement core.

The poses come from the request, or from one two-axis grasp
(``planning.two_axis.two_axis_poses``, Rao 1993, App. B, its steps read with the planner's
``length_tolerance`` raised to cover the float32 outline as ``plan_orientation`` does, so the
pose count does not depend on where the outline sits); the mark is
``planning.registration.place_registration_mark`` (Rao 1993, Sec. 3.6, Eqs. 3.2-3.3), exact for
polygons and for rods (two-point outlines), with the centre kept ``mark_radius`` from the
outline's edge.

Every number is bounded where it enters: outline points, pose positions and the gripper centre
within ``max_coordinate`` (m), angles within ``common.MAX_ANGLE`` (rad; the grasp's angles are
then wrapped into [0, 2 pi)), sensor accuracy and mark radius by their parameters, and a polygon
thinner than ``min_part_width`` is refused.
"""

from __future__ import annotations

import math

from geometry_msgs.msg import Point
import numpy as np
from orienter_interfaces.srv import PlanRegistrationMark

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.tolerances import FLOAT32_RTOL
from orienter_nodes.nodes.common import (
    check_angle, check_coordinates, check_finite, check_part_outline, fail, guarded, MAX_ANGLE,
    Param)
from orienter_nodes.nodes.conversions import (polygon_to_array, pose_msgs, poses_from_msgs,
                                             refuse_arcs)
from orienter_nodes.nodes.service_handler import ServiceHandler
from orienter_nodes.planning.registration import place_registration_mark, validate_outline
from orienter_nodes.planning.two_axis import two_axis_poses

PARAMS = (
    Param('registration_max_poses', 16,
          'Largest number of poses k a mark is placed for (given or from a grasp); the exact '
          'method evaluates O(k^6) candidates.', 2, 24),
    Param('registration_max_vertices', 200,
          'Largest outline (vertices) plan_registration_mark accepts.', 3, 5000),
    Param('registration_region_resolution', 128,
          'Raster cells along the longer side of the part for the admissible-region area.',
          8, 1024),
    Param('registration_max_sensor_accuracy', 1.0,
          'Largest sensor_accuracy (m) a request may give.', 0.0, 100.0),
    Param('registration_max_mark_radius', 1.0,
          'Largest mark_radius (m) a request may give.', 0.0, 100.0),
)


def check_poses(poses: np.ndarray, bound: float) -> np.ndarray:
    """Poses (k, 3) whose positions lie within ``bound`` m (``max_coordinate``) and whose
    angles within ``MAX_ANGLE`` rad, else InputError naming the first that does not."""
    check_coordinates(poses[:, :2], 'poses', bound)
    beyond = np.flatnonzero(np.abs(poses[:, 2]) > MAX_ANGLE)
    if len(beyond):
        raise InputError(f'poses[{int(beyond[0])}] has theta {poses[beyond[0], 2]:g} rad; an '
                         f'angle must lie within {MAX_ANGLE:g} rad (beyond, it has no meaningful '
                         'value modulo 2 pi)')
    return poses


class _RegistrationHandler(ServiceHandler):
    srv_type, srv_name = PlanRegistrationMark, 'plan_registration_mark'

    @guarded(fail)
    def handle(self, request, response):
        p = self.params
        name = request.part.name
        what = f"outline of part '{name}'"
        refuse_arcs(request.part, 'registration')
        outline = polygon_to_array(request.part.outline, what, p['registration_max_vertices'],
                                   'registration_max_vertices')
        check_part_outline(outline, what, p)
        accuracy = check_finite(request.sensor_accuracy, 'sensor_accuracy', 0.0,
                                p['registration_max_sensor_accuracy'])
        radius = check_finite(request.mark_radius, 'mark_radius', 0.0,
                              p['registration_max_mark_radius'])
        fractions: list[float] = []
        if request.poses:
            poses = check_poses(poses_from_msgs(request.poses, p['registration_max_poses'],
                                                'registration_max_poses'), p['max_coordinate'])
            source = f'{len(poses)} given poses'
        else:
            beta = check_angle(request.gripper_angle, 'gripper_angle')
            alpha = check_angle(request.axis_angle, 'axis_angle')
            reach = p['max_coordinate']
            centre = (check_finite(request.gripper_centre.x, 'gripper_centre.x (m)', -reach,
                                   reach),
                      check_finite(request.gripper_centre.y, 'gripper_centre.y (m)', -reach,
                                   reach))
            if len(outline) < 3:
                raise InputError(f"the outline of part '{name}' has {len(outline)} points; a "
                                 'two-axis grasp needs a polygon of at least 3 (or give poses)')
            validate_outline(outline, max_vertices=p['registration_max_vertices'],
                             min_width=p['min_part_width'])
            grasp = two_axis_poses(outline, beta, alpha, centre=centre,
                                   length_tol=p['length_tolerance'],
                                   coordinate_rtol=FLOAT32_RTOL)
            poses = grasp.pose_array()
            if len(poses) > p['registration_max_poses']:
                raise InputError(f'the two-axis grasp leaves {len(poses)} poses; at most '
                                 f"{p['registration_max_poses']} are accepted (parameter "
                                 'registration_max_poses)')
            if len(poses) < 2:
                raise InputError('the two-axis grasp leaves the part in a single pose; no mark '
                                 'is needed to tell poses apart')
            fractions = [float(q.fraction) for q in grasp.poses]
            source = (f'{len(poses)} poses of a two-axis grasp at '
                      f'{math.degrees(beta):.1f}° / {math.degrees(alpha):.1f}°')
        placement = place_registration_mark(
            outline, poses, sensor_accuracy=accuracy, max_poses=p['registration_max_poses'],
            max_vertices=p['registration_max_vertices'],
            region_resolution=p['registration_region_resolution'], inset=radius,
            min_width=p['min_part_width'])
        response.success = True
        response.mark = Point(x=placement.point[0], y=placement.point[1], z=0.0)
        response.min_separation = float(placement.min_separation)
        response.admissible = bool(placement.admissible)
        response.poses = pose_msgs(placement.poses)
        response.pose_fractions = fractions
        response.mark_images = [Point(x=float(x), y=float(y), z=0.0)
                                for x, y in placement.mark_images]
        response.closest_pairs = [int(i) for pair in placement.closest_pairs for i in pair]
        if placement.region is not None:
            response.admissible_area = float(placement.region.area)
            response.admissible_fraction = float(placement.region.fraction)
            response.admissible_cell_size = float(placement.region.cell_size)
        response.message = (
            f"part '{name}', {source}: mark at ({placement.point[0]:.6g}, "
            f'{placement.point[1]:.6g}) m, min separation {placement.min_separation:.6g} m'
            + ('' if placement.admissible else
               f' (not above the sensor accuracy {accuracy:g} m)'))
        self.get_logger().info(response.message)
        return response


register = _RegistrationHandler.register
"""Create ``plan_registration_mark`` on a node; returns its handler."""
