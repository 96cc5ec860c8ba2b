"""``orienter``: call the cell's services and watch its topics from a shell.

The ROS 2 command line (ros2cli) is not installable here, so this client reproduces the two verbs
cell software scripts most, with the same YAML request syntax and the same printout:

    orienter service call /plan_orientation orienter_interfaces/srv/PlanOrientation \\
        "{part: {name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0}, \\
          {x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}}"
    orienter topic echo /jaw_width --once
    orienter service list / orienter topic list

Unlike ``ros2 service call`` it never waits forever: ``--timeout`` bounds discovery and the call,
and a timeout exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
import time

import yaml

from orienter_nodes.cli.message_yaml import (
    FieldError, import_type, message_to_yaml, set_message_fields)

EXIT_TIMEOUT = 2
EXIT_BAD_INPUT = 3
STABLE_GRAPH_S = 0.5   # list verbs: the graph must stop growing for this long


def _parse_values(text: str | None, stdin: bool):
    if stdin:
        text = sys.stdin.read()
    try:
        values = yaml.safe_load(text) if text else {}
    except yaml.YAMLError as exc:
        raise FieldError(f'the values are not valid YAML: {exc}') from None
    return values or {}


def _hidden_node(rclpy, name: str):
    rclpy.init(args=None)
    return rclpy.create_node(f'_orienter_cli_{name}_{int(time.time() * 1000) % 100000}')


def service_call(args) -> int:
    """``orienter service call <name> <type> [values]``."""
    srv_type = import_type(args.service_type, 'srv')
    request = srv_type.Request()
    set_message_fields(request, _parse_values(args.values, args.stdin))
    import rclpy
    node = _hidden_node(rclpy, 'requester')
    try:
        client = node.create_client(srv_type, args.service_name)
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
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _discover_topic_type(rclpy, node, topic: str, timeout: float) -> str | None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for name, types in node.get_topic_names_and_types():
            if name == topic and types:
                return types[0]
        rclpy.spin_once(node, timeout_sec=0.05)
    return None


def _matching_qos(node, topic: str):
    """QoS that receives from every current publisher (what ``ros2 topic echo`` does)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    infos = node.get_publishers_info_by_topic(topic)
    qos = QoSProfile(depth=10)
    if infos and all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos):
        qos.reliability = ReliabilityPolicy.RELIABLE
    else:
        qos.reliability = ReliabilityPolicy.BEST_EFFORT
    if infos and all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                     for i in infos):
        qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def topic_echo(args) -> int:
    """``orienter topic echo <topic> [type]``."""
    import rclpy
    node = _hidden_node(rclpy, 'echo')
    try:
        type_name = args.message_type or _discover_topic_type(rclpy, node, args.topic_name,
                                                              args.timeout)
        if type_name is None:
            print(f"error: topic '{args.topic_name}' not found within {args.timeout} s; "
                  'give its type to wait for it', file=sys.stderr)
            return EXIT_TIMEOUT
        msg_type = import_type(type_name, 'msg')
        received = []

        def on_message(msg):
            received.append(1)
            if args.field:
                value = msg
                for part in args.field.split('.'):
                    value = getattr(value, part)
                print(value)
            else:
                print(message_to_yaml(msg, None if args.full_length else 128), end='')
            print('---', flush=True)

        node.create_subscription(msg_type, args.topic_name, on_message,
                                 _matching_qos(node, args.topic_name))
        deadline = None if args.timeout_total is None else time.monotonic() + args.timeout_total
        want = 1 if args.once else args.count
        while rclpy.ok() and (want is None or len(received) < want):
            if deadline is not None and time.monotonic() > deadline:
                break
            rclpy.spin_once(node, timeout_sec=0.1)
        if want is not None and len(received) < want:
            print(f'error: received {len(received)} of {want} message(s) before the timeout',
                  file=sys.stderr)
            return EXIT_TIMEOUT
        return 0
    except KeyboardInterrupt:
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _graph_list(kind: str, args) -> int:
    import rclpy
    node = _hidden_node(rclpy, 'list')
    try:
        def graph():
            return (node.get_service_names_and_types() if kind == 'service'
                    else node.get_topic_names_and_types())

        # Discovery has no end signal: spin for --wait seconds, then on while the graph still
        # grows (a loaded machine can take longer than usual), at most three times as long.
        start = time.monotonic()
        seen, last_change = 0, start
        while True:
            rclpy.spin_once(node, timeout_sec=0.05)
            now = time.monotonic()
            count = len(graph())
            if count != seen:
                seen, last_change = count, now
            if now - start >= args.wait and now - last_change >= STABLE_GRAPH_S:
                break
            if now - start >= 3 * args.wait:
                break
        items = graph()
        for name, types in sorted(items):
            print(f"{name} [{', '.join(types)}]" if args.show_types else name)
        return 0
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def _add_list_verb(verbs, kind: str) -> None:
    """``orienter service list`` / ``orienter topic list``."""
    verb = verbs.add_parser('list', help=f'list the {kind}s in the ROS graph')
    verb.add_argument('-t', '--show-types', action='store_true', help=f'show {kind} types')
    verb.add_argument('--wait', type=float, default=2.0,
                      help='least discovery time in s (default 2)')
    verb.set_defaults(func=lambda a: _graph_list(kind, a))


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='orienter', description=__doc__.split('\n\n')[0],
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split('\n\n', 1)[1])
    verbs = parser.add_subparsers(dest='command', required=True, metavar='{service,topic}')

    service = verbs.add_parser('service', help='call or list services')
    service_verbs = service.add_subparsers(dest='verb', required=True, metavar='{call,list}')
    call = service_verbs.add_parser(
        'call', help='call a service with a YAML request (as ros2 service call)',
        description='Call a service; values use the YAML syntax of ros2 service call.')
    call.add_argument('service_name', help='e.g. /plan_orientation')
    call.add_argument('service_type', help='e.g. orienter_interfaces/srv/PlanOrientation')
    call.add_argument('values', nargs='?', default='{}',
                      help="request fields as YAML, e.g. \"{part: {name: a}}\" (default '{}')")
    call.add_argument('--stdin', action='store_true', help='read the values from standard input')
    call.add_argument('-r', '--rate', type=float, default=1.0,
                      help='calls per second when --repeat > 1 (default 1)')
    call.add_argument('--repeat', type=int, default=1, help='number of calls (default 1)')
    call.add_argument('--timeout', type=float, default=10.0,
                      help='seconds to wait for the service and for each response (default 10)')
    call.add_argument('--yaml', action='store_true',
                      help='print the response as YAML instead of its repr')
    call.set_defaults(func=service_call)
    _add_list_verb(service_verbs, 'service')

    topic = verbs.add_parser('topic', help='echo or list topics')
    topic_verbs = topic.add_subparsers(dest='verb', required=True, metavar='{echo,list}')
    echo = topic_verbs.add_parser(
        'echo', help='print messages of a topic as YAML (as ros2 topic echo)',
        description='Print each message as YAML followed by ---, like ros2 topic echo.')
    echo.add_argument('topic_name', help='e.g. /jaw_width')
    echo.add_argument('message_type', nargs='?', help='e.g. std_msgs/msg/Float64 '
                      '(default: discovered from the graph)')
    echo.add_argument('--once', action='store_true', help='print one message and exit')
    echo.add_argument('--count', type=int, default=None, help='exit after this many messages')
    echo.add_argument('--field', help='print only this field, e.g. data')
    echo.add_argument('-f', '--full-length', action='store_true', help='do not truncate arrays')
    echo.add_argument('--timeout', type=float, default=10.0,
                      help='seconds to wait for the topic to appear (default 10)')
    echo.add_argument('--timeout-total', type=float, default=None,
                      help='stop after this many seconds in all (exit 2 if too few messages)')
    echo.set_defaults(func=topic_echo)
    _add_list_verb(topic_verbs, 'topic')
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except FieldError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == '__main__':
    sys.exit(main())
