"""The base of the plan services' handlers (``catalogue_service``, ``orientation_service``,
``recognition_service``, ``registration_service``): one class per service, which the planner
node registers on itself."""

from __future__ import annotations

from typing import Any

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from orienter_nodes.nodes.parameters import LiveParameters
from orienter_nodes.nodes.qos import SERVICE_QOS


class ServiceHandler:
    """Base of a service module's handler: the node (for logging), its parameter values and,
    once created, its ``service``.

    Subclasses name their service (``srv_type``, ``srv_name``), implement
    ``handle(self, request, response)``, decorated with ``@guarded(fail)``, and ``close()`` when
    they hold something to release when the node goes.
    """

    srv_type: Any = None
    srv_name: str = ''

    @classmethod
    def register(cls, node: Node, params: dict[str, Any]) -> ServiceHandler:
        """Create the service on ``node`` and return its handler (whose ``service`` it is).

        ``SERVICE_QOS``: no request lost under load; its own callback group, so a long request
        of another service on the node never delays this one.
        """
        handler = cls(node, params)
        handler.service = node.create_service(
            cls.srv_type, cls.srv_name, handler.handle, qos_profile=SERVICE_QOS,
            callback_group=MutuallyExclusiveCallbackGroup())
        return handler

    def __init__(self, node: Node, params: dict[str, Any]) -> None:
        self.node = node
        self.params = params if isinstance(params, LiveParameters) else LiveParameters(params)
        self.service = None

    def get_logger(self):
        return self.node.get_logger()

    def close(self) -> None:
        """Release what the handler holds (nothing here)."""
