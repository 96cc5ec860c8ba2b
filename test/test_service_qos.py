"""Every service server and client of the cell and its benchmarks uses ``qos.SERVICE_QOS``.

With rmw's default depth 10 a busy service loses calls (the comment at ``SERVICE_QOS`` in
``orienter_nodes/nodes/qos.py``), so every ``create_service`` / ``create_client`` passes
``qos_profile=`` (``SERVICE_QOS``), or goes through ``ros_client.service_client``.
"""

import ast
import pathlib

REPO_ROOT = pathlib.Path(__file__).resolve().parents[1]
CALLS = ('create_service', 'create_client')
DEFAULT_QOS_ON_PURPOSE = {
    # the service-load benchmark's baseline: rmw's default QoS, to show the calls it loses
    ('bench/load_clients.py', 'create_client'),
}


def calls_without_qos():
    """(file, line, call) of every create_service / create_client without qos_profile."""
    out = []
    for folder in ('orienter_nodes', 'bench'):
        for path in sorted((REPO_ROOT / folder).rglob('*.py')):
            rel = str(path.relative_to(REPO_ROOT))
            for node in ast.walk(ast.parse(path.read_text(), rel)):
                if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                        and node.func.attr in CALLS):
                    continue
                has_qos = any(k.arg == 'qos_profile' for k in node.keywords)
                if not has_qos and (rel, node.func.attr) not in DEFAULT_QOS_ON_PURPOSE:
                    out.append((rel, node.lineno, node.func.attr))
    return out


def actions_without_qos():
    """(file, line, class) of every ``ActionServer(...)`` / ``ActionClient(...)`` that does not
    pass ``**ACTION_QOS`` (its three services would fall back to rmw's depth 10)."""
    out = []
    for folder in ('orienter_nodes', 'bench'):
        for path in sorted((REPO_ROOT / folder).rglob('*.py')):
            rel = str(path.relative_to(REPO_ROOT))
            for node in ast.walk(ast.parse(path.read_text(), rel)):
                if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                        and node.func.id in ('ActionServer', 'ActionClient')):
                    continue
                if not any(k.arg is None and 'ACTION_QOS' in ast.unparse(k.value)
                           for k in node.keywords):
                    out.append((rel, node.lineno, node.func.id))
    return out


def test_every_service_and_client_uses_the_service_qos():
    assert calls_without_qos() == []


def test_every_action_server_and_client_uses_the_service_qos():
    assert actions_without_qos() == []
