"""Where a client looked for the cell: the hint every "not found" answer ends with.

A client that finds no server is nearly always on another ROS domain or discovery range than
the cell, so the orchestrator's clients and the ``orienter`` CLI both say where they searched
and how to search where the cell runs (``orienter_cell`` prints its domain at start). No ROS
import: the CLI calls this before rclpy is loaded.
"""

from __future__ import annotations

import os


def domain_hint(domain_id) -> str:
    """'searched ROS_DOMAIN_ID=N (discovery range R); ...': where, and how to look elsewhere."""
    scope = os.environ.get('ROS_AUTOMATIC_DISCOVERY_RANGE') or 'SUBNET (the rmw default)'
    return (f'searched ROS_DOMAIN_ID={domain_id} (discovery range {scope}); if the cell runs on '
            'another domain, export ROS_DOMAIN_ID=<the id orienter_cell printed> and retry')
