"""``orienter service call <name> <type> [values]``: call a service, as ``ros2 service call``.

Prints the request and each response the way ros2cli does; unlike it, ``--timeout`` bounds the
wait for the service and for each response (exit status ``EXIT_TIMEOUT``).
"""

from __future__ import annotations

import sys
import time

from orienter_nodes.cli import EXIT_TIMEOUT
from orienter_nodes.cli.graph import hidden_node
from orienter_nodes.cli.message_yaml import (
    import_type, message_to_yaml, set_message_fields, values_from_yaml)

HELP = 'call a service with a YAML request (as ros2 service call)'
DESCRIPTION = 'Call a service; values use the YAML syntax of ros2 service call.'


def add_arguments(parser) -> None:
    parser.add_argument('service_name', help='e.g. /plan_orientation')
    parser.add_argument('service_type', help='e.g. orienter_interfaces/srv/PlanOrientation')
    parser.add_argument('values', nargs='?', default='{}',
                        help="request fields as YAML, e.g. \"{part: {name: a}}\" (default '{}')")
    parser.add_argument('--stdin', action='store_true',
                        help='read the values from standard input')
    parser.add_argument('-r', '--rate', type=float, default=1.0,
                        help='calls per second when --repeat > 1 (default 1)')
    parser.add_argument('--repeat', type=int, default=1, help='number of calls (default 1)')
    parser.add_argument('--timeout', type=float, default=10.0,
                        help='seconds to wait for the service and for each response (default 10)')
    parser.add_argument('--yaml', action='store_true',
                        help='print the response as YAML instead of its repr')


def main(args) -> int:
    srv_type = import_type(args.service_type, 'srv')
    request = srv_type.Request()
    set_message_fields(request, values_from_yaml(sys.stdin.read() if args.stdin
                                                 else args.values))
    import rclpy
    from orienter_nodes.nodes.qos import SERVICE_QOS     # the cell's: no response lost
    with hidden_node('requester') as node:
        client = node.create_client(srv_type, args.service_name, qos_profile=SERVICE_QOS)
        if not client.service_is_ready():
            print('waiting for service to become available...')
        if not client.wait_for_service(timeout_sec=args.timeout):
            print(f"error: service '{args.service_name}' not available after {args.timeout} s",
                  file=sys.stderr)
            return EXIT_TIMEOUT
        for i in range(args.repeat):
            print(f'requester: making request: {request!r}\n')
            future = client.call_async(request)
            rclpy.spin_until_future_complete(node, future, timeout_sec=args.timeout)
            if not future.done():
                client.remove_pending_request(future)
                print(f'error: no response within {args.timeout} s', file=sys.stderr)
                return EXIT_TIMEOUT
            response = future.result()
            print('response:')
            print(message_to_yaml(response) if args.yaml else repr(response))
            print()
            if i + 1 < args.repeat:
                time.sleep(1.0 / args.rate)
        return 0
