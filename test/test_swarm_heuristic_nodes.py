"""Integration: the look-ahead heuristics through hex_world and module nodes over DDS.

The world has no list of heuristics of its own (the core's registry validates the name), so a
new heuristic is accepted by ``CheckAdmissible.heuristic``, by the ``Reconfigure`` goal and by
the world's ``default_heuristic`` parameter; the module nodes find the same substrate path as the
core and the run equals the core simulation's.
"""

import random

import pytest

from orienter_nodes.nodes.conversions import cells_from_msg, cells_to_msg
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs, reconfigure
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.swarm.admissibility import check_admissible
from orienter_nodes.swarm.goals import random_admissible_goal
from orienter_nodes.swarm.simulate import simulate

pytestmark = pytest.mark.ros

DEFAULT = 'lookahead_balance'
WORLD = NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                 ros_args=('-p', f'default_heuristic:={DEFAULT}'),
                 ready_services=('/hex/check_admissible',), ready_actions=('/hex/reconfigure',))


def _goal_where_the_heuristic_matters():
    """A small goal whose look-ahead path and run differ from prefer_se's."""
    rng = random.Random(41)
    while True:
        goal = random_admissible_goal(rng.randint(10, 18), rng)
        if check_admissible(goal, heuristic=DEFAULT).path != check_admissible(goal).path and \
                simulate(goal, DEFAULT).rounds != simulate(goal).rounds:
            return sorted(goal)


GOAL = _goal_where_the_heuristic_matters()


@pytest.fixture(scope='module')
def swarm(ros_node, start_nodes):
    return start_nodes(WORLD, *module_host_specs(len(GOAL), 2))


def _check(ros_node, heuristic):
    from orienter_interfaces.srv import CheckAdmissible
    client = ros_node.create_client(CheckAdmissible, '/hex/check_admissible')
    try:
        return call_service(ros_node, client, CheckAdmissible.Request(
            goal=cells_to_msg(GOAL), heuristic=heuristic), timeout=10.0)
    finally:
        ros_node.destroy_client(client)


@pytest.mark.parametrize('heuristic', ['lookahead_balance', 'lookahead_shortest',
                                       'lookahead_longest', ''])
def test_check_admissible_accepts_lookahead_heuristics(ros_node, swarm, heuristic):
    response = _check(ros_node, heuristic)
    used = heuristic or DEFAULT
    assert response.success and response.admissible, response.message
    assert f'heuristic {used}' in response.message
    assert cells_from_msg(response.substrate_path) == \
        list(check_admissible(GOAL, heuristic=used).path)


def test_module_nodes_run_a_lookahead_heuristic_like_the_core(ros_node, swarm):
    accepted, result = reconfigure(ros_node, GOAL, '', 120.0)
    assert accepted and result.success and result.violations == 0, result.message
    assert sorted(cells_from_msg(result.final_cells)) == GOAL
    core = simulate(GOAL, DEFAULT)
    assert (result.rounds, result.moves) == (core.rounds, core.moves)
