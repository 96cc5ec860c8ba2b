"""Node ``hex_world``: true occupancy of the hex lattice and the synchronous rounds.

Interfaces: the ``/hex/...`` rows of the README's interface table; a run is described in the
README's "Hex-module swarm".  Each ``hex/reconfigure`` goal is a ``swarm.run.ReconfigurationRun``
(world, stopping rules, move log) in a ``swarm.gathering.GatheredRun`` (handshake, deadlines, the
end); this node files the modules' intents, publishes sensing, ticks and feedback, and converts,
in callbacks of one single-threaded executor; the action callback awaits the end of its run.
"""

from __future__ import annotations

import random
import traceback

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.node import Node
from rclpy.task import Future

from orienter_interfaces.action import Reconfigure
from orienter_interfaces.msg import ModuleIntent, ModuleSensing, SwarmAssignment, SwarmRound
from orienter_interfaces.srv import CheckAdmissible

from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, guarded, settle_goal
from orienter_nodes.nodes.executable import queued_messages, spin_node
from orienter_nodes.nodes.hex_world_params import PARAMS
from orienter_nodes.nodes.conversions import cells_from_msg, cells_to_msg, check_failure, \
    check_response, module_node_name, move_from_intent, reconfigure_feedback, \
    reconfigure_result, sensing_msg
from orienter_nodes.nodes.process_probe import PublisherProcesses
from orienter_nodes.swarm.placed_goal import GoalRefused, prepare_goal
from orienter_nodes.swarm.gathering import GatheredRun, HANDSHAKE_DONE
from orienter_nodes.swarm.run import ReconfigurationRun

#: Period (s) of the timer that enforces the timeouts while a round is gathered (a round closes
#: when its last intent arrives, not on this timer; each wake-up costs the executor a wait).
WATCHDOG_PERIOD = 0.1


class HexWorldNode(Node):
    """Checks goals and runs one reconfiguration at a time (see the module docstring)."""

    def __init__(self, **kwargs) -> None:
        super().__init__('hex_world', **kwargs)
        self.params = p = declare_parameters(self, PARAMS)
        self.assignment_pub = self.create_publisher(SwarmAssignment, 'hex/assignment',
                                                    qos.SWARM_ASSIGNMENT)
        self.tick_pub = self.create_publisher(SwarmRound, 'hex/round', qos.SWARM_TICK)
        self.sensing_pubs: dict[int, object] = {}
        self.intent_sub = self.create_subscription(ModuleIntent, 'hex/intent', self._on_intent,
                                                   qos.swarm_intent(p['max_modules']))
        self.module_processes = PublisherProcesses(self, 'hex/intent')
        self.check_srv = self.create_service(CheckAdmissible, 'hex/check_admissible',
                                             self._on_check, qos_profile=qos.SERVICE_QOS)
        self.action = ActionServer(self, Reconfigure, 'hex/reconfigure', self._execute,
                                   goal_callback=self._on_goal,
                                   cancel_callback=lambda goal_handle: CancelResponse.ACCEPT,
                                   **qos.ACTION_QOS)
        self.session: GatheredRun | None = None
        self.goal_handle, self.end, self.busy = None, Future(), False    # end: the RunEnding
        self.next_run = random.SystemRandom().randrange(1, 2 ** 31)
        self.watchdog = self.create_timer(WATCHDOG_PERIOD, self._on_watchdog)
        self.get_logger().info('hex_world ready: hex/reconfigure, hex/check_admissible')

    def _prepare(self, request, n: int, admissible_only: bool = True):
        heuristic = request.heuristic or self.params['default_heuristic']
        return heuristic, prepare_goal(cells_from_msg(request.goal), cells_from_msg(request.chain),
                                       n, heuristic, self.params['max_modules'], admissible_only)

    @guarded(check_failure)
    def _on_check(self, request, response):
        try:
            heuristic, prepared = self._prepare(request, request.n, admissible_only=False)
        except GoalRefused as exc:
            return check_failure(response, str(exc), exc.case)
        return check_response(response, prepared, heuristic)

    def _on_goal(self, goal_request):
        if self.busy:
            self.get_logger().warning('rejected a Reconfigure goal: a run is in progress')
            return GoalResponse.REJECT
        self.busy = True
        return GoalResponse.ACCEPT

    async def _execute(self, goal_handle):
        try:
            return await self._run(goal_handle)
        finally:
            self.session = None
            self.busy = False

    async def _run(self, goal_handle):
        log, p = self.get_logger(), self.params
        try:
            heuristic, prepared = self._prepare(goal_handle.request, 0)
        except GoalRefused as exc:
            log.warning(f'refused reconfiguration goal before any module moved: {exc}')
            settle_goal(goal_handle, False, self, 'hex/reconfigure', f'refused: {exc}')
            return Reconfigure.Result(message=f'refused: {exc}')
        run = ReconfigurationRun(prepared.goal, goal_handle.request.max_rounds or None,
                                 p['stall_rounds'], prepared.placement, log_moves=True)
        run_id, self.next_run = self.next_run, self.next_run % (2 ** 32 - 1) + 1
        for i in range(len(self.sensing_pubs), run.n):               # ids 0.. have one each
            self.sensing_pubs[i] = self.create_publisher(
                ModuleSensing, f'hex/module_{i}/sensing', qos.SWARM_SENSING)
        self.assignment_pub.publish(SwarmAssignment(
            run=run_id, n=run.n, goal=cells_to_msg(sorted(run.goal)), heuristic=heuristic))
        log.info(f'run {run_id}: {run.n} modules, heuristic {heuristic}, substrate path '
                 f'{len(prepared.admissibility.path)} cells; waiting for the modules')
        self.goal_handle, self.end = goal_handle, Future()
        self.session = GatheredRun(run_id, run, p['assignment_timeout'], p['round_timeout'],
                                   p['max_logged_violations'], alive_grace=p['alive_grace'])
        ending = await self.end
        if ending.success:      # rclpy: one call site, one severity
            log.info(f'run {run_id}: {ending.message}')
        else:
            log.error(f'run {run_id}: {ending.message}')
        settle_goal(goal_handle, ending.success, self, 'hex/reconfigure', ending.message)
        message = f'{ending.message}; {prepared.orientation_message()}'
        return reconfigure_result(run_id, run, ending.success, message, ending.unresponsive)

    def _on_intent(self, msg: ModuleIntent) -> None:
        """File an intent and those queued behind it (a round's intents come in a burst)."""
        for intent in (msg, *queued_messages(self.intent_sub)):
            g = self.session
            if g is not None and g.accepts(intent.run, intent.round):
                g.round.add(intent.module_id, intent)  # else stale, early or foreign
        self._on_watchdog()

    def _on_watchdog(self) -> None:
        """Close the round being gathered once it is complete or overdue (``GatheredRun``)."""
        g = self.session
        if g is None:
            return
        try:
            closed = g.close_round(lambda: all(
                self.sensing_pubs[i].get_subscription_count() > 0 for i in range(g.run.n)),
                lambda: self._lost_modules(g.run.n))
            if closed is not None and closed[0] == HANDSHAKE_DONE:
                self.module_processes.learn()
                self.get_logger().info(f'run {g.id}: all {g.run.n} modules ready after '
                                       f'{g.elapsed():.2f} s')
                self._start_round(g)
            elif closed is not None:
                self._step(g, closed[1])
        except Exception as exc:  # noqa: B902 - a node must never die on one run
            self.get_logger().error(f'run {g.id}: internal error: {exc}\n'
                                    f'{traceback.format_exc()}')
            g.finish(False, f'internal error: {type(exc).__name__}: {exc}')
        if g.ending is not None and not self.end.done():
            self.end.set_result(g.ending)

    def _lost_modules(self, n: int) -> list[int]:
        """The modules of the run whose host process is known to be gone."""
        ids = {module_node_name(i): i for i in range(n)}
        return [ids[name] for name in self.module_processes.gone(ids)]

    def _step(self, g: GatheredRun, gathered) -> None:
        log, p, world = self.get_logger(), self.params, g.run.world
        report, to_log = g.step(gathered, move_from_intent, self.goal_handle.is_cancel_requested)
        r = report.round
        for v in to_log:
            log.warning(f'run {g.id} round {r}: rejected move of module {v.move.module_id}: '
                        f'{v.reason}')
        if r % p['feedback_every'] == 0 or report.complete:
            self.goal_handle.publish_feedback(
                reconfigure_feedback(report, world, gathered.intents))
        if p['log_every'] and r % p['log_every'] == 0:
            log.info(f'run {g.id} round {r}: {g.run.message()}')
        if g.ending is None:
            self._start_round(g)

    def _start_round(self, g: GatheredRun) -> None:
        """Send every module its sensing for the next round and the tick; gather the intents."""
        run, r = g.run, g.next_round()
        for i in range(run.n):
            self.sensing_pubs[i].publish(sensing_msg(g.id, r, *run.sensing(i)))
        self.tick_pub.publish(SwarmRound(run=g.id, round=r, n=run.n, moves=run.world.moves,
                                         violations=run.world.violations))


def main(args=None) -> int:
    """Entry point of the ``hex_world`` executable."""
    return spin_node(HexWorldNode, args, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
