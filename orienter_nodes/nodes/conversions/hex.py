"""The hex swarm's messages: ``HexCell[]``, intents, sensing, the check and the run's result."""

from __future__ import annotations

from typing import Iterable

from orienter_interfaces.action import Reconfigure
from orienter_interfaces.msg import HexCell, ModuleIntent, ModuleSensing

from orienter_nodes.swarm.controller import Move
from orienter_nodes.swarm.placed_goal import INVALID_REQUEST


def module_node_name(module_id: int) -> str:
    """The ROS name of the node of module ``module_id`` (its host process names it so)."""
    return f'hex_module_{module_id}'


def cells_from_msg(cells) -> list[tuple[int, int]]:
    """``HexCell[]`` -> list of (x, y)."""
    return [(int(c.x), int(c.y)) for c in cells]


def cells_to_msg(cells: Iterable[tuple[int, int]]) -> list:
    """(x, y) pairs -> ``HexCell[]``."""
    return [HexCell(x=int(x), y=int(y)) for x, y in cells]


def move_from_intent(msg) -> Move | None:
    """``ModuleIntent`` -> the core's ``Move``, or None when the module stays."""
    if not msg.move:
        return None
    return Move(msg.module_id, msg.direction, (msg.pivot.x, msg.pivot.y))


def intent_to_msg(run: int, round_number: int, module_id: int, move: Move | None = None,
                  done: bool = False):
    """A ``ModuleIntent``: stay, or ``move`` (its direction and pivot); ``done`` as given."""
    msg = ModuleIntent(run=run, round=round_number, module_id=module_id, move=move is not None,
                       done=done)
    if move is not None:
        msg.direction = move.direction
        msg.pivot = HexCell(x=int(move.pivot[0]), y=int(move.pivot[1]))
    return msg


def sensing_msg(run_id: int, round_number: int, cell: tuple[int, int], contacts: int):
    """A ``ModuleSensing``: the module's cell and its six contact sensors for a round."""
    return ModuleSensing(run=run_id, round=round_number, cell=HexCell(x=cell[0], y=cell[1]),
                         contacts=contacts)


def check_response(response, prepared, heuristic: str):
    """Fill a ``CheckAdmissible`` response from a checked goal (``swarm.placed_goal``)."""
    result = prepared.admissibility
    response.success = True
    response.admissible = result.admissible
    response.chain_used = cells_to_msg(prepared.chain)
    response.chain_orientation = prepared.orientation
    response.chain_reoriented = prepared.reoriented
    if result.admissible:
        response.substrate_path = cells_to_msg(prepared.substrate_path_user())
        response.message = (f'admissible: substrate path of {len(result.path)} cells '
                            f'(heuristic {heuristic}); {prepared.orientation_message()}')
    else:
        response.message = prepared.refusal_message()
        response.refusal_case = result.refusal.case
        x, y = prepared.refusal_cell_user()
        response.refusal_cell = HexCell(x=x, y=y)
        response.has_refusal_cell = True
    return response


def reconfigure_result(run_id: int, run, success: bool, message: str, unresponsive=()):
    """The ``Reconfigure`` result of a finished ``swarm.run.ReconfigurationRun`` (user frame)."""
    world = run.world
    return Reconfigure.Result(
        success=success, message=message, rounds=world.round, moves=world.moves,
        violations=world.violations, stalls=int(world.stalled),
        final_cells=cells_to_msg(run.final_cells()), unresponsive_modules=list(unresponsive),
        accepted_moves=[intent_to_msg(run_id, r, move.module_id, move)
                        for r, move in run.move_log()])


def check_failure(response, message: str, case: str | None = None):
    """Fill a refused ``CheckAdmissible`` response: not admissible, the reason and its case
    (by default ``internal_error`` for an internal error, else ``invalid_request``)."""
    if case is None:
        case = 'internal_error' if message.startswith('internal') else INVALID_REQUEST
    response.success = False
    response.message = message
    response.admissible = False
    response.refusal_case = case
    return response


def reconfigure_feedback(report, world, intents) -> Reconfigure.Feedback:
    """``Reconfigure`` feedback after a round: its number, the totals, the modules done."""
    return Reconfigure.Feedback(round=report.round, moves=world.moves,
                                violations=world.violations,
                                modules_done=sum(1 for m in intents.values() if m.done))
