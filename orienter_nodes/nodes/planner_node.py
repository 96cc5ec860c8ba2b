"""Node ``planner``: the cell's plan services.

Interfaces: the rows of node ``planner`` in the README's "Interfaces" table (``plan_orientation``,
``plan_registration_mark``, ``plan_recognition``, ``check_catalogue`` and the health check ``~/ping``; relative names,
so a namespace or remap moves them).

Each service lives in its own module (``orientation_service`` ...) exposing
``PARAMS`` (its parameters) and ``register(node, params)`` (returns its handler, holding the
``service``); this node only declares the parameters and registers the services, so adding a
service is one line in ``SERVICE_MODULES``.  It is the one node module that imports
``*_service`` modules (the import contracts in ``.importlinter``).  The part limits every
service applies (``common.PART_LIMITS``: ``min_part_width``, ``max_coordinate`` and the outline
precision ``length_tolerance``) are declared once and given to all of them.

Every service and the ping have their own ``MutuallyExclusiveCallbackGroup`` on a
``MultiThreadedExecutor``, so a long plan of one service never queues the requests of another
(the long recognition plans also run in a process of their own: ``recognition_service``).
"""

from __future__ import annotations

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from std_srvs.srv import Trigger

from orienter_nodes.nodes import (
    catalogue_service, orientation_service, recognition_service, registration_service)
from orienter_nodes.nodes.common import declare_parameters, PART_LIMITS
from orienter_nodes.nodes.executable import spin_node
from orienter_nodes.nodes.qos import SERVICE_QOS

SERVICE_MODULES = (orientation_service, registration_service, recognition_service,
                   catalogue_service)

EXECUTOR_THREADS = len(SERVICE_MODULES) + 2
"""One executor thread per callback group: every service, the ping, and the node's default
group (its parameter services)."""


def planner_params():
    """Every parameter the node declares: the part limits, then each service's own."""
    names = {p.name for p in PART_LIMITS}
    return list(PART_LIMITS) + [p for m in SERVICE_MODULES for p in m.PARAMS
                                if p.name not in names]


class PlannerNode(Node):
    """Hosts the plan services; all planning happens in the ROS-free core."""

    def __init__(self, **kwargs) -> None:
        super().__init__('planner', **kwargs)
        self.handlers = []
        self.params = declare_parameters(self, planner_params())
        for module in SERVICE_MODULES:
            self.handlers.append(module.register(self, self.params))
        self.ping = self.create_service(Trigger, '~/ping', self._on_ping,
                                        qos_profile=SERVICE_QOS,
                                        callback_group=MutuallyExclusiveCallbackGroup())
        names = ', '.join(h.service.srv_name for h in self.handlers)
        self.get_logger().info(f'planner ready: {names}')

    def _on_ping(self, request, response):
        response.success = True
        response.message = 'planner ready'
        return response

    def destroy_node(self) -> None:
        for handler in self.handlers:
            handler.close()
        super().destroy_node()


def main(args=None) -> int:
    """Entry point of the ``planner`` executable."""
    return spin_node(PlannerNode, args, lambda: MultiThreadedExecutor(EXECUTOR_THREADS),
                     doc=__doc__, params=planner_params())


if __name__ == '__main__':
    raise SystemExit(main())
