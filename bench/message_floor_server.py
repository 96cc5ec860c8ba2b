#!/usr/bin/env python3
"""Bench-only node: what a PlanOrientation round trip costs before any planning.

The planner node itself (``PlannerNode``: ``/plan_orientation``, ``/planner/ping`` and the other
plan services, parameters from ``config/planner.yaml``) plus one more service on the same
executor:

* ``/null_plan_orientation``: the same request and response types, answered with a fixed plan
  without reading the request: the cost of rclpy converting the messages and nothing else.

Started by ``bench/dds_latency.py`` (section "message floor"); Ctrl-C stops it.
"""

from __future__ import annotations

import math
import pathlib
import sys
from array import array

from orienter_interfaces.srv import PlanOrientation

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))

from orienter_nodes.nodes.executable import spin_node  # noqa: E402
from orienter_nodes.nodes.planner_node import PlannerNode  # noqa: E402
from orienter_nodes.nodes.qos import SERVICE_QOS  # noqa: E402


class MessageFloorNode(PlannerNode):
    def __init__(self) -> None:
        super().__init__()
        self.create_service(PlanOrientation, 'null_plan_orientation', self._null_plan,
                            qos_profile=SERVICE_QOS)

    @staticmethod
    def _null_plan(request, response):
        """A two-squeeze plan of the size the real service returns, the request left unread."""
        response.success = True
        response.gripper_angles = array('d', [0.0, 2.3])
        response.final_orientations = array('d', [0.5, 0.5 + math.pi])
        response.period = math.pi
        response.final_width = 0.0231
        response.plan_length = 2
        response.step_margins = array('d', [math.inf, 0.1])
        response.hull_vertices = 32
        response.message = "part '32-gon': 2 squeeze(s), period 180.00 deg, final width 0.0231 m"
        return response


if __name__ == '__main__':
    raise SystemExit(spin_node(MessageFloorNode, doc=__doc__))
