"""Node ``hex_world``: true occupancy of the hex lattice and the synchronous rounds (hex.md 1.3).

Interfaces (relative names; QoS in brackets):

* action ``hex/reconfigure`` (orienter_interfaces/action/Reconfigure): one run from the straight
  chain to a goal; one run at a time (a second goal is rejected while one runs).
* service ``hex/check_admissible`` (orienter_interfaces/srv/CheckAdmissible).
* publishes ``hex/assignment`` (SwarmAssignment) [reliable, transient local, depth 1]: n, the
  canonical goal and the heuristic of the run, all the global knowledge a module gets
  (hex.md 3.1).
* publishes ``hex/round`` (SwarmRound) [reliable, volatile, depth 10]: the round tick.
* publishes ``hex/module_<id>/sensing`` (ModuleSensing) [reliable, volatile, depth 2], one topic
  per module, so a module receives only its own cell and six contact sensors.
* subscribes ``hex/intent`` (ModuleIntent) [reliable, transient local, depth max_modules]: every
  module's intent for every round (module -> world only; modules never hear each other).

Run protocol (ROS mirror of ``swarm.world``):

1. The goal is normalised to the paper's placement and checked (``hex_common.prepare_goal``);
   an inadmissible or malformed goal is refused (result ``success: false`` with the reason)
   before anything is published, so no module moves.
2. Handshake, round 0: the assignment is published; every module 0..n-1 answers with a round-0
   intent (an acknowledgement) and its sensing topic must have a subscriber, within
   ``assignment_timeout`` s; otherwise the run is aborted before any module moves.
3. Round r = 1, 2, ...: the world publishes the tick and, on each module's topic, its sensing
   for round r (start-of-round occupancy; for r = 1 this is sent right after the handshake, for
   later rounds right after round r-1 is applied).  Every module answers with one intent for
   round r.  The world waits for all n intents, or ``round_timeout`` s: a module without an intent
   by then is declared unresponsive (its process died or hangs) - reported by id in the log and
   in ``unresponsive_modules``, and the run is aborted, so nothing waits forever.  Then the legal
   moves are applied by ``swarm.world.World.step`` (illegal ones rejected and counted as
   violations, logged with their reason) and the feedback is sent.
4. The run ends on completion (success), a stall (``stall_rounds`` idle rounds), the round limit,
   a lost module, or a cancel.  The result lists every accepted move (user frame) for replay.

The world keeps the run in the canonical frame of hex.md 2.1 (what the modules see); goal,
substrate path, final cells and moves are mapped to the user's placement at the interface.  Every
run starts again from the straight chain.  The round loop is an ``async`` action callback on the
node's single-threaded executor: it sleeps only while waiting for intents, so a round costs the
messages and nothing more.
"""

from __future__ import annotations

import random
import time

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.node import Node
from rclpy.task import Future

from orienter_interfaces.action import Reconfigure
from orienter_interfaces.msg import HexCell, ModuleIntent, ModuleSensing, SwarmAssignment, \
    SwarmRound
from orienter_interfaces.srv import CheckAdmissible

from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, fail, guarded, Param, spin_node
from orienter_nodes.nodes.hex_common import cells_from_msg, cells_to_msg, GoalRefused, \
    INVALID_REQUEST, prepare_goal
from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC
from orienter_nodes.swarm.simulate import default_round_limit
from orienter_nodes.swarm.world import STALL_ROUNDS, World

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

#: Period (s) of the timer that enforces the timeouts while a round is collected.
WATCHDOG_PERIOD = 0.02


def _fail_check(response, message: str):
    fail(response, message)
    response.admissible = False
    response.refusal_case = 'internal_error' if message.startswith('internal') else \
        INVALID_REQUEST
    return response


class _Collect:
    """The intents of one round of one run, and the future that resolves when they are in."""

    def __init__(self, run: int, round_number: int, n: int, timeout: float) -> None:
        self.run = run
        self.round = round_number
        self.n = n
        self.deadline = time.monotonic() + timeout
        self.intents: dict[int, ModuleIntent] = {}
        self.extra: list[ModuleIntent] = []
        self.future = Future()


class HexWorldNode(Node):
    """Owns the occupancy, runs the rounds, checks goals (see the module docstring)."""

    def __init__(self, **kwargs) -> None:
        super().__init__('hex_world', **kwargs)
        self.params = declare_parameters(self, PARAMS)
        self.assignment_pub = self.create_publisher(SwarmAssignment, 'hex/assignment', qos.SWARM_ASSIGNMENT)
        self.tick_pub = self.create_publisher(SwarmRound, 'hex/round', qos.SWARM_TICK)
        self.sensing_pubs: dict[int, object] = {}
        self.intent_sub = self.create_subscription(
            ModuleIntent, 'hex/intent', self._on_intent, qos.swarm_intent(self.params['max_modules']))
        self.check_srv = self.create_service(CheckAdmissible, 'hex/check_admissible',
                                             self._on_check)
        self.action = ActionServer(self, Reconfigure, 'hex/reconfigure', self._execute,
                                   goal_callback=self._on_goal, cancel_callback=self._on_cancel)
        self.collect: _Collect | None = None
        self.busy = False
        self.next_run = random.SystemRandom().randrange(1, 2 ** 31)
        self.watchdog = self.create_timer(WATCHDOG_PERIOD, self._on_watchdog)
        self.get_logger().info('hex_world ready: hex/reconfigure, hex/check_admissible')

    # --- CheckAdmissible ------------------------------------------------------------------

    @guarded(_fail_check)
    def _on_check(self, request, response):
        heuristic = request.heuristic or self.params['default_heuristic']
        try:
            prepared = prepare_goal(cells_from_msg(request.goal), cells_from_msg(request.chain),
                                    request.n, heuristic, self.params['max_modules'],
                                    admissible_only=False)
        except GoalRefused as exc:
            _fail_check(response, str(exc))
            response.refusal_case = exc.case
            return response
        result = prepared.admissibility
        response.success = True
        response.admissible = result.admissible
        if result.admissible:
            response.substrate_path = cells_to_msg(prepared.substrate_path_user())
            response.message = (f'admissible: substrate path of {len(result.path)} cells '
                                f'(heuristic {heuristic})')
        else:
            refusal = result.refusal
            response.message = refusal.message()
            response.refusal_case = refusal.case
            x, y = prepared.placement.to_user(refusal.cell)
            response.refusal_cell = HexCell(x=x, y=y)
            response.has_refusal_cell = True
        return response

    # --- Reconfigure ----------------------------------------------------------------------

    def _on_goal(self, goal_request):
        if self.busy:
            self.get_logger().warning('rejected a Reconfigure goal: a run is in progress')
            return GoalResponse.REJECT
        self.busy = True
        return GoalResponse.ACCEPT

    def _on_cancel(self, goal_handle):
        return CancelResponse.ACCEPT

    def _sensing_pub(self, module_id: int):
        pub = self.sensing_pubs.get(module_id)
        if pub is None:
            pub = self.create_publisher(ModuleSensing, f'hex/module_{module_id}/sensing',
                                        qos.SWARM_SENSING)
            self.sensing_pubs[module_id] = pub
        return pub

    def _on_intent(self, msg: ModuleIntent) -> None:
        c = self.collect
        if c is None or msg.run != c.run or msg.round != c.round:
            return                                   # stale, early or from another run
        if msg.module_id >= c.n or msg.module_id in c.intents:
            c.extra.append(msg)                      # unknown module or second intent: a violation
        else:
            c.intents[msg.module_id] = msg
            if len(c.intents) == c.n:
                self._maybe_finish(c)

    def _maybe_finish(self, c: _Collect) -> None:
        if c.future.done():
            return
        if c.round == 0 and any(self.sensing_pubs[i].get_subscription_count() == 0
                                for i in range(c.n)):
            return                                   # handshake: wait for the subscriptions too
        c.future.set_result(True)

    def _on_watchdog(self) -> None:
        c = self.collect
        if c is None or c.future.done():
            return
        if len(c.intents) == c.n:
            self._maybe_finish(c)
        if not c.future.done() and time.monotonic() > c.deadline:
            c.future.set_result(False)

    async def _gather(self, run: int, round_number: int, n: int, timeout: float) -> _Collect:
        c = _Collect(run, round_number, n, timeout)
        self.collect = c
        await c.future
        self.collect = None
        return c

    def _publish_sensing(self, run: int, round_number: int, world: World, n: int) -> None:
        for i in range(n):
            (x, y), contacts = world.sensing(i)
            self.sensing_pubs[i].publish(ModuleSensing(
                run=run, round=round_number, cell=HexCell(x=x, y=y), contacts=contacts))

    async def _execute(self, goal_handle):
        try:
            return await self._run(goal_handle)
        finally:
            self.collect = None
            self.busy = False

    async def _run(self, goal_handle):
        log = self.get_logger()
        request = goal_handle.request
        result = Reconfigure.Result()
        heuristic = request.heuristic or self.params['default_heuristic']
        try:
            prepared = prepare_goal(cells_from_msg(request.goal), cells_from_msg(request.chain),
                                    0, heuristic, self.params['max_modules'])
        except GoalRefused as exc:
            log.warning(f'refused reconfiguration goal before any module moved: {exc}')
            result.message = f'refused: {exc}'
            goal_handle.abort()
            return result
        n, placement = prepared.n, prepared.placement
        max_rounds = request.max_rounds or default_round_limit(n)
        run = self.next_run
        self.next_run = self.next_run % (2 ** 32 - 1) + 1
        world = World(dict(enumerate(chain_cells(n))), prepared.goal,
                      self.params['stall_rounds'])
        for i in range(n):
            self._sensing_pub(i)
        self.assignment_pub.publish(SwarmAssignment(
            run=run, n=n, goal=cells_to_msg(sorted(prepared.goal)), heuristic=heuristic))
        log.info(f'run {run}: {n} modules, heuristic {heuristic}, substrate path '
                 f'{len(prepared.admissibility.path)} cells; waiting for the modules')
        accepted: list[tuple[int, Move]] = []

        def finish(success: bool, message: str, unresponsive=()):
            result.success = success
            result.message = message
            result.rounds = world.round
            result.moves = world.moves
            result.violations = world.violations
            result.stalls = int(world.stalled)
            result.final_cells = cells_to_msg(placement.to_user(world.position[i])
                                              for i in range(n))
            result.unresponsive_modules = sorted(unresponsive)
            log_moves = []
            for r, move in accepted:
                user = placement.move_to_user(move)
                px, py = user.pivot
                log_moves.append(ModuleIntent(run=run, round=r, module_id=move.module_id,
                                              move=True, direction=user.direction,
                                              pivot=HexCell(x=px, y=py)))
            result.accepted_moves = log_moves
            if success:
                log.info(f'run {run}: {message}')
                goal_handle.succeed()
                return result
            log.error(f'run {run}: {message}')
            if goal_handle.is_cancel_requested:
                goal_handle.canceled()
            else:
                goal_handle.abort()
            return result

        started = time.monotonic()
        c = await self._gather(run, 0, n, self.params['assignment_timeout'])
        missing = sorted(set(range(n)) - set(c.intents))
        if missing:
            return finish(False, f'modules {missing} did not acknowledge the assignment within '
                          f'{self.params["assignment_timeout"]:g} s (parameter '
                          'assignment_timeout; are their processes running?); no module moved',
                          missing)
        if not c.future.result():
            return finish(False, 'not every module subscribed to its sensing topic within '
                          f'{self.params["assignment_timeout"]:g} s; no module moved')
        log.info(f'run {run}: all {n} modules ready after {time.monotonic() - started:.2f} s')
        self._publish_sensing(run, 1, world, n)
        logged = 0
        while True:
            r = world.round + 1
            self.tick_pub.publish(SwarmRound(run=run, round=r, n=n, moves=world.moves,
                                             violations=world.violations))
            c = await self._gather(run, r, n, self.params['round_timeout'])
            missing = sorted(set(range(n)) - set(c.intents))
            if missing:
                return finish(False, f'module(s) {missing} stopped answering: no intent for '
                              f'round {r} within {self.params["round_timeout"]:g} s (parameter '
                              'round_timeout); run aborted', missing)
            moves = [Move(m.module_id, m.direction, (m.pivot.x, m.pivot.y))
                     for m in list(c.intents.values()) + c.extra if m.move]
            report = world.step(moves)
            accepted.extend((r, m) for m in report.accepted)
            for v in report.rejected:
                if logged < self.params['max_logged_violations']:
                    log.warning(f'run {run} round {r}: rejected move of module '
                                f'{v.move.module_id}: {v.reason}')
                    logged += 1
            done = sum(1 for m in c.intents.values() if m.done)
            if r % self.params['feedback_every'] == 0 or report.complete:
                goal_handle.publish_feedback(Reconfigure.Feedback(
                    round=r, moves=world.moves, violations=world.violations,
                    modules_done=done))
            every = self.params['log_every']
            if every and r % every == 0:
                log.info(f'run {run} round {r}: {world.moves} moves, {world.violations} '
                         f'violations, {world.on_goal}/{n} goal cells filled')
            elapsed = time.monotonic() - started
            if report.complete:
                return finish(True, f'goal reached in {r} rounds, {world.moves} moves, '
                              f'{world.violations} violations ({elapsed:.2f} s)')
            if report.stalled:
                return finish(False, f'stalled: no move for {world.idle_streak} rounds at round '
                              f'{r} ({world.on_goal}/{n} goal cells filled)')
            if r >= max_rounds:
                return finish(False, f'round limit {max_rounds} reached before the goal')
            if goal_handle.is_cancel_requested:
                return finish(False, f'canceled at round {r}')
            self._publish_sensing(run, r + 1, world, n)


def main(args=None) -> int:
    """Entry point of the ``hex_world`` executable."""
    return spin_node(HexWorldNode, args, doc=__doc__, params=PARAMS)


if __name__ == '__main__':
    raise SystemExit(main())
