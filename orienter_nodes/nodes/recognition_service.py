"""The ``plan_recognition`` service: a thin wrapper around ``planning.recognition``.

Converts a ``PlanRecognition`` request into the core's (name, outline) pairs, plans with
``plan_recognition`` (Rao 1993, Sec. 2.2: SUBOPTIMAL or OPT_GRASP) and returns the decision tree
as a flat array of ``RecognitionNode`` messages plus the indistinguishable groups with their
reasons (``nodes.conversions``).

Its parameters (prefix ``recognition_``, ``nodes.recognition_params``, config/planner.yaml) bound
every request: parts, hull faces, outline points, sensor tolerance, and the optimal planner's
clique and memo sizes.
"""

from __future__ import annotations

from orienter_interfaces.srv import PlanRecognition

from orienter_nodes.nodes import recognition_params
from orienter_nodes.nodes.common import fail, guarded, ServiceHandler
from orienter_nodes.nodes.conversions import (
    groups_to_msgs, recognition_plan_from_msgs, recognition_plan_summary, tree_to_msgs)

PARAMS = recognition_params.PARAMS
"""The ``recognition_*`` parameters; the recognizer node declares the same ones."""


def register(node, params):
    """Create the service on ``node``; returns it."""
    handler = _RecognitionHandler(node, params)
    return node.create_service(PlanRecognition, 'plan_recognition', handler.handle)


class _RecognitionHandler(ServiceHandler):
    @guarded(fail)
    def handle(self, request, response):
        plan = recognition_plan_from_msgs(request.parts, request.sensor_tolerance,
                                          request.planner, self.params)
        response.success = True
        response.nodes = tree_to_msgs(plan.tree)
        response.groups = groups_to_msgs(plan.groups)
        response.depth = plan.depth
        response.n_stable = plan.n_stable
        response.pseudo_twin_pairs = len(plan.pseudo_twins)
        response.planning_time = float(plan.seconds)
        response.message = recognition_plan_summary(plan)
        self.get_logger().info(response.message)
        return response
