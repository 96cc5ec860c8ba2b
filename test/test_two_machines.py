"""The cell split over two machines: two network namespaces joined by a veth pair.

Namespace ``a`` runs the planner and the gripper (``orienter_cell --nodes planner,gripper
--scenario none --keep-running``); namespace ``b`` runs the gripper scenario alone (``--nodes
none --scenario gripper``), so every call crosses the veth link. Both use
``--discovery-range subnet`` and UDP only (``FASTDDS_BUILTIN_TRANSPORTS=UDPv4``: two real
machines share no memory, so the shared-memory transport must not carry the data here). This is
the README's two-machine recipe, run as it is written.

Creating namespaces needs root (``ip netns``); without it the test is skipped and says why.
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[1]


def ip(*args: str) -> None:
    subprocess.run(['ip', *args], check=True, capture_output=True, text=True, timeout=20)


@pytest.fixture
def two_hosts():
    """Two namespaces ``(a, b)`` with addresses 10.231.N.1 and .2 on a veth pair."""
    tag = os.getpid() % 200
    a, b = f'orienter_a{tag}', f'orienter_b{tag}'
    try:
        ip('netns', 'add', a)
    except (OSError, subprocess.CalledProcessError) as exc:
        pytest.skip(f'network namespaces are not permitted here (ip netns add: '
                    f'{getattr(exc, "stderr", exc)}); the two-machine test cannot run')
    try:
        ip('netns', 'add', b)
        ip('link', 'add', f'va{tag}', 'type', 'veth', 'peer', 'name', f'vb{tag}')
        for ns, dev, addr in ((a, f'va{tag}', f'10.231.{tag}.1/24'),
                              (b, f'vb{tag}', f'10.231.{tag}.2/24')):
            ip('link', 'set', dev, 'netns', ns)
            ip('-n', ns, 'addr', 'add', addr, 'dev', dev)
            ip('-n', ns, 'link', 'set', dev, 'up', 'multicast', 'on')
            ip('-n', ns, 'link', 'set', 'lo', 'up')
            ip('-n', ns, 'route', 'add', '224.0.0.0/4', 'dev', dev)
        yield a, b
    finally:
        for ns in (a, b):
            subprocess.run(['ip', 'netns', 'del', ns], capture_output=True, timeout=20)


def cell_in(ns: str, *args: str, **popen) -> subprocess.Popen:
    env = dict(os.environ, FASTDDS_BUILTIN_TRANSPORTS='UDPv4', PYTHONUNBUFFERED='1')
    return subprocess.Popen(['ip', 'netns', 'exec', ns, sys.executable, '-m',
                             'orienter_nodes.orchestrator.main', '--discovery-range', 'subnet',
                             '--domain-id', os.environ['ROS_DOMAIN_ID'], '--no-plots', *args],
                            env=env, cwd=ROOT, text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, **popen)


def test_the_gripper_scenario_runs_against_nodes_on_another_machine(two_hosts, tmp_path):
    a, b = two_hosts
    nodes = cell_in(a, '--nodes', 'planner,gripper', '--scenario', 'none', '--keep-running',
                    '--output-dir', str(tmp_path / 'a'))
    try:
        lines, deadline = [], time.monotonic() + 120
        while time.monotonic() < deadline:
            line = nodes.stdout.readline()
            lines.append(line)
            if 'cell running' in line or not line:
                break
        assert 'cell running' in lines[-1], ''.join(lines)
        scenario = cell_in(b, '--nodes', 'none', '--scenario', 'gripper',
                           '--output-dir', str(tmp_path / 'b'))
        out, _ = scenario.communicate(timeout=300)
        assert scenario.returncode == 0, out
        assert '0 node process(es)' in out and '-> PASS' in out, out
    finally:
        nodes.send_signal(2)
        try:
            nodes.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            nodes.kill()
            nodes.communicate()
