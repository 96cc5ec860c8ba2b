"""Node ``hex_module_<id>``: one hexagonal module, and the process that hosts many of them.

A module knows only what the paper allows: n and the goal G (Walter-Welch-Amato Sec. VI-A,
assumption 1; from the run's assignment), its own cell and which neighbouring cells are
occupied (Sec. IV-B; from its sensing, every round, which also carries the round number).  It
runs the core's ``swarm.controller.ModuleController`` (our reading of Sec. VI) and answers every
round with one intent (move or stay); a new run id on ``hex/assignment`` resets it, and it
acknowledges with a round-0 intent (a module whose id is not below the run's n stays silent).
Modules never message each other: a module subscribes only to the assignment and to its own
sensing topic and publishes only intents.  Interfaces: the ``/hex/...`` rows of the README's
interface table.

Scale: module nodes are created without parameter services and without /rosout (their log lines
still go to the process output), and all modules of a process share one executor, so that 100+
modules cost a few processes.  That executor is rclpy's ``EventsExecutor``: it dispatches each
arriving message to its callback directly, where the ``SingleThreadedExecutor`` rebuilds and
scans a wait set over every node of the process for each wake-up (for 100 modules in one process
about 7x the time per round, ``bench/swarm_ros.py profile``).  It is driven by ``spin_once``
(``EventsExecutor.spin()`` of rclpy Kilted delivered nothing from other processes here).  Executable: ``hex_module --first-id F --count C`` hosts the
modules F .. F+C-1 (arguments after ROS argument removal), parameters from
``config/hex_module.yaml`` (``/**:`` applies them to every module node).
"""

from __future__ import annotations

import argparse
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.utilities import remove_ros_args

from orienter_interfaces.msg import ModuleIntent, ModuleSensing, SwarmAssignment

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.dds_profile import use_project_profile
from orienter_nodes.nodes import qos
from orienter_nodes.nodes.common import declare_parameters, Param, unknown_parameters
from orienter_nodes.nodes.executable import parameters_help
from orienter_nodes.nodes.conversions import cells_from_msg, intent_to_msg
from orienter_nodes.nodes.diagnostics import health_of, publish_diagnostics
from orienter_nodes.swarm.controller import DONE, goal_ordering, ModuleController

#: Seconds one ``spin_once`` of the host's executor waits at most (a shutdown is seen then).
SPIN_TIMEOUT = 0.5
#: Most module nodes one process may host (argument --count).
MAX_MODULES_PER_PROCESS = 1000
PARAMS = (
    Param('module_id', 0, 'This module\'s id = its index in the chain (set by the host process).',
          0, 1_000_000),
    Param('log_decisions', False, 'Log every move this module decides (debugging).'),
)


class HexModuleNode(Node):
    """One module: assignment + own sensing in, one intent per round out."""

    def __init__(self, module_id: int, **kwargs) -> None:
        super().__init__(f'hex_module_{module_id}', start_parameter_services=False,
                         enable_rosout=False,
                         parameter_overrides=[Parameter('module_id', value=module_id)], **kwargs)
        self.params = declare_parameters(self, PARAMS)
        self.module_id = module_id
        self.run: int | None = None
        self.n = 0
        self.goal: frozenset = frozenset()
        self.heuristic = ''
        self.controller: ModuleController | None = None
        self.last_round = 0
        self.intent_pub = self.create_publisher(ModuleIntent, 'hex/intent', qos.swarm_intent())
        self.assignment_sub = self.create_subscription(
            SwarmAssignment, 'hex/assignment', self._on_assignment, qos.SWARM_ASSIGNMENT)
        self.sensing_sub = self.create_subscription(
            ModuleSensing, f'hex/module_{module_id}/sensing', self._on_sensing, qos.SWARM_SENSING)

    def _intent(self, round_number: int, move=None) -> None:
        done = self.controller is not None and self.controller.phase == DONE
        self.intent_pub.publish(intent_to_msg(self.run, round_number, self.module_id, move, done))

    def _on_assignment(self, msg: SwarmAssignment) -> None:
        if msg.run == self.run:
            return
        self.run, self.controller, self.last_round = None, None, 0
        if self.module_id >= msg.n:
            return                                  # not part of this run
        goal = frozenset(cells_from_msg(msg.goal))
        try:
            goal_ordering(goal, msg.heuristic)      # cached: shared by the process's modules
        except InputError as exc:
            self.get_logger().error(f'cannot use the assignment of run {msg.run}: {exc}')
            return
        self.run, self.n, self.goal, self.heuristic = msg.run, msg.n, goal, msg.heuristic
        self._intent(0)                             # acknowledgement (round 0)

    def _on_sensing(self, msg: ModuleSensing) -> None:
        if self.run is None or msg.run != self.run or msg.round <= self.last_round:
            return                                  # another run, or a duplicate
        self.last_round = msg.round
        cell = (msg.cell.x, msg.cell.y)
        if self.controller is None:
            try:
                self.controller = ModuleController(self.module_id, cell, self.goal, self.n,
                                                   self.heuristic)
            except InputError as exc:
                self.get_logger().error(f'run {self.run}: cannot start: {exc}; not answering')
                self.run = None
                return
        move = self.controller.decide(msg.round, cell, msg.contacts)
        if move is not None and self.params['log_decisions']:
            self.get_logger().info(f'round {msg.round}: move {move.direction} about '
                                   f'{move.pivot}')
        self._intent(msg.round, move)


def build_parser() -> argparse.ArgumentParser:
    """Arguments of the module host process."""
    parser = argparse.ArgumentParser(
        prog='hex_module', description='Host the hex module nodes first_id .. first_id+count-1 '
        'in one process on one executor.', epilog=parameters_help(PARAMS),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--first-id', type=int, default=0, help='id of the first module (>= 0)')
    parser.add_argument('--count', type=int, default=1,
                        help=f'number of modules (1..{MAX_MODULES_PER_PROCESS})')
    return parser


def main(args=None) -> int:
    """Entry point of the ``hex_module`` executable (a host of several module nodes)."""
    argv = list(args if args is not None else sys.argv)
    parser = build_parser()
    opts = parser.parse_args(remove_ros_args(argv)[1:])
    if opts.first_id < 0 or not 1 <= opts.count <= MAX_MODULES_PER_PROCESS:
        parser.error(f'need --first-id >= 0 and --count in 1..{MAX_MODULES_PER_PROCESS}')
    use_project_profile()
    rclpy.init(args=argv)
    executor = EventsExecutor()
    nodes = []
    try:
        for module_id in range(opts.first_id, opts.first_id + opts.count):
            node = HexModuleNode(module_id)
            nodes.append(node)
            executor.add_node(node)
        unknown = unknown_parameters(nodes[0])
        if unknown:
            nodes[0].get_logger().fatal(f"unknown parameter(s) {', '.join(unknown)}: a hex module "
                                        'has no such parameter (hex_module --help); not starting')
            return 2
        publish_diagnostics(nodes[0], [health_of(n) for n in nodes])   # one array per host
        nodes[0].get_logger().info(f'hosting modules {opts.first_id}..'
                                   f'{opts.first_id + opts.count - 1}')
        while rclpy.ok():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for node in nodes:
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
