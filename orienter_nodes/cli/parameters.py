"""The ``param`` verbs' client of a node's standard parameter services (``/<node>/list_parameters``,
``get_parameters``, ``set_parameters``, ``describe_parameters``), as ``ros2 param`` uses them.

``remote_parameters`` finds the node and its services within ``--timeout``; ``call`` bounds each
request by the same timeout, so no verb waits forever.
"""

from __future__ import annotations

import contextlib
import sys

from orienter_nodes.cli.graph import hidden_node, not_found, wait_for_node

TYPE_NAMES = {0: 'not set', 1: 'boolean', 2: 'integer', 3: 'double', 4: 'string',
              5: 'byte array', 6: 'boolean array', 7: 'integer array', 8: 'double array',
              9: 'string array'}
"""``rcl_interfaces/msg/ParameterType`` -> the word ros2 param prints."""

VALUE_LABELS = {1: 'Boolean value is:', 2: 'Integer value is:', 3: 'Double value is:',
                4: 'String value is:', 5: 'Byte values are:', 6: 'Boolean values are:',
                7: 'Integer values are:', 8: 'Double values are:', 9: 'String values are:'}
"""The label ``ros2 param get`` puts before a value of each type."""


class ParamError(RuntimeError):
    """The node or its parameter services are not there, or a call was not answered."""


def add_node_arguments(parser, optional: bool = False) -> None:
    """``node_name`` first and the options every param verb shares, in ros2 param's order."""
    parser.add_argument('node_name', nargs='?' if optional else None,
                        help='name of the node, e.g. /planner' + (' (default: every node)'
                                                                  if optional else ''))
    parser.add_argument('--include-hidden-nodes', action='store_true',
                        help='consider hidden nodes as well')
    parser.add_argument('--timeout', type=float, default=5.0,
                        help='s to wait for the node and for each answer (default 5)')


@contextlib.contextmanager
def remote_parameters(args):
    """(node, client) for the parameter services of ``args.node_name``, or ``ParamError``."""
    from rclpy.parameter_client import AsyncParameterClient
    from orienter_nodes.nodes.qos import SERVICE_QOS
    with hidden_node('param') as node:
        full = wait_for_node(node, args.node_name, args.timeout)
        if full is None:
            raise ParamError(f"node '{args.node_name}' not found within {args.timeout:g} s")
        client = AsyncParameterClient(node, full, qos_profile=SERVICE_QOS)
        if not client.wait_for_services(timeout_sec=args.timeout):
            raise ParamError(f'parameter services of {full} not available')
        yield node, client


def call(node, future, timeout: float):
    """The result of a parameter service ``future``, answered within ``timeout`` s."""
    import rclpy
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout)
    if not future.done():
        raise ParamError(f'no answer within {timeout:g} s')
    return future.result()


def all_names(node, client, timeout: float) -> list[str]:
    """The sorted names of every parameter the node has declared."""
    return sorted(call(node, client.list_parameters(), timeout).result.names)


def python_value(value):
    """A ``ParameterValue`` as plain Python (lists, not arrays: YAML prints them as lists)."""
    from rclpy.parameter import parameter_value_to_python
    plain = parameter_value_to_python(value)
    return plain.tolist() if hasattr(plain, 'tolist') else (
        list(plain) if isinstance(plain, (tuple, bytes)) else plain)


def set_results(node, client, parameters, timeout: float, named: bool) -> int:
    """Set ``parameters`` (``rcl_interfaces/msg/Parameter``s) in one request and print each
    outcome as ``ros2 param set`` (``named`` False) or ``ros2 param load`` does; a refusal and
    the node's reason go to stderr. Returns 0 only if every one was accepted."""
    from rclpy.parameter import Parameter
    results = call(node, client.set_parameters(
        [Parameter.from_parameter_msg(p) for p in parameters]), timeout).results
    status = 0
    for parameter, result in zip(parameters, results):
        label = f' {parameter.name}' if named else ''
        if result.successful:
            line = f'Set parameter{label} successful'
        else:
            line = f'Set parameter{label} failed' if named else 'Setting parameter failed'
            status = 1
        print(line + (f': {result.reason}' if result.reason else ''),
              file=sys.stderr if not result.successful else sys.stdout)
    return status


def run(args, body) -> int:
    """``body(node, client)`` against ``args.node_name``'s parameter services; a missing node
    or an unanswered call is an error with the domain hint (exit ``EXIT_TIMEOUT``)."""
    try:
        with remote_parameters(args) as (node, client):
            return body(node, client) or 0
    except ParamError as exc:
        return not_found(str(exc))
