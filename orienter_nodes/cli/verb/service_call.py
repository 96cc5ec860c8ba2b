"""``orienter service call <name> <type> [values]``: call a service, as ``ros2 service call``.

Prints the request and each response the way ros2cli does; ``-r RATE`` repeats the call at that
rate until Ctrl-C (or ``--repeat N`` times). Unlike ros2cli, ``--timeout`` bounds the wait for
the service and for each response (exit status ``EXIT_TIMEOUT``), and a service offered with
another type is reported as a type mismatch (exit status ``EXIT_BAD_INPUT``).
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_BAD_INPUT, EXIT_TIMEOUT
from orienter_nodes.cli.graph import check_server, hidden_node, interrupted
from orienter_nodes.cli.message_yaml import (
    add_message_arguments, filled, import_type, message_to_yaml)

HELP = 'call a service with a YAML request (as ros2 service call)'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    add_message_arguments(parser, 'service', (
        '/plan_orientation', 'orienter_interfaces/srv/PlanOrientation', '{part: {name: a}}'))
    parser.add_argument('-r', '--rate', type=float, default=None,
                        help='repeat the call at this rate in Hz (until Ctrl-C, or --repeat '
                        'times)')
    parser.add_argument('--repeat', type=int, default=None,
                        help='number of calls (default 1, or forever with --rate)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds to wait for the service and for each response (default 10)')
    parser.add_argument('--yaml', action='store_true',
                        help='print the response as YAML instead of its repr')


def main(args) -> int:
    if args.rate is not None and args.rate <= 0:
        print('error: --rate must be greater than zero', file=sys.stderr)
        return EXIT_BAD_INPUT
    srv_type = import_type(args.service_type, 'srv')
    request = filled(srv_type.Request(), args, 'values')
    repeat = args.repeat if args.repeat is not None else (None if args.rate else 1)
    from orienter_nodes.nodes.qos import SERVICE_QOS     # the cell's: no response lost
    with hidden_node('requester') as node:
        client = node.create_client(srv_type, args.service_name, qos_profile=SERVICE_QOS)
        if not client.service_is_ready():
            print('waiting for service to become available...')
        refused = check_server(node, 'service', args.service_name, args.service_type,
                               args.timeout, client.wait_for_service)
        if refused is not None:
            return refused
        try:
            return _calls(node, client, request, repeat, args)
        except interrupted():
            return 0


def _calls(node, client, request, repeat, args) -> int:
    import rclpy
    made = 0
    while repeat is None or made < repeat:
        started = time.monotonic()
        print(f'requester: making request: {request!r}\n')
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=args.timeout)
        if not rclpy.ok():                              # Ctrl-C or SIGTERM
            return 0
        if not future.done():
            client.remove_pending_request(future)
            print(f'error: no response within {args.timeout:g} s', file=sys.stderr)
            return EXIT_TIMEOUT
        response = future.result()
        print('response:')
        print(message_to_yaml(response) if args.yaml else repr(response))
        print(flush=True)
        made += 1
        if args.rate and (repeat is None or made < repeat):
            time.sleep(max(0.0, 1.0 / args.rate - (time.monotonic() - started)))
    return 0
