"""``orienter action send_goal <action> <type> [goal]``: send a goal and print its outcome, as
``ros2 action send_goal``: the goal sent, its ID, each feedback with ``--feedback``, the result
and the final status.

Unlike ros2cli, ``--timeout`` bounds the wait for the server and for the goal's acceptance and
``--result-timeout`` the wait for the result; Ctrl-C cancels the goal.
"""

from __future__ import annotations

import sys

from orienter_nodes.cli import EXIT_TIMEOUT
from orienter_nodes.cli.graph import hidden_node, check_server
from orienter_nodes.cli.message_yaml import (
    add_message_arguments, filled, import_type, message_to_yaml)

HELP = 'send an action goal (as ros2 action send_goal)'
DESCRIPTION = __doc__.split('\n\n')[0].split(': ', 1)[1]

STATUS = {0: 'UNKNOWN', 1: 'ACCEPTED', 2: 'EXECUTING', 3: 'CANCELING', 4: 'SUCCEEDED',
          5: 'CANCELED', 6: 'ABORTED'}
"""``action_msgs/msg/GoalStatus`` codes by name."""


def add_arguments(parser) -> None:
    add_message_arguments(parser, 'action', (
        '/gripper/execute_plan', 'orienter_interfaces/action/ExecutePlan',
        '{gripper_angles: [0.0]}'), dest='goal')
    parser.add_argument('-f', '--feedback', action='store_true', help='echo the feedback')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='s to wait for the server and for the goal to be accepted '
                        '(default 10)')
    parser.add_argument('--result-timeout', type=float, default=600.0,
                        help='s to wait for the result (default 600)')


def main(args) -> int:
    action_type = import_type(args.action_type, 'action')
    goal = filled(action_type.Goal(), args, 'goal')
    from orienter_nodes.nodes.qos import ACTION_QOS
    from rclpy.action import ActionClient
    with hidden_node('send_goal', rclpy_signals=False) as node:
        client = ActionClient(node, action_type, args.action_name, **ACTION_QOS)
        print('Waiting for an action server to become available...')
        refused = check_server(node, 'action', args.action_name, args.action_type,
                               args.timeout, client.wait_for_server)
        if refused is not None:
            return refused
        print(f'Sending goal:\n     {message_to_yaml(goal)}')
        on_feedback = ((lambda m: print(f'Feedback:\n    {message_to_yaml(m.feedback)}',
                                        flush=True)) if args.feedback else None)
        handle = _wait(node, client.send_goal_async(goal, feedback_callback=on_feedback),
                       args.timeout)
        if handle is None:
            print(f'error: no answer to the goal within {args.timeout:g} s', file=sys.stderr)
            return EXIT_TIMEOUT
        if not handle.accepted:
            print('Goal was rejected.')
            return 1
        print(f'Goal accepted with ID: {bytes(handle.goal_id.uuid).hex()}\n', flush=True)
        try:
            result = _wait(node, handle.get_result_async(), args.result_timeout)
        except KeyboardInterrupt:
            print('Canceling goal...')
            _wait(node, handle.cancel_goal_async(), args.timeout)
            print('Goal canceled.')
            return 1
        if result is None:
            print(f'error: no result within {args.result_timeout:g} s', file=sys.stderr)
            return EXIT_TIMEOUT
        print(f'Result:\n    {message_to_yaml(result.result)}')
        print(f'Goal finished with status: {STATUS.get(result.status, result.status)}')
        return 0 if result.status == 4 else 1


def _wait(node, future, timeout: float):
    """The future's result within ``timeout`` s, else None."""
    import rclpy
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    return future.result() if future.done() else None
