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


def calls_in_project():
    """(file, call node) of every call in ``orienter_nodes/`` and ``bench/``."""
    for folder in ('orienter_nodes', 'bench'):
        for path in sorted((REPO_ROOT / folder).rglob('*.py')):
            rel = str(path.relative_to(REPO_ROOT))
            for node in ast.walk(ast.parse(path.read_text(), rel)):
                if isinstance(node, ast.Call):
                    yield rel, node


def calls_without_qos():
    """(file, line, call) of every create_service / create_client without qos_profile."""
    return [(rel, node.lineno, node.func.attr) for rel, node in calls_in_project()
            if isinstance(node.func, ast.Attribute) and node.func.attr in CALLS
            and not any(k.arg == 'qos_profile' for k in node.keywords)
            and (rel, node.func.attr) not in DEFAULT_QOS_ON_PURPOSE]


def actions_without_qos():
    """(file, line, class) of every ``ActionServer(...)`` / ``ActionClient(...)`` that does not
    pass ``**ACTION_QOS`` (its three services would fall back to rmw's depth 10)."""
    return [(rel, node.lineno, node.func.id) for rel, node in calls_in_project()
            if isinstance(node.func, ast.Name) and node.func.id in ('ActionServer', 'ActionClient')
            and not any(k.arg is None and 'ACTION_QOS' in ast.unparse(k.value)
                        for k in node.keywords)]


def test_every_service_and_client_uses_the_service_qos():
    assert calls_without_qos() == []


def test_every_action_server_and_client_uses_the_service_qos():
    assert actions_without_qos() == []
