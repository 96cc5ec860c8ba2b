"""Integration: hex_world and module host processes over DDS.

* the 12-module default goal is reached by real module nodes in 2 processes: 0 violations,
  final cells equal the goal, and the replayed move log matches the core simulation's totals;
* a rotated placement of the same goal is normalised and the final cells come back in the user's
  frame;
* an inadmissible goal is refused before any module moves (no assignment is published);
* a module process killed mid-run is reported within a few seconds, by the ids of exactly its
  modules, the action returns, the other module processes keep running, and after restarting the
  killed one a new run works;
* CheckAdmissible refuses duplicates, a disconnected goal, a wrong size, an overlap with the
  chain, and inadmissible goals with the case and cell.
"""

import time

import pytest

from orienter_nodes.nodes.conversions import cells_from_msg, cells_to_msg
from orienter_nodes.orchestrator.ros_client import call_service
from orienter_nodes.orchestrator.scenarios.swarm import module_host_specs, reconfigure
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.goals import default_goal
from orienter_nodes.swarm.lattice import neighbour, NW
from orienter_nodes.swarm.placement import _rotate
from orienter_nodes.swarm.run import replay_frames
from orienter_nodes.swarm.simulate import simulate
from support import ready_for_goals

pytestmark = pytest.mark.ros

N = 12
ROUND_TIMEOUT = 1.0
WORLD = NodeSpec('hex_world', 'orienter_nodes.nodes.hex_world_node', 'config/hex_world.yaml',
                 ros_args=('-p', f'round_timeout:={ROUND_TIMEOUT}'),
                 ready_services=('/hex/check_admissible',), ready_actions=('/hex/reconfigure',))
HOSTS = module_host_specs(N, 2)
#: Detection bound asserted for a killed module process: round_timeout plus slack for the
#: round in flight and for DDS. Usually the world reports after round_timeout (1.0 s measured);
#: now and then its reliable publishes towards the dead process's readers stall for a few seconds
#: before Fast DDS gives up on them (5.0 s measured once on the loaded 2-core machine).
DETECTION_BOUND = ROUND_TIMEOUT + 6.0


@pytest.fixture(scope='module')
def swarm(ros_node, start_nodes):
    return start_nodes(WORLD, *HOSTS)


@pytest.fixture(scope='module')
def check(ros_node, swarm):
    from orienter_interfaces.srv import CheckAdmissible
    client = ros_node.create_client(CheckAdmissible, '/hex/check_admissible')

    def call(goal, n=0, chain=()):
        return call_service(ros_node, client, CheckAdmissible.Request(
            goal=cells_to_msg(goal), chain=cells_to_msg(chain), n=n), timeout=10.0)
    return call


def test_twelve_module_goal_reached_by_module_nodes(ros_node, swarm):
    feedback = []
    accepted, result = reconfigure(ros_node, default_goal(), 'prefer_se', 120.0,
                                   lambda msg: feedback.append(msg.feedback.round))
    assert accepted and result.success, result.message
    assert result.violations == 0 and result.stalls == 0
    final = cells_from_msg(result.final_cells)
    assert sorted(final) == sorted(default_goal())
    core = simulate(default_goal(), 'prefer_se', record=True)
    assert (result.rounds, result.moves) == (core.rounds, core.moves)
    # the same moves as the core, round by round and module by module (the world logs a round's
    # moves in the order the intents arrived)
    assert sorted((m.round, m.module_id, m.direction, (m.pivot.x, m.pivot.y))
                  for m in result.accepted_moves) == \
        sorted((r, m.module_id, m.direction, tuple(m.pivot)) for r, m in core.accepted_moves)
    frames = replay_frames(chain_cells(N), [(m.round, m.module_id, m.direction)
                                            for m in result.accepted_moves], result.rounds)
    assert list(frames[-1]) == final and len(result.accepted_moves) == result.moves
    # feedback is a separate topic and may trail the result: check what has arrived
    assert feedback and feedback == sorted(feedback) and max(feedback) <= result.rounds


def test_every_module_node_hears_only_the_assignment_and_its_own_sensing(ros_node, swarm):
    """The paper's model on the graph: module i subscribes to /hex/assignment and
    /hex/module_i/sensing and nothing else, and publishes only intents (plus its host's
    diagnostics and rclpy's parameter events)."""
    import rclpy
    names = [f'hex_module_{i}' for i in range(N)]
    deadline = time.monotonic() + 30.0
    while not set(names) <= set(ros_node.get_node_names()) and time.monotonic() < deadline:
        rclpy.spin_once(ros_node, timeout_sec=0.1)
    for i, name in enumerate(names):
        subscribed = {topic for topic, _ in
                      ros_node.get_subscriber_names_and_types_by_node(name, '/')}
        assert subscribed == {'/hex/assignment', f'/hex/module_{i}/sensing'}, (name, subscribed)
        published = {topic for topic, _ in
                     ros_node.get_publisher_names_and_types_by_node(name, '/')}
        assert '/hex/intent' in published, (name, published)
        assert published <= {'/hex/intent', '/diagnostics', '/parameter_events'}, published
    for i in range(N):                      # and each sensing topic has exactly one reader
        readers = ros_node.get_subscriptions_info_by_topic(f'/hex/module_{i}/sensing')
        assert [r.node_name for r in readers] == [f'hex_module_{i}'], readers


def test_rotated_placement_is_normalised_and_mapped_back(ros_node, swarm):
    from rclpy.action import ActionClient
    from orienter_interfaces.action import Reconfigure
    from orienter_nodes.orchestrator.ros_client import run_action
    turns = 2
    goal = [(_rotate(c, turns)[0] + 5, _rotate(c, turns)[1] - 3) for c in default_goal()]
    chain = [(_rotate(c, turns)[0] + 5, _rotate(c, turns)[1] - 3) for c in chain_cells(N)]
    client = ActionClient(ros_node, Reconfigure, '/hex/reconfigure')
    accepted, result = run_action(ros_node, client, Reconfigure.Goal(
        goal=cells_to_msg(goal), chain=cells_to_msg(chain)), timeout=120.0)
    client.destroy()
    assert accepted and result.success, result.message
    assert result.violations == 0
    assert sorted(cells_from_msg(result.final_cells)) == sorted(goal)


def test_inadmissible_goal_refused_before_any_module_moves(ros_node, swarm):
    from orienter_interfaces.msg import SwarmRound
    ticks = []
    sub = ros_node.create_subscription(SwarmRound, '/hex/round', ticks.append, 10)
    hook = [(-1, 1), (0, 0), (1, 0)] + [(k, 1) for k in range(1, N - 2)]   # Case 1, any chain
    accepted, result = reconfigure(ros_node, hook, '', 30.0)
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        import rclpy
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    ros_node.destroy_subscription(sub)
    assert accepted and not result.success
    assert 'refused' in result.message and 'Case 1' in result.message
    assert result.rounds == 0 and result.moves == 0 and not result.accepted_moves
    assert ticks == []


@pytest.mark.parametrize('goal, n, words', [
    (list(default_goal()[:11]) + [(0, 0)], 12, ['duplicate', '(0, 0)']),
    ([(0, 0), (1, -1), (2, -2), (5, -5)], 0, ['disconnected', '(5, -5)']),
    (list(default_goal()), 13, ['12 distinct cells', '13 modules']),
    ([(0, 0), (0, 2), (1, -1), (2, -2)], 0, ['overlap the chain', '(0, 2)']),
])
def test_check_admissible_refuses_malformed_goals_with_reasons(check, goal, n, words):
    response = check(goal, n)
    assert not response.success and not response.admissible
    assert response.refusal_case == 'invalid_goal'
    for word in words:
        assert word in response.message


def test_check_admissible_reports_case_cell_and_chain_orientation(check):
    refused = check([(-1, 1), (0, 0), (1, 0), (1, 1), (2, 1)])      # no orientation admits it
    assert refused.success and not refused.admissible
    assert refused.refusal_case == 'case1' and refused.has_refusal_cell
    assert (refused.refusal_cell.x, refused.refusal_cell.y) == (1, -1)
    assert 'chain orientations tried' in refused.message
    ne_chain = check([(k, 0) for k in range(6)])          # admissible for a turned chain only
    assert ne_chain.success and ne_chain.admissible
    assert 'chain reoriented' in ne_chain.message and 'NW from (0, 0)' in ne_chain.message
    assert ne_chain.chain_reoriented and ne_chain.chain_orientation == 'NW from (0, 0)'
    walk = [(0, 0)]                         # the chain used: 6 cells NW from the touching end
    while len(walk) < 6:
        walk.append(neighbour(walk[-1], NW))
    assert sorted(cells_from_msg(ne_chain.chain_used)) == sorted(walk)
    ok = check(default_goal())
    assert ok.success and ok.admissible and 'chain as given: it runs N from (0, 0)' in ok.message
    assert not ok.chain_reoriented and ok.chain_orientation == 'N from (0, 0)'
    assert cells_from_msg(ok.chain_used) == list(chain_cells(N))
    assert cells_from_msg(ok.substrate_path) == [(0, 1), (0, 0), (1, -1), (2, -2), (3, -2),
                                                 (4, -3), (5, -4), (6, -4)]
    placed = check([(x + 1, y) for x, y in default_goal()], chain=[(1, y) for y in range(N)])
    assert placed.success and placed.admissible
    assert cells_from_msg(placed.substrate_path)[1] == (1, 0)


def test_killed_module_process_is_detected_and_reported(ros_node, swarm):
    """Kill one host mid-run; the world reports its modules within DETECTION_BOUND s."""
    from rclpy.action import ActionClient
    from orienter_interfaces.action import Reconfigure
    import rclpy
    victim = HOSTS[1]
    client = ActionClient(ros_node, Reconfigure, '/hex/reconfigure')
    ready_for_goals(ros_node, client)
    rounds = []
    send = client.send_goal_async(Reconfigure.Goal(goal=cells_to_msg(default_goal())),
                                  feedback_callback=lambda m: rounds.append(m.feedback.round))
    rclpy.spin_until_future_complete(ros_node, send, timeout_sec=10.0)
    future = send.result().get_result_async()
    deadline = time.monotonic() + 60.0
    while (not rounds or rounds[-1] < 5) and time.monotonic() < deadline:
        rclpy.spin_once(ros_node, timeout_sec=0.05)
    assert rounds and rounds[-1] >= 5, f'no feedback up to round 5 within 60 s: {rounds}'
    swarm.processes[victim.name].kill()
    killed_at = time.monotonic()
    swarm.processes[victim.name].expected_exit = True
    rclpy.spin_until_future_complete(ros_node, future, timeout_sec=30.0)
    detected = time.monotonic() - killed_at
    assert future.done(), 'the world did not finish the run after a module process died'
    result = future.result().result
    assert not result.success and 'stopped answering' in result.message, \
        (future.result().status, '\n'.join(swarm.processes['hex_world'].last_lines(30)))
    # exactly the killed host's modules, and none of the live host's (late or not)
    lost = list(result.unresponsive_modules)
    assert lost == list(range(6, 12)), lost
    assert detected < DETECTION_BOUND
    assert swarm.processes[HOSTS[0].name].returncode() is None   # the others did not die
    # the log line travels through the world's stdout pipe, the result through DDS: either may
    # arrive first, so give the log a moment
    deadline = time.monotonic() + 5.0
    while True:
        log = swarm.processes['hex_world'].last_lines(40)
        if any('stopped answering' in line and str(lost) in line for line in log) or \
                time.monotonic() > deadline:
            break
        time.sleep(0.05)
    assert any('stopped answering' in line and str(lost) in line for line in log), log
    # the surviving host is not stuck: restart the killed one and run again
    swarm.stop(victim.name)
    swarm.start(victim)
    accepted, again = reconfigure(ros_node, default_goal(), '', 120.0)
    client.destroy()
    assert accepted and again.success, again.message
    assert again.violations == 0
