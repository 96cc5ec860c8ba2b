"""The orchestrator ``orienter_cell`` as a user runs it: a real process starting real nodes."""

import importlib
import os
import pathlib
import re
import signal
import subprocess
import sys
import threading
import time

from orienter_interfaces.action import ExecutePlan
import pytest
from rclpy.action import ActionClient
from std_srvs.srv import Trigger

from orienter_nodes.errors import InputError
from orienter_nodes.orchestrator import config as cell_config
from orienter_nodes.orchestrator.ros_client import (
    call_service, CallTimeout, run_action, ServerGone, service_client)
from orienter_nodes.nodes.process_probe import fast_dds_pid_bits, process_alive
from orienter_nodes.orchestrator.server_watch import request_topic
from support import planner_cell_file

pytestmark = pytest.mark.ros

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _run(*args, timeout=120):
    return subprocess.run([sys.executable, '-m', 'orienter_nodes.orchestrator.main', *args],
                          capture_output=True, text=True, timeout=timeout, env=dict(os.environ))


def test_help_and_scenario_list():
    assert 'usage: orienter_cell' in _run('--help').stdout
    listed = _run('--list-scenarios').stdout
    for name in ('cell', 'orientation', 'gripper', 'registration', 'recognition', 'swarm'):
        assert name in listed


def test_default_config_parses_and_names_every_default_part():
    cfg = cell_config.load(ROOT / 'config' / 'cell.yaml')
    assert set(cfg.parts) == {
        'rectangle_2to1', 'triangle_345', 'l_shape', 'isosceles_trapezoid', 'regular_triangle',
        'square', 'regular_pentagon', 'regular_hexagon', 'random_12gon'}
    assert len(cfg.parts['random_12gon']) == 12
    assert {n.name for n in cfg.nodes} >= {'planner', 'gripper', 'camera', 'hex_world', 'belt',
                                           'hull_sensor', 'cell_controller', 'station_0',
                                           'cell_view'}
    assert cfg.scenarios[0] == 'cell'


def test_orientation_scenario_prints_a_checked_plan_per_part_and_stops_cleanly(tmp_path):
    result = _run('--config', str(planner_cell_file(tmp_path)),
                  '--output-dir', str(tmp_path / 'out'),
                  '--no-plots', '--domain-id', os.environ['ROS_DOMAIN_ID'])
    assert result.returncode == 0, result.stdout + result.stderr
    for part in cell_config.load(ROOT / 'config' / 'cell.yaml').parts:
        assert any(line.strip().startswith(part) and '1 final orientation from 720 starts' in line
                   for line in result.stdout.splitlines()), part
    assert 'regular_pentagon' in result.stdout and '-> PASS' in result.stdout
    assert 'stopped 1 node process(es) cleanly' in result.stdout
    latest = tmp_path / 'out' / 'latest'
    assert latest.is_symlink() and (latest / 'planner.log').exists()
    first_run = latest.resolve()
    # readable timestamps: local date and time to the millisecond, not epoch seconds
    ready = [line for line in (latest / 'planner.log').read_text().splitlines()
             if 'planner ready' in line]
    assert ready and re.match(r'\[INFO\] \[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[planner\]',
                              ready[0]), ready
    cfg = cell_config.load(ROOT / 'config' / 'cell.yaml')
    for part in cfg.curved_parts:          # squeeze, and push-grasp where the config asks
        assert any(line.strip().startswith(part) and '1 final orientation' in line
                   for line in result.stdout.splitlines()), part
    pushed = cfg.sections['orientation']['push_grasp']
    assert all(f'{name} (push)' in result.stdout for name in pushed)
    plans = len(cfg.parts) + len(cfg.curved_parts) + len(pushed)
    health = result.stdout.split('health (/diagnostics):\n', 1)[1].splitlines()
    assert health[0].split() == ['/planner', 'OK', str(plans), 'served,', '0', 'refused,', '0',
                                 'internal', 'error(s)']


def test_each_run_keeps_its_own_logs_and_latest_points_at_the_newest(tmp_path):
    args = ('--config', str(planner_cell_file(tmp_path)), '--output-dir', str(tmp_path / 'out'),
            '--no-plots', '--domain-id', os.environ['ROS_DOMAIN_ID'], '--scenario', 'none')
    first, second = _run(*args), _run(*args)
    assert first.returncode == 0 == second.returncode, first.stdout + second.stdout
    runs = sorted((tmp_path / 'out' / 'logs').iterdir())
    assert len(runs) == 2 and all((run / 'planner.log').exists() for run in runs)
    assert (tmp_path / 'out' / 'latest').resolve() == runs[-1].resolve()
    assert '== scenario' not in second.stdout       # --scenario none: the cell only comes up


def test_the_domain_comes_from_the_option_then_the_environment_then_the_config(monkeypatch):
    from orienter_nodes.orchestrator.main import cell_domain
    monkeypatch.delenv('ROS_DOMAIN_ID', raising=False)
    assert cell_domain(None, 42) == 42
    monkeypatch.setenv('ROS_DOMAIN_ID', '17')
    assert cell_domain(None, 42) == 17
    assert cell_domain(5, 42) == 5
    with pytest.raises(InputError, match='outside'):
        cell_domain(300, 42)
    monkeypatch.setenv('ROS_DOMAIN_ID', 'seven')
    with pytest.raises(InputError, match='not a number'):
        cell_domain(None, 42)


def test_nodes_selects_a_subset_and_names_an_unknown_one(tmp_path):
    from orienter_nodes.orchestrator.main import selected_nodes
    specs = cell_config.load(ROOT / 'config' / 'cell.yaml').nodes
    assert [s.name for s in selected_nodes(specs, 'gripper,planner')] == ['planner', 'gripper']
    assert selected_nodes(specs, 'none') == []
    assert len(selected_nodes(specs, None)) == len(specs)
    with pytest.raises(InputError, match="no node gripperr"):
        selected_nodes(specs, 'gripperr')
    result = _run('--nodes', 'gripperr', '--scenario', 'none')
    assert result.returncode == 2 and 'gripperr' in result.stderr


def test_a_child_that_dies_is_reported_with_name_exit_code_and_log(tmp_path):
    # max_hull_vertices below its declared range: the planner refuses to start.
    cell = planner_cell_file(tmp_path, ros_args=['-p', 'max_hull_vertices:=1'])
    result = _run('--config', str(cell), '--output-dir', str(tmp_path / 'out'), '--no-plots',
                  '--domain-id', os.environ['ROS_DOMAIN_ID'])
    assert result.returncode == 1
    assert "node process 'planner' died with exit code" in result.stderr
    assert 'max_hull_vertices' in result.stderr        # its last log lines say why


@pytest.fixture
def keep_running_cell(tmp_path):
    """Start ``orienter_cell --keep-running`` on one planner and read its output until it runs:
    ``start(**popen) -> (proc, lines, node pids)``. Whatever a failed test leaves running (the
    cell, its node) is killed at the end."""
    started = []

    def start(**popen):
        proc = subprocess.Popen(
            [sys.executable, '-m', 'orienter_nodes.orchestrator.main', '--config',
             str(planner_cell_file(tmp_path)), '--output-dir', str(tmp_path / 'out'), '--no-plots',
             '--keep-running', '--domain-id', os.environ['ROS_DOMAIN_ID']],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=dict(os.environ),
            **popen)
        started.append((proc, []))
        lines = []
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            lines.append(line)
            if 'cell running' in line or not line:
                break
        pids = [int(line.split('pid')[1]) for line in lines if 'started planner' in line]
        started[-1][1].extend(pids)
        assert pids, ''.join(lines)
        return proc, lines, pids

    yield start
    for proc, pids in started:
        proc.kill()
        proc.wait()
        for pid in pids:
            if process_alive(pid):
                os.kill(pid, signal.SIGKILL)


def _gone_within(pids, seconds):
    """True once none of ``pids`` is alive (a zombie nobody reaped counts as gone)."""
    deadline = time.monotonic() + seconds
    while any(process_alive(p) for p in pids):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
    return True


def test_ctrl_c_stops_the_cell_and_its_nodes(keep_running_cell):
    proc, lines, pids = keep_running_cell()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 130, ''.join(lines) + out
    assert 'stopped 1 node process(es) cleanly' in out
    with pytest.raises(ProcessLookupError):
        os.kill(pids[0], 0)


def _ignore_sigint():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def test_ctrl_c_stops_a_cell_started_with_sigint_ignored(keep_running_cell):
    # As a non-interactive shell starts a background job: SIGINT ignored, inherited over exec.
    proc, lines, pids = keep_running_cell(preexec_fn=_ignore_sigint)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 130, ''.join(lines) + out
    assert 'stopped 1 node process(es) cleanly' in out
    assert _gone_within(pids, 1.0)


def test_kill_9_of_the_cell_leaves_no_node_behind(keep_running_cell):
    proc, lines, pids = keep_running_cell()
    proc.kill()
    proc.communicate(timeout=30)
    assert _gone_within(pids, 5.0), f'node processes {pids} outlived the cell'


def test_a_node_started_from_another_thread_still_dies_with_its_parent():
    # PR_SET_PDEATHSIG fires when the forking *thread* exits: a child started from a short-lived
    # thread must survive that thread and die with the process only.
    script = f"""
import pathlib, sys, threading, time
sys.path.insert(0, {str(ROOT)!r})
from orienter_nodes.orchestrator.process import spawn
started = []
thread = threading.Thread(target=lambda: started.append(spawn(['sleep', '60'])))
thread.start(); thread.join()
print(started[0].pid, flush=True)
time.sleep(60)
"""
    parent = subprocess.Popen([sys.executable, '-c', script], stdout=subprocess.PIPE, text=True)
    child = int(parent.stdout.readline())
    try:
        time.sleep(0.5)
        assert process_alive(child), 'the child died with the thread that started it'
        parent.kill()
        parent.wait()
        assert _gone_within([child], 5.0)
    finally:
        parent.kill()
        parent.wait()
        if process_alive(child):
            os.kill(child, signal.SIGKILL)


@pytest.mark.parametrize('module, listed', [   # listed: parameters/options --help shows
    ('orienter_nodes.nodes.planner_node', ('max_hull_vertices', 'recognition_max_parts')),
    ('orienter_nodes.nodes.gripper_node', ('publish_rate',)),
    ('orienter_nodes.nodes.camera_node', ('max_residual',)),
    ('orienter_nodes.nodes.recognizer_node', ('max_grasps', 'recognition_max_outline_points')),
    ('orienter_nodes.nodes.hex_world_node', ('round_timeout',)),
    ('orienter_nodes.nodes.hex_module_node', ('first-id',)),
    ('orienter_nodes.nodes.belt_node', ('arrival_rate', 'mix_weights')),
    ('orienter_nodes.nodes.hull_sensor_node', ('pixel_noise',)),
    ('orienter_nodes.nodes.cell_controller_node', ('mode', 'part_timeout')),
    ('orienter_nodes.nodes.cell_view_node', ('foxglove_port', 'gripper_centres_x')),
])
def test_every_node_executable_has_help_and_refuses_unknown_arguments(module, listed):
    helped = subprocess.run([sys.executable, '-m', module, '--help'], capture_output=True,
                            text=True, timeout=30)
    assert helped.returncode == 0 and 'usage:' in helped.stdout
    assert all(name in helped.stdout for name in listed), listed
    bad = subprocess.run([sys.executable, '-m', module, '--no-such-option'],
                         capture_output=True, text=True, timeout=30)
    assert bad.returncode == 2 and 'unrecognized arguments' in bad.stderr


@pytest.mark.parametrize('module, factory', [
    ('planner_node', 'PlannerNode'), ('gripper_node', 'GripperNode'),
    ('camera_node', 'CameraNode'), ('recognizer_node', 'RecognizerNode'),
    ('hex_world_node', 'HexWorldNode'), ('hex_module_node', 'HexModuleNode')])
def test_every_node_executable_helps_with_every_parameter_its_node_declares(
        ros_node, module, factory):
    """The node, built in this process, declares exactly the parameters its ``--help`` lists."""
    node_class = getattr(importlib.import_module(f'orienter_nodes.nodes.{module}'), factory)
    args = (3,) if module == 'hex_module_node' else ()
    node = node_class(*args, namespace='/help_check')
    try:
        declared = set(node.list_parameters([], 0).names)
    finally:
        node.destroy_node()
    declared -= set(ros_node.list_parameters([], 0).names)       # rclpy's own: use_sim_time
    helped = subprocess.run([sys.executable, '-m', f'orienter_nodes.nodes.{module}', '--help'],
                            capture_output=True, text=True, timeout=30)
    listed = set(re.findall(r'^  (\w+) \((?:bool|integer|double|string)\b', helped.stdout, re.M))
    assert declared and listed == declared, helped.stdout


STAND_IN = '''
import sys, time
import rclpy
from rclpy.action import ActionServer
from std_srvs.srv import Trigger
from orienter_interfaces.action import ExecutePlan

def busy(*_):
    print('busy', flush=True)      # the test kills this process now
    time.sleep(120)

name = sys.argv[1]
rclpy.init()
node = rclpy.create_node(name)
node.create_service(Trigger, f'/{name}/slow', busy)
ActionServer(node, ExecutePlan, f'/{name}/execute_plan', busy)
rclpy.spin(node)
'''


class StandIn:
    """A stand-in server process (``STAND_IN``) that is kill -9'd as soon as it starts on a
    call; ``killed`` receives the monotonic time of the kill."""

    def __init__(self, name: str) -> None:
        self.name = name
        self.killed = []
        self.proc = subprocess.Popen([sys.executable, '-c', STAND_IN, name],
                                     stdout=subprocess.PIPE, text=True)
        threading.Thread(target=self._kill_when_busy, daemon=True).start()

    def _kill_when_busy(self):
        if self.proc.stdout.readline().strip() == 'busy':
            self.proc.kill()
            self.killed.append(time.monotonic())

    def stop(self):
        self.proc.kill()
        self.proc.wait()


@pytest.fixture(scope='module')
def stand_ins(ros_node):
    """One stand-in server per test and its client, all started and matched before the first
    server is killed: a killed server stays in the graph for its DDS lease (20 s), so each test
    has its own names; and a stand-in started after the other was killed was, about one run in
    four, not fully discovered within 60 s (some of its endpoints never reached the graph).
    Returns {'service': (stand-in, client), 'action': (stand-in, client)}."""
    service, action = StandIn('stand_in_service'), StandIn('stand_in_action')
    clients = (service_client(ros_node, Trigger, f'/{service.name}/slow'),
               ActionClient(ros_node, ExecutePlan, f'/{action.name}/execute_plan'))
    try:
        assert clients[0].wait_for_service(timeout_sec=60), 'stand-in service not discovered'
        assert clients[1].wait_for_server(timeout_sec=60), 'stand-in action not discovered'
        deadline = time.monotonic() + 30    # the reason names the node: wait for the name
        while not all(any(i.node_name == s.name for i in ros_node.get_subscriptions_info_by_topic(
                request_topic(f'/{s.name}/slow'), no_mangle=True)) for s in (service, action)):
            assert time.monotonic() < deadline, 'stand-in node names not discovered'
            time.sleep(0.1)
        yield {'service': (service, clients[0]), 'action': (action, clients[1])}
    finally:
        ros_node.destroy_client(clients[0])
        clients[1].destroy()
        service.stop()
        action.stop()


def _fails_fast_naming_the_server(call, server):
    with pytest.raises(ServerGone) as failure:
        call()
    assert server.killed, 'the stand-in was never busy'
    assert time.monotonic() - server.killed[0] < 5.0
    assert f"'/{server.name}'" in str(failure.value) and 'has exited' in str(failure.value)
    return str(failure.value)


def test_a_service_call_fails_within_seconds_when_its_server_is_killed(ros_node, stand_ins):
    server, client = stand_ins['service']
    reason = _fails_fast_naming_the_server(
        lambda: call_service(ros_node, client, Trigger.Request(), timeout=60.0), server)
    assert f"service '/{server.name}/slow'" in reason


def test_an_action_goal_fails_within_seconds_when_its_server_is_killed(ros_node, stand_ins):
    server, client = stand_ins['action']
    reason = _fails_fast_naming_the_server(
        lambda: run_action(ros_node, client, ExecutePlan.Goal(), timeout=60.0), server)
    assert f"action '/{server.name}/execute_plan'" in reason


def test_the_server_watch_reads_the_pid_of_a_local_fast_dds_endpoint():
    host = bytes((0x78, 0xfd))
    gid = bytes((0x01, 0x0f)) + host + (4242).to_bytes(2, 'little') + bytes(10)
    assert fast_dds_pid_bits(gid, host) == 4242
    assert fast_dds_pid_bits(gid, bytes((0, 1))) is None          # another host
    assert fast_dds_pid_bits(bytes(16), host) is None             # not Fast DDS
    assert process_alive(os.getpid())
    finished = subprocess.Popen(['true'])
    finished.wait()
    assert not process_alive(finished.pid)


def test_a_client_that_finds_no_server_says_where_it_looked(ros_node):
    client = ros_node.create_client(Trigger, '/no_such_service')
    with pytest.raises(CallTimeout, match=rf"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} "
                                          r'\(discovery range LOCALHOST\).*export ROS_DOMAIN_ID'):
        call_service(ros_node, client, Trigger.Request(), timeout=0.5)
    ros_node.destroy_client(client)


def test_the_test_run_honours_an_exported_ros_domain_id():
    """``make test`` on $ROS_DOMAIN_ID when one is exported (and ORIENTER_TEST_DOMAIN_ID is not);
    a domain from the process id otherwise (test/conftest.py)."""
    probe = ('import conftest; print(conftest.TEST_DOMAIN_ID)')
    env = {k: v for k, v in os.environ.items()
           if k not in ('ORIENTER_TEST_DOMAIN_ID', 'ROS_DOMAIN_ID', 'PYTEST_XDIST_WORKER')}
    exported = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                              cwd=ROOT / 'test', env={**env, 'ROS_DOMAIN_ID': '77'}, timeout=60)
    assert exported.stdout.strip() == '77', exported.stderr
    chosen = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                            cwd=ROOT / 'test', env=env, timeout=60)
    assert 10 <= int(chosen.stdout) <= 99, chosen.stderr
