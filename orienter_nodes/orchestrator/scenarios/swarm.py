"""Scenario ``swarm``: the hex-module swarm reshapes from the straight chain into the goal.

1. ``/hex/check_admissible`` checks the goal of ``config/swarm.yaml`` and gives its substrate path;
2. the scenario starts the module host processes itself (their number and sizes depend on n, which
   a static ``nodes:`` list cannot express): ``processes`` hosts with the n module nodes spread
   evenly, through ``ctx.cell.start(NodeSpec(...))``; they are stopped at the end;
3. ``/hex/reconfigure`` runs the reconfiguration; progress is logged every ``log_every`` rounds
   from the action feedback;
4. every round is rebuilt from the chain and the result's move log: ASCII frames of a few rounds go
   into the report, a contact sheet of all rounds (PNG) and an animation with the round number
   and the moves so far (``swarm.gif``) into the output directory.

Passes when the goal is reached with 0 violations and the final cells equal the goal.
Settings: ``config/swarm.yaml`` (``swarm:`` section), overridden by cell.yaml's ``swarm:``
section (which may also name another file with ``config:``).
"""

from __future__ import annotations

import pathlib
import random
import time

import yaml

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.conversions import cells_from_msg, cells_to_msg
from orienter_nodes.orchestrator.ros_client import (
    action_client, call_service, CallTimeout, run_action, service_client)
from orienter_nodes.orchestrator.scenarios import ScenarioContext, ScenarioResult
from orienter_nodes.orchestrator.supervisor import NodeSpec
from orienter_nodes.swarm.animation import swarm_animation
from orienter_nodes.swarm.canonical import chain_cells
from orienter_nodes.swarm.goals import band_goal, default_goal
from orienter_nodes.swarm.render import ascii_frame, contact_sheet, moved_cells
from orienter_nodes.swarm.run import replay_frames

DESCRIPTION = 'hex-module swarm: straight chain to the goal shape, one ROS node per module'
DEFAULTS = {'config': 'config/swarm.yaml', 'goal': 'default', 'n': 12, 'seed': 6,
            'processes': 2, 'heuristic': 'prefer_se', 'log_every': 10, 'ascii_rounds': 4,
            'action_timeout': 300.0}
MODULE_HOST = 'orienter_nodes.nodes.hex_module_node'
MODULE_PARAMS = 'config/hex_module.yaml'
CHECK_SERVICE = '/hex/check_admissible'
RECONFIGURE_ACTION = '/hex/reconfigure'
SERVICE_WAIT = 10.0
"""Seconds to wait for the world's service to appear."""


def settings(ctx: ScenarioContext) -> dict:
    """DEFAULTS < the swarm.yaml file < cell.yaml's ``swarm:`` section."""
    section = dict(ctx.config.sections.get('swarm') or {})
    path = pathlib.Path(section.get('config', DEFAULTS['config']))
    if not path.is_absolute():
        path = pathlib.Path(ctx.cell.root) / path
    try:
        from_file = (yaml.safe_load(path.read_text()) or {}).get('swarm') or {}
    except (OSError, yaml.YAMLError) as exc:
        raise InputError(f'cannot read the swarm configuration {path}: {exc}') from None
    return {**DEFAULTS, **from_file, **section}


def goal_cells(cfg: dict) -> list[tuple[int, int]]:
    """The configured goal: 'default', 'band' (seeded, n cells) or an explicit cell list."""
    goal, n = cfg['goal'], int(cfg['n'])
    if goal == 'default':
        cells = list(default_goal())
    elif goal == 'band':
        cells = sorted(band_goal(n, random.Random(int(cfg['seed']))))
    elif isinstance(goal, list):
        cells = [tuple(int(v) for v in c) for c in goal]
    else:
        raise InputError(f"swarm goal must be 'default', 'band' or a list of [x, y], got {goal!r}")
    if len(cells) != n:
        raise InputError(f'the swarm goal has {len(cells)} cells but n is {n}')
    return cells


def module_host_specs(n: int, processes: int, prefix: str = 'hex_modules') -> list[NodeSpec]:
    """NodeSpecs of ``processes`` host processes sharing the module ids 0..n-1 evenly."""
    if not 1 <= processes <= n:
        raise InputError(f'processes is {processes}; it must lie in 1..n = 1..{n}')
    per, extra = divmod(n, processes)
    specs, first = [], 0
    for k in range(processes):
        count = per + (k < extra)
        specs.append(NodeSpec(f'{prefix}_{k}', MODULE_HOST, MODULE_PARAMS,
                              args=('--first-id', str(first), '--count', str(count))))
        first += count
    return specs


def _check(ctx, goal, heuristic):
    from orienter_interfaces.srv import CheckAdmissible
    client = service_client(ctx.node, CheckAdmissible, CHECK_SERVICE)
    try:
        return call_service(ctx.node, client, CheckAdmissible.Request(
            goal=cells_to_msg(goal), heuristic=heuristic), timeout=SERVICE_WAIT)
    finally:
        ctx.node.destroy_client(client)


def reconfigure(node, goal, heuristic: str, timeout: float, on_feedback=None):
    """Send one Reconfigure goal (canonical chain); returns (accepted, result)."""
    from orienter_interfaces.action import Reconfigure
    client = action_client(node, Reconfigure, RECONFIGURE_ACTION)
    try:
        return run_action(node, client, Reconfigure.Goal(goal=cells_to_msg(goal),
                                                         heuristic=heuristic),
                          timeout=timeout, on_feedback=on_feedback)
    finally:
        client.destroy()


def _ascii_picks(rounds: int, count: int) -> list[int]:
    first = list(range(min(max(count - 1, 1), rounds + 1)))
    return sorted(set(first + [rounds]))


def run(ctx: ScenarioContext) -> ScenarioResult:
    try:
        cfg = settings(ctx)
        goal = goal_cells(cfg)
        specs = module_host_specs(len(goal), int(cfg['processes']))
    except InputError as exc:
        return ScenarioResult('swarm', False, [str(exc)], 'bad swarm configuration')
    n, heuristic, every = len(goal), str(cfg['heuristic']), max(1, int(cfg['log_every']))
    lines = []
    try:
        check = _check(ctx, goal, heuristic)
    except CallTimeout as exc:
        return ScenarioResult('swarm', False, [str(exc)], 'hex_world is not answering')
    lines.append(f'goal: {n} modules, heuristic {heuristic}; CheckAdmissible: {check.message}')
    if not (check.success and check.admissible):
        return ScenarioResult('swarm', False, lines, f'goal refused: {check.message}')
    lines.append('substrate path: ' + ' '.join(str(c) for c in cells_from_msg(
        check.substrate_path)))
    for spec in specs:
        if spec.name in ctx.cell.processes:
            ctx.cell.stop(spec.name)
        ctx.cell.start(spec)
    ctx.log(f'started {len(specs)} module host process(es) for {n} module nodes: '
            + ', '.join(f'{s.name} (ids {s.args[1]}..{int(s.args[1]) + int(s.args[3]) - 1})'
                       for s in specs))

    def on_feedback(msg):
        fb = msg.feedback
        if fb.round % every == 0:
            ctx.log(f'round {fb.round:>4}: {fb.moves} moves, {fb.violations} violations, '
                    f'{fb.modules_done}/{n} modules done')

    started = time.monotonic()
    try:
        accepted, result = reconfigure(ctx.node, goal, heuristic, float(cfg['action_timeout']),
                                       on_feedback)
    except CallTimeout as exc:
        return ScenarioResult('swarm', False, lines + [str(exc)], 'reconfiguration timed out')
    finally:
        for spec in specs:
            if spec.name in ctx.cell.processes:
                ctx.cell.stop(spec.name)
    wall = time.monotonic() - started
    if not accepted:
        return ScenarioResult('swarm', False, lines, 'hex_world rejected the goal (busy?)')
    lines.append(f'result: {result.message}')
    final = cells_from_msg(result.final_cells)
    frames = replay_frames(chain_cells(n), [(m.round, m.module_id, m.direction)
                                            for m in result.accepted_moves], result.rounds)
    consistent = list(frames[-1]) == final
    for r in _ascii_picks(result.rounds, int(cfg['ascii_rounds'])):
        moved = moved_cells(frames, r)
        lines.append(f'round {r}:')
        lines.extend('  ' + row for row in ascii_frame(frames[r], goal, moved).splitlines())
    if ctx.plots:
        title = f'hex swarm reconfiguration, heuristic {heuristic}'
        sheet = contact_sheet(frames, goal, ctx.out_dir / 'swarm_rounds.png', title=title)
        lines.append(f'contact sheet of the start and rounds 1-{result.rounds}: {sheet}')
        movie = swarm_animation(frames, goal, ctx.out_dir / 'swarm.gif', title=title)
        lines.append(f'animation: {movie.description()}')
    ok = (result.success and result.violations == 0 and set(final) == set(goal)
          and len(set(final)) == n and consistent)
    lines.append(f'totals: rounds {result.rounds}, moves {result.moves}, violations '
                 f'{result.violations}, stalls {result.stalls}, wall time {wall:.1f} s '
                 f'({result.rounds / max(wall, 1e-9):.0f} rounds/s); replayed moves '
                 f'{"match" if consistent else "DO NOT match"} the final cells')
    summary = (f'{n} modules reached the goal in {result.rounds} rounds, {result.moves} moves, '
               f'{result.violations} violations' if ok else f'failed: {result.message}')
    return ScenarioResult('swarm', ok, lines, summary)


__all__ = ['DESCRIPTION', 'goal_cells', 'module_host_specs', 'reconfigure', 'run', 'settings']
