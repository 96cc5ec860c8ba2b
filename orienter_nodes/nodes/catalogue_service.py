"""The ``check_catalogue`` service: the catalogue check of ``planning.design.catalogue`` for cell
software (what ``orienter catalogue check`` writes, as a response).

Per part a ``CatalogueVerdict`` (classes and grasp quality, Rao 1993, Secs. 1.4.2-1.4.3; squeeze
and push-grasp plans with their margins, Secs. 3.1-3.4; the registration mark of the two-axis
grasp, Sec. 3.6), the indistinguishable groups (Theorem 4, exact, and those not separated at the
sensor tolerance), the recognition plan's depth and the Markdown report.

Every request is bounded before it is converted (``catalogue_max_parts``, then
``catalogue_max_outline_points`` per part, the part limits of every plan service) and its
tolerances checked against their parameters; the outlines arrive as float32, so the length
tolerance is raised per part as ``plan_orientation`` raises it.  A catalogue of more than a few
parts is planned in ``catalogue_workers`` worker processes, kept for the node's lifetime; the
service's thread only waits for them.
"""

from __future__ import annotations

import math

from orienter_interfaces.srv import CheckCatalogue

from orienter_nodes.geometry.tolerances import FLOAT32_RTOL
from orienter_nodes.nodes.common import (
    check_finite, check_part_outline, fail, guarded, Param)
from orienter_nodes.nodes.conversions import (
    catalogue_group_msgs, catalogue_parts_from_msgs, catalogue_verdict_msgs)
from orienter_nodes.nodes.service_handler import ServiceHandler
from orienter_nodes.planning.design.catalogue import (
    check_catalogue, CheckSettings, CHUNK_PARTS, process_pool)
from orienter_nodes.planning.design.catalogue_report import report_markdown

PREFIX = 'catalogue_'
PARAMS = (
    Param(PREFIX + 'max_parts', 1000,
          'Largest number of parts in one check_catalogue request.', 1, 10_000),
    Param(PREFIX + 'max_outline_points', 1000,
          'Largest number of outline points of one catalogue part.', 3, 10_000),
    Param(PREFIX + 'sensor_tolerance', 1e-4,
          'Jaw-width sensor tolerance (m) of the recognition plan when a request gives 0.',
          1e-9, 0.01),
    Param(PREFIX + 'max_sensor_tolerance', 0.01,
          'Largest sensor_tolerance (m) a request may give.', 0.0, 1.0),
    Param(PREFIX + 'max_angular_tolerance', 0.5,
          'Largest angular_tolerance (rad) a request may give.', 0.0, math.pi / 2),
    Param(PREFIX + 'recognition_budget', 30.0,
          'Seconds the recognition plan of one catalogue may take; then the check answers '
          'without one and says why.', 0.01, 3600.0),
    Param(PREFIX + 'mark_radius', 0.002,
          "Radius (m) of the printed registration mark, kept inside the part (the camera's "
          'mark_radius).', 0.0, 0.05),
    Param(PREFIX + 'workers', 2,
          'Worker processes that plan the parts of a large catalogue (1: in the service '
          'thread).', 1, 64),
)


class _CatalogueHandler(ServiceHandler):
    srv_type, srv_name = CheckCatalogue, 'check_catalogue'

    def __init__(self, node, params) -> None:
        super().__init__(node, params)
        self.pool = None

    @guarded(fail)
    def handle(self, request, response):
        p = self.params
        parts = catalogue_parts_from_msgs(request.parts, p[PREFIX + 'max_parts'],
                                          p[PREFIX + 'max_outline_points'])
        for part in parts:
            check_part_outline(part.points, f"outline of part '{part.name}'", p)
        sensor = check_finite(request.sensor_tolerance, 'sensor_tolerance (m)', 0.0,
                              p[PREFIX + 'max_sensor_tolerance'])
        angular = check_finite(request.angular_tolerance, 'angular_tolerance (rad)', 0.0,
                               p[PREFIX + 'max_angular_tolerance'])
        settings = CheckSettings(
            sensor_tolerance=sensor or p[PREFIX + 'sensor_tolerance'],
            angular_tolerance=angular, length_tol=p['length_tolerance'],
            coordinate_rtol=FLOAT32_RTOL, min_width=p['min_part_width'],
            mark_radius=p[PREFIX + 'mark_radius'],
            recognition_budget=p[PREFIX + 'recognition_budget'])
        workers = p[PREFIX + 'workers']
        if self.pool is None and workers > 1 and len(parts) > CHUNK_PARTS:
            self.pool = process_pool(workers)
        result = check_catalogue(parts, settings, workers=workers,
                                 executor=self.pool if len(parts) > CHUNK_PARTS else None)
        response.success = True
        response.verdicts = catalogue_verdict_msgs(result)
        response.indistinguishable = catalogue_group_msgs(result)
        response.recognition_depth = int(result.recognition_depth)
        response.report = report_markdown(result, title=f'Catalogue check: {len(parts)} parts')
        feedable = sum(v.feedable for v in result.verdicts)
        response.message = (f'{len(parts)} parts, {feedable} feedable, '
                            f'{len(result.twins)} Theorem 4 group(s), recognition depth '
                            f'{result.recognition_depth}; checked in {result.seconds:.2f} s')
        self.get_logger().info(response.message)
        return response

    def close(self) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)
            self.pool = None


register = _CatalogueHandler.register
"""Create ``check_catalogue`` on a node; returns its handler."""
