"""Shared pytest configuration.

* Hypothesis runs derandomized so that CI is repeatable; a failing example is still shrunk and
  printed.
* Every test run gets its own ROS domain: ``ORIENTER_TEST_DOMAIN_ID`` if set, else an exported
  ``ROS_DOMAIN_ID``, else one chosen from the process id (10..99, so that parallel runs differ),
  plus k in worker k of ``pytest -n`` (``make test`` runs two workers, a module each at a time),
  and discovery stays on this host
  (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``), so parallel runs never see each other's nodes.
  Both are set here, before anything imports rclpy, and inherited by every node process a test
  starts.
* ``FIRST_MODULES`` run first and ``LAST_MODULES`` last (see there).
* Fixtures ``ros_node`` (this process's client node), ``start_nodes`` (node processes started
  and supervised by the orchestrator's own ``Cell``) and ``recognize_part_action`` (a client of
  ``/recognize_part``) serve the integration tests; ``planner`` and ``gripper`` are those two
  nodes behind supervised clients (``node_clients``), for the modules that fuzz and probe them
  (a module may define its own fixture of the same name instead).
"""

import os
import pathlib

from hypothesis import HealthCheck, settings
import pytest

from orienter_nodes.nodes.dds_profile import use_project_profile

settings.register_profile(
    'ci', deadline=None, derandomize=True, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow])
settings.register_profile('dev', deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))

XDIST_WORKER = os.environ.get('PYTEST_XDIST_WORKER', '')
"""'gw0', 'gw1', ... in a worker of ``pytest -n N`` (``make test`` runs two), else ''."""
TEST_DOMAIN_ID = int(os.environ.get('ORIENTER_TEST_DOMAIN_ID')
                     or os.environ.get('ROS_DOMAIN_ID') or 10 + os.getpid() % 90) \
    + (int(XDIST_WORKER[2:]) if XDIST_WORKER.startswith('gw') else 0)
"""The run's domain; worker k of ``pytest -n`` takes the next k-th one (the controller has
exported the first), so the workers' nodes never meet."""
os.environ['ROS_DOMAIN_ID'] = str(TEST_DOMAIN_ID)
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_LOCALHOST_ONLY', None)
use_project_profile()       # the DDS profile of the product (orienter_nodes/nodes/dds_profile.py)

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture(scope='session')
def _rclpy_session():
    """rclpy initialised once per test run, on the run's private domain."""
    rclpy = pytest.importorskip('rclpy')
    rclpy.init(args=[], domain_id=TEST_DOMAIN_ID)
    yield rclpy
    rclpy.try_shutdown()


@pytest.fixture(scope='module')
def ros_node(_rclpy_session):
    """This test module's own client node: whatever a module creates on it (publishers,
    services, stand-in simulators) is destroyed with it, so modules cannot leak into each other."""
    name = os.environ.get('PYTEST_CURRENT_TEST', 'test').split('::')[0]
    node = _rclpy_session.create_node(
        'test_' + ''.join(c if c.isalnum() else '_' for c in pathlib.Path(name).stem))
    yield node
    node.destroy_node()


@pytest.fixture(scope='module')
def start_nodes(ros_node, tmp_path_factory):
    """Start node processes (``NodeSpec``s) and wait until they are ready.

    Returns ``start(*specs, timeout=30) -> Cell``; every process is stopped at the end of the test
    module, so a module shares its nodes between its tests.
    """
    from orienter_nodes.orchestrator.supervisor import Cell, wait_until_ready
    cells = []

    def start(*specs, timeout=30.0):
        cell = Cell(REPO_ROOT, TEST_DOMAIN_ID, tmp_path_factory.mktemp('logs'))
        cells.append(cell)
        for spec in specs:
            cell.start(spec)
        wait_until_ready(ros_node, cell, specs, timeout, progress=lambda m: None)
        return cell

    yield start
    for cell in cells:
        cell.shutdown()


@pytest.fixture(scope='module')
def recognize_part_action(ros_node):
    """An action client of ``/recognize_part`` on ``ros_node`` (the cell's action QoS)."""
    from orienter_interfaces.action import RecognizePart
    from orienter_nodes.orchestrator.ros_client import action_client
    client = action_client(ros_node, RecognizePart, '/recognize_part')
    yield client
    client.destroy()


@pytest.fixture(scope='module')
def planner(ros_node, start_nodes):
    """``planner(service, request)``: a supervised planner process (``node_clients.PLANNER``)
    and one of its three services; a crash or hang fails the call and restarts the planner."""
    from node_clients import planner_services
    return planner_services(ros_node, start_nodes)


@pytest.fixture(scope='module')
def gripper(ros_node, start_nodes):
    """A supervised gripper process, as fast as possible, and its client
    (``node_clients.Gripper``)."""
    from node_clients import Gripper
    return Gripper(ros_node, start_nodes)


FIRST_MODULES = ('test_demo_recording.py',)
"""Run before the rest: the recorded demo, the acceptance run of ``make demo``."""
LAST_MODULES = ('test_cell_faults.py',)
"""Run after the rest: the module that kills node processes in the middle of a cell's run.  In
the modules after it, discovery on the run's domain was slow for minutes (seen on a 2-core
machine: the recorded demo took 536 s instead of 70 s, a hull sensor matched the belt only
after 30 s), as if the killed participants' traces still had to be worked off."""


def pytest_collection_modifyitems(items):
    """``FIRST_MODULES`` to the front, ``LAST_MODULES`` to the back (a stable sort)."""
    items.sort(key=lambda item: (item.path.name not in FIRST_MODULES)
               + (item.path.name in LAST_MODULES))
