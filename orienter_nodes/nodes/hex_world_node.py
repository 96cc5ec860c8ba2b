"""Node ``hex_world``: true occupancy of the hex lattice and the synchronous rounds.

Interfaces: the ``/hex/...`` rows of the README's interface table; a run is described in the
README's "Hex-module swarm".  Each ``hex/reconfigure`` goal is one ``swarm.run.ReconfigurationRun``
(world, stopping rules, move log); this node gathers the modules' intents, asks the run to step,
publishes sensing, ticks and feedback, and converts.  All of it happens in callbacks of the
single-threaded executor; the action callback only awaits the end of its run.
"""

from __future__ import annotations

import random
import time
import traceback

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.node import Node
from rclpy.task import Future

from orienter_interfaces.action import Reconfigure
from orienter_interfaces.msg import ModuleIntent, ModuleSensing, SwarmAssignment, SwarmRound
from orienter_interfaces.srv import CheckAdmissible

from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, spin_node
from orienter_nodes.nodes.conversions import cells_from_msg, cells_to_msg, check_response, \
    move_from_intent, reconfigure_result, sensing_msg
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.placed_goal import GoalRefused, INVALID_REQUEST, prepare_goal
from orienter_nodes.swarm.run import COMPLETE, ReconfigurationRun, RoundIntents
from orienter_nodes.swarm.world import STALL_ROUNDS

PARAMS = (
    Param('max_modules', 1000, 'Largest swarm (goal cells, chain cells) a request may use.',
          2, 100_000),
    Param('round_timeout', 2.0,
          'Seconds the world waits for every module\'s intent in a round; a module that has not '
          'answered by then is declared unresponsive and the run is aborted. This bounds how long '
          'a killed module process goes unnoticed.', 0.05, 600.0),
    Param('assignment_timeout', 30.0,
          'Seconds to wait, before round 1, until every module has acknowledged the assignment '
          'and subscribed to its sensing topic (module processes may still be starting).',
          0.1, 3600.0),
    Param('stall_rounds', STALL_ROUNDS,
          'Consecutive rounds without an accepted move (while incomplete) that end a run as '
          'stalled.', 1, 10_000),
    Param('default_heuristic', DEFAULT_HEURISTIC,
          'Substrate-path heuristic when a request leaves it empty (prefer_se, prefer_ne, '
          'balance, straight).'),
    Param('feedback_every', 1, 'Rounds between two action feedback messages.', 1, 100_000),
    Param('log_every', 50, 'Rounds between two progress lines in the log (0 = none).',
          0, 1_000_000),
    Param('max_logged_violations', 20, 'Violations logged with their reason per run.',
          0, 100_000),
)

#: Period (s) of the timer that enforces the timeouts while a round is gathered.
WATCHDOG_PERIOD = 0.02


def _fail_check(response, message: str):
    fail(response, message)
    response.admissible = False
    response.refusal_case = 'internal_error' if message.startswith('internal') else \
        INVALID_REQUEST
    return response


class _Session:
    """One Reconfigure goal in progress: its run, the round being gathered, and its end."""

    def __init__(self, run_id: int, goal_handle, run: ReconfigurationRun) -> None:
        self.id, self.goal_handle, self.run = run_id, goal_handle, run
        self.round: RoundIntents | None = None      # being gathered; round 0 = the handshake
        self.started, self.logged_violations = time.monotonic(), 0
        self.end = Future()                         # (success, message, unresponsive modules)

    def finish(self, success: bool, message: str, unresponsive=()) -> None:
        self.round = None
        self.end.set_result((success, message, sorted(unresponsive)))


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
        self.check_srv = self.create_service(CheckAdmissible, 'hex/check_admissible',
                                             self._on_check, qos_profile=qos.SERVICE_QOS)
        self.action = ActionServer(self, Reconfigure, 'hex/reconfigure', self._execute,
                                   goal_callback=self._on_goal,
                                   cancel_callback=lambda goal_handle: CancelResponse.ACCEPT,
                                   **qos.ACTION_QOS)
        self.session: _Session | None = None
        self.busy = False
        self.next_run = random.SystemRandom().randrange(1, 2 ** 31)
        self.watchdog = self.create_timer(WATCHDOG_PERIOD, self._on_watchdog)
        self.get_logger().info('hex_world ready: hex/reconfigure, hex/check_admissible')

    def _prepare(self, request, n: int, admissible_only: bool = True):
        heuristic = request.heuristic or self.params['default_heuristic']
        return heuristic, prepare_goal(cells_from_msg(request.goal), cells_from_msg(request.chain),
                                       n, heuristic, self.params['max_modules'], admissible_only)

    @guarded(_fail_check)
    def _on_check(self, request, response):
        try:
            heuristic, prepared = self._prepare(request, request.n, admissible_only=False)
        except GoalRefused as exc:
            _fail_check(response, str(exc)).refusal_case = exc.case
            return response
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
        log = self.get_logger()
        try:
            heuristic, prepared = self._prepare(goal_handle.request, 0)
        except GoalRefused as exc:
            log.warning(f'refused reconfiguration goal before any module moved: {exc}')
            goal_handle.abort()
            return Reconfigure.Result(message=f'refused: {exc}')
        run = ReconfigurationRun(prepared.goal, goal_handle.request.max_rounds or None,
                                 self.params['stall_rounds'], prepared.placement, log_moves=True)
        s = self.session = _Session(self.next_run, goal_handle, run)
        self.next_run = self.next_run % (2 ** 32 - 1) + 1
        for i in range(len(self.sensing_pubs), run.n):               # ids 0.. have one each
            self.sensing_pubs[i] = self.create_publisher(
                ModuleSensing, f'hex/module_{i}/sensing', qos.SWARM_SENSING)
        self.assignment_pub.publish(SwarmAssignment(
            run=s.id, n=run.n, goal=cells_to_msg(sorted(run.goal)), heuristic=heuristic))
        log.info(f'run {s.id}: {run.n} modules, heuristic {heuristic}, substrate path '
                 f'{len(prepared.admissibility.path)} cells, {prepared.orientation_message()}; '
                 'waiting for the modules')
        s.round = RoundIntents(0, run.n, self.params['assignment_timeout'])
        success, message, unresponsive = await s.end
        if success:
            log.info(f'run {s.id}: {message}')
            goal_handle.succeed()
        else:
            log.error(f'run {s.id}: {message}')
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
            else:
                goal_handle.abort()
        message = f'{message}; {prepared.orientation_message()}'
        return reconfigure_result(s.id, run, success, message, unresponsive)

    def _on_intent(self, msg: ModuleIntent) -> None:
        s = self.session
        if s is not None and s.round is not None and (msg.run, msg.round) == (s.id, s.round.round):
            s.round.add(msg.module_id, msg)          # anything else is stale, early or foreign
            self._on_watchdog()

    def _on_watchdog(self) -> None:
        """End the round being gathered once it is complete (round 0: and every module's sensing
        topic has its subscriber) or overdue."""
        s = self.session
        if s is None or s.round is None:
            return
        ready = s.round.complete and (s.round.round > 0 or all(
            self.sensing_pubs[i].get_subscription_count() > 0 for i in range(s.run.n)))
        if not ready and not s.round.overdue():
            return
        try:
            self._end_round(s, ready)
        except Exception as exc:  # noqa: B902 - a node must never die on one run
            self.get_logger().error(f'run {s.id}: internal error: {exc}\n{traceback.format_exc()}')
            if not s.end.done():
                s.finish(False, f'internal error: {type(exc).__name__}: {exc}')

    def _end_round(self, s: _Session, ready: bool) -> None:
        number, missing = s.round.round, s.round.missing()
        timeout = self.params['assignment_timeout']
        if number == 0 and missing:
            s.finish(False, f'modules {missing} did not acknowledge the assignment within '
                     f'{timeout:g} s (parameter assignment_timeout; are their processes '
                     'running?); no module moved', missing)
        elif number == 0 and not ready:
            s.finish(False, 'not every module subscribed to its sensing topic within '
                     f'{timeout:g} s; no module moved')
        elif missing:
            s.finish(False, f'module(s) {missing} stopped answering: no intent for round '
                     f'{number} within {self.params["round_timeout"]:g} s (parameter '
                     'round_timeout); run aborted', missing)
        elif number == 0:
            self.get_logger().info(f'run {s.id}: all {s.run.n} modules ready after '
                                   f'{time.monotonic() - s.started:.2f} s')
            self._start_round(s)
        else:
            self._step(s, s.round)

    def _step(self, s: _Session, gathered: RoundIntents) -> None:
        run, world, log, p = s.run, s.run.world, self.get_logger(), self.params
        report = run.step({i: move_from_intent(m) for i, m in gathered.intents.items()},
                          [m for m in map(move_from_intent, gathered.extra) if m is not None])
        r = report.round
        for v in report.rejected[:p['max_logged_violations'] - s.logged_violations]:
            log.warning(f'run {s.id} round {r}: rejected move of module {v.move.module_id}: '
                        f'{v.reason}')
            s.logged_violations += 1
        if r % p['feedback_every'] == 0 or report.complete:
            s.goal_handle.publish_feedback(Reconfigure.Feedback(
                round=r, moves=world.moves, violations=world.violations,
                modules_done=sum(1 for m in gathered.intents.values() if m.done)))
        if p['log_every'] and r % p['log_every'] == 0:
            log.info(f'run {s.id} round {r}: {world.moves} moves, {world.violations} violations, '
                     f'{world.on_goal}/{run.n} goal cells filled')
        if run.outcome is not None:
            s.finish(run.outcome == COMPLETE, run.message(time.monotonic() - s.started))
        elif s.goal_handle.is_cancel_requested:
            s.finish(False, f'canceled at round {r}')
        else:
            self._start_round(s)

    def _start_round(self, s: _Session) -> None:
        """Send every module its sensing for the next round and the tick; gather the intents."""
        run, r = s.run, s.run.round + 1
        for i in range(run.n):
            self.sensing_pubs[i].publish(sensing_msg(s.id, r, *run.sensing(i)))
        self.tick_pub.publish(SwarmRound(run=s.id, round=r, n=run.n, moves=run.world.moves,
                                         violations=run.world.violations))
        s.round = RoundIntents(r, run.n, self.params['round_timeout'])


def main(args=None) -> int:
    """Entry point of the ``hex_world`` executable."""
    return spin_node(HexWorldNode, args, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
