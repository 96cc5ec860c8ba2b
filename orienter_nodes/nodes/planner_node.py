"""Node ``planner``: the cell's plan services.

Interfaces: the rows of node ``planner`` in the README's "Interfaces" table (``plan_orientation``,
``plan_registration_mark``, ``plan_recognition`` and the health check ``~/ping``; relative names,
so a namespace or remap moves them).

Each service lives in its own module (``orientation_service`` ...) exposing
``PARAMS`` (its parameters) and ``register(node, params)``; this node only declares the parameters
and registers the services, so adding a service is one line in ``SERVICE_MODULES``.  It is the
one node module that imports ``*_service`` modules (the import contracts in ``.importlinter``).
"""

from __future__ import annotations

from rclpy.node import Node
from std_srvs.srv import Trigger

from orienter_nodes.nodes import orientation_service, recognition_service, registration_service
from orienter_nodes.nodes.common import declare_parameters, spin_node

SERVICE_MODULES = (orientation_service, registration_service, recognition_service)


class PlannerNode(Node):
    """Hosts the plan services; all planning happens in the ROS-free core."""

    def __init__(self, **kwargs) -> None:
        super().__init__('planner', **kwargs)
        self.plan_services = []
        for module in SERVICE_MODULES:
            params = declare_parameters(self, module.PARAMS)
            self.plan_services.append(module.register(self, params))
        self.ping = self.create_service(Trigger, '~/ping', self._on_ping)
        names = ', '.join(s.srv_name for s in self.plan_services)
        self.get_logger().info(f'planner ready: {names}')

    def _on_ping(self, request, response):
        response.success = True
        response.message = 'planner ready'
        return response


def main(args=None) -> int:
    """Entry point of the ``planner`` executable."""
    return spin_node(PlannerNode, args, doc=__doc__,
                     params=[p for m in SERVICE_MODULES for p in m.PARAMS])


if __name__ == '__main__':
    raise SystemExit(main())
