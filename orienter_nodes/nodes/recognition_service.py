"""The ``plan_recognition`` service: a thin wrapper around ``planning.recognition``.

Converts a ``PlanRecognition`` request into the core's (name, outline) pairs, plans with
``plan_recognition`` (Rao 1993, Sec. 2.2: SUBOPTIMAL or OPT_GRASP) and returns the decision tree
as a flat array of ``RecognitionNode`` messages plus the indistinguishable groups with their
reasons (``nodes.conversions``).

Its parameters (prefix ``recognition_``, ``nodes.recognition_params``, config/planner.yaml) bound
every request: parts, hull faces (per part and in all), outline points, sensor tolerance, the
optimal planner's clique and memo sizes, and the time budget ``recognition_budget``, after which
the planner stops and the request is refused with the reason.

The planning runs in a child process (``planning.worker.PlanningWorker``): numpy on small arrays
holds the interpreter lock, so a plan of seconds in a thread would hold up the planner's other
services (``bench/results/recognition.md``).  The service's thread only waits for the answer;
should the child not answer ``WORKER_GRACE`` s after the budget, it is killed and replaced.
"""

from __future__ import annotations

from orienter_interfaces.srv import PlanRecognition

from orienter_nodes.errors import InputError
from orienter_nodes.nodes import recognition_params
from orienter_nodes.nodes.common import fail, guarded
from orienter_nodes.nodes.conversions import (
    groups_to_msgs, recognition_arguments, recognition_plan_summary, tree_to_msgs)
from orienter_nodes.nodes.service_handler import ServiceHandler
from orienter_nodes.planning.recognition import plan_recognition
from orienter_nodes.planning.worker import PlanningTimeout, PlanningWorker

PARAMS = recognition_params.PARAMS
"""The ``recognition_*`` parameters and the part limits; the recognizer node declares the same."""

WORKER_GRACE = 3.0
"""s the planning process may take beyond ``recognition_budget`` (the planner stops within
milliseconds of it; this covers sending the answer back on a busy machine) before it is
killed."""


class _RecognitionHandler(ServiceHandler):
    srv_type, srv_name = PlanRecognition, 'plan_recognition'

    def __init__(self, node, params) -> None:
        super().__init__(node, params)
        self.worker = PlanningWorker('recognition-planner')

    @guarded(fail)
    def handle(self, request, response):
        arguments = recognition_arguments(request.parts, request.sensor_tolerance,
                                          request.planner, self.params)
        budget = arguments['budget'].seconds
        try:
            plan = self.worker.call(plan_recognition, timeout=budget + WORKER_GRACE,
                                    keep_waiting=self.node.context.ok, **arguments)
        except PlanningTimeout:
            raise InputError(f'the plan was not finished within its budget of {budget:g} s '
                             f'(parameter {recognition_params.PREFIX}budget); the planning '
                             'process was stopped') from None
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

    def close(self) -> None:
        self.worker.close()


register = _RecognitionHandler.register
"""Create ``plan_recognition`` on a node; returns its handler."""
