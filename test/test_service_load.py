"""Every call to ``/plan_orientation`` is answered while 8 client processes call it in a loop.

The planner runs in its own process as the cell starts it; the clients are separate processes
(``bench/load_clients.py``, the service-load benchmark's clients) on the cell's service QoS.
With rmw's default service QoS on the clients (``run_load(default_qos=True)``) this load lost
calls within seconds on the 2-core development machine (see ``nodes.qos``); the per-call
timeout is generous so that a busy machine fails the test by a lost call only, never by
latency.
"""

import pytest

from orienter_nodes.orchestrator.supervisor import NodeSpec
from support import bench_module

pytestmark = [pytest.mark.ros, pytest.mark.slow]

CLIENTS = 8
DURATION = 20.0     # s of load
CALL_TIMEOUT = 30.0  # s before an unanswered call counts as lost


@pytest.fixture(scope='module')
def planner(start_nodes):
    return start_nodes(NodeSpec('planner', 'orienter_nodes.nodes.planner_node',
                                'config/planner.yaml', ros_args=('--log-level', 'warn'),
                                ready_services=('/plan_orientation',)))


def test_eight_clients_in_a_loop_lose_no_call(planner):
    result = bench_module('load_clients').run_load(CLIENTS, DURATION, timeout=CALL_TIMEOUT)
    planner.check()
    assert result.calls >= 10 * CLIENTS, result.row()     # the load did happen
    assert result.lost == [], f'lost (client, call, sent at s): {result.lost}'
