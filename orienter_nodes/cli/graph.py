"""What every CLI verb needs of the ROS graph: a hidden node, bounded waits for discovery, the
hidden-name rule and the hint a client on the wrong domain needs.

Discovery has no end signal, so each wait here is bounded: by the caller's timeout, or for the
list verbs by ``--wait`` and a stable graph.
"""

from __future__ import annotations

import contextlib
import os
import sys
import time

from orienter_nodes.nodes.dds_profile import use_project_profile
from orienter_nodes.nodes.discovery import domain_hint

STABLE_GRAPH_S = 1.0   # list verbs: the graph must stop growing for this long


@contextlib.contextmanager
def hidden_node(name: str, rclpy_signals: bool = True):
    """An rclpy context and a node whose name starts with ``_`` (hidden from the graph's lists,
    and so are its own services); both are shut down on leaving. With ``rclpy_signals`` False,
    Ctrl-C only raises ``KeyboardInterrupt`` and the context stays up, so a verb can still talk
    to the graph (``action send_goal`` cancels its goal); otherwise rclpy's handlers end the
    context on SIGINT and SIGTERM."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    use_project_profile()
    rclpy.init(args=None, signal_handler_options=None if rclpy_signals
               else SignalHandlerOptions.NO)
    node = rclpy.create_node(f'_orienter_cli_{name}_{os.getpid()}',
                             start_parameter_services=False)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def is_hidden(name: str) -> bool:
    """ros2cli's rule: a name with a token that starts with ``_`` (``/a/_action/status``, the
    CLI's own ``/_orienter_cli_...`` node) is hidden unless ``--include-hidden-*`` is given."""
    return any(token.startswith('_') for token in name.split('/'))


def not_found(what: str) -> int:
    """Print ``error: <what>`` and the domain hint to stderr; the exit status of a miss."""
    from orienter_nodes.cli import EXIT_TIMEOUT
    print(f'error: {what}\n{domain_hint(os.environ.get("ROS_DOMAIN_ID", "0"))}', file=sys.stderr)
    return EXIT_TIMEOUT


def interrupted():
    """The exceptions of Ctrl-C and SIGTERM under rclpy's signal handlers."""
    from rclpy.executors import ExternalShutdownException
    return (KeyboardInterrupt, ExternalShutdownException)


def spin_until(node, found, timeout: float):
    """Spin ``node`` until ``found()`` returns something true (returned) or ``timeout`` s pass
    (None): the bounded wait behind every lookup of a name in the graph."""
    import rclpy
    deadline = time.monotonic() + timeout
    while True:
        value = found()
        if value or time.monotonic() >= deadline:
            return value or None
        rclpy.spin_once(node, timeout_sec=0.05)


def discover_topic_type(node, topic: str, timeout: float) -> str | None:
    """The first type the graph lists for ``topic``, or None if it does not appear in time."""
    return spin_until(node, lambda: names_and_types(node, 'topic').get(topic, [None])[0],
                      timeout)


def names_and_types(node, kind: str) -> dict[str, list[str]]:
    """{name: types} of every ``kind`` ('service', 'topic', 'action' or 'node') discovered."""
    if kind == 'service':
        return dict(node.get_service_names_and_types())
    if kind == 'topic':
        return dict(node.get_topic_names_and_types())
    if kind == 'action':
        from rclpy.action import get_action_names_and_types
        return dict(get_action_names_and_types(node))
    return {name: [] for name in node.get_fully_qualified_node_names()}


def settled_graph(node, kind: str, wait: float) -> dict[str, list[str]]:
    """``names_and_types`` after ``wait`` s, spinning on while the graph still grows (a loaded
    machine can take longer than usual), at most three times as long."""
    import rclpy
    start = time.monotonic()
    seen, last_change = 0, start
    while True:
        rclpy.spin_once(node, timeout_sec=0.05)
        now = time.monotonic()
        count = len(names_and_types(node, kind))
        if count != seen:
            seen, last_change = count, now
        if now - start >= wait and now - last_change >= STABLE_GRAPH_S:
            break
        if now - start >= 3 * wait:
            break
    return names_and_types(node, kind)


def add_wait_argument(parser) -> None:
    """``--wait``: how long a graph query lets discovery run."""
    parser.add_argument('--wait', type=float, default=2.0,
                        help='least discovery time in s (default 2)')


def add_list_arguments(parser, kind: str) -> None:
    """The options of ``orienter <kind> list``."""
    parser.add_argument('-t', '--show-types', action='store_true', help=f'show {kind} types')
    parser.add_argument('-c', '--count-' + kind + 's', dest='count', action='store_true',
                        help=f'only print the number of {kind}s')
    parser.add_argument(f'--include-hidden-{kind}s', dest='include_hidden', action='store_true',
                        help=f'also list hidden {kind}s (a name token starting with _)')
    add_wait_argument(parser)


def visible(graph: dict, include_hidden: bool) -> list[tuple[str, list[str]]]:
    """The sorted (name, types) of ``graph`` without the hidden names unless asked for."""
    return sorted((n, t) for n, t in graph.items() if include_hidden or not is_hidden(n))


def list_graph(kind: str, args) -> int:
    """Print the discovered names of ``kind``, sorted, with their types if asked; on an empty
    graph say which domain was searched."""
    with hidden_node('list') as node:
        entries = visible(settled_graph(node, kind, args.wait), args.include_hidden)
    if args.count:
        print(len(entries))
    for name, types in entries:
        print(f"{name} [{', '.join(types)}]" if getattr(args, 'show_types', False) else name)
    if not entries:
        print(domain_hint(os.environ.get("ROS_DOMAIN_ID", "0")), file=sys.stderr)
    return 0


def node_names(node) -> list[str]:
    """Fully qualified names of the nodes discovered, ``/name`` in the root namespace."""
    return node.get_fully_qualified_node_names()


def wait_for_node(node, name: str, timeout: float) -> str | None:
    """The fully qualified ``name`` (a leading ``/`` added) once discovered, else None."""
    full = name if name.startswith('/') else '/' + name
    return spin_until(node, lambda: full if full in node_names(node) else None, timeout)


def server_types(node, kind: str, name: str) -> list[str]:
    """The types the servers of service or action ``name`` offer (clients, this CLI's own
    among them, are not asked: their type is what the caller chose)."""
    from rclpy.action import get_action_server_names_and_types_by_node
    found = set()
    for node_name, namespace in node.get_node_names_and_namespaces():
        servers = (node.get_service_names_and_types_by_node(node_name, namespace)
                   if kind == 'service' else
                   get_action_server_names_and_types_by_node(node, node_name, namespace))
        found.update(t for n, types in servers if n == name for t in types)
    return sorted(found)


def check_server(node, kind: str, name: str, wanted: str, timeout: float,
                 ready) -> int | None:
    """None when the service or action ``name`` is offered with type ``wanted`` (``pkg/Name``
    or ``pkg/kind/Name``) and ``ready(timeout_sec=...)``, the client's wait for its server, says
    it is ready; else print why not (not found, with the domain hint, or a type mismatch naming
    both types) and return the exit status."""
    from orienter_nodes.cli import EXIT_BAD_INPUT
    types = spin_until(node, lambda: server_types(node, kind, name), timeout)
    if types is None:
        return not_found(f"{kind} '{name}' not available after {timeout:g} s")
    parts = wanted.strip('/').split('/')
    full = f'{parts[0]}/{"srv" if kind == "service" else kind}/{parts[-1]}'
    if full not in types:
        print(f"error: type mismatch: {kind} '{name}' has type {', '.join(types)}, not {full}",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    if not ready(timeout_sec=timeout):
        return not_found(f"{kind} '{name}' not ready after {timeout:g} s")
    return None


def list_verb(kind: str):
    """(add_arguments, main) of ``orienter <kind> list``."""
    return (lambda parser: add_list_arguments(parser, kind)), (lambda args: list_graph(kind, args))


def type_verb(kind: str):
    """(add_arguments, main) of ``orienter <kind> type``."""
    return (lambda parser: add_name_arguments(parser, kind)), (lambda args: print_type(kind, args))


def find_verb(kind: str):
    """(add_arguments, main) of ``orienter <kind> find``."""
    return ((lambda parser: add_find_arguments(parser, kind)),
            (lambda args: find_by_type(kind, args)))


def add_name_arguments(parser, kind: str) -> None:
    """The options of ``orienter <kind> type NAME``."""
    parser.add_argument(f'{kind}_name', help=f'name of the {kind}')
    parser.add_argument(f'--include-hidden-{kind}s', dest='include_hidden', action='store_true',
                        help=f'consider hidden {kind}s as well')
    parser.add_argument('--timeout', type=float, default=5.0,
                        help=f's to wait for the {kind} to appear (default 5)')


def print_type(kind: str, args) -> int:
    """``ros2 <kind> type``: the type(s) of one topic or service, one a line."""
    name = getattr(args, f'{kind}_name')
    with hidden_node('type') as node:
        types = spin_until(node, lambda: names_and_types(node, kind).get(name), args.timeout)
    if types is None or (is_hidden(name) and not args.include_hidden):
        return not_found(f"{kind} '{name}' not found within {args.timeout:g} s")
    print(*types, sep='\n')
    return 0


def add_find_arguments(parser, kind: str) -> None:
    """The options of ``orienter <kind> find TYPE``."""
    parser.add_argument(f'{kind}_type', help=f'the {kind} type to look for, e.g. '
                        + ('std_srvs/srv/Trigger' if kind == 'service' else 'std_msgs/msg/Float64'))
    parser.add_argument('-c', f'--count-{kind}s', dest='count', action='store_true',
                        help=f'only print the number of {kind}s found')
    parser.add_argument(f'--include-hidden-{kind}s', dest='include_hidden', action='store_true',
                        help=f'consider hidden {kind}s as well')
    add_wait_argument(parser)


def find_by_type(kind: str, args) -> int:
    """``ros2 <kind> find``: the names offered with one type, sorted."""
    wanted = getattr(args, f'{kind}_type')
    with hidden_node('find') as node:
        entries = visible(settled_graph(node, kind, args.wait), args.include_hidden)
    names = [name for name, types in entries if wanted in types]
    print(len(names)) if args.count else print(*names, sep='\n')
    if not entries:
        print(domain_hint(os.environ.get("ROS_DOMAIN_ID", "0")), file=sys.stderr)
    return 0
