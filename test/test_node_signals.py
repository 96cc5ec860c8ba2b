"""A node executable stops cleanly on SIGTERM and SIGINT, also on a burst of them.

The orchestrator stops its nodes with SIGINT, and a node whose orchestrator dies gets SIGTERM:
the parent-death signal (orienter_nodes/orchestrator/process.py), which Linux sends once for
every thread of the dying orchestrator as the node is handed from one to the next, so a burst
of a dozen or more.  A handler that takes a lock (``threading.Event.set``) deadlocks when the
next signal of the burst runs it again inside itself; the node then outlives its cell.  Each
trial signals a fresh planner at a random moment after it is ready.
"""

import os
import random
import signal
import subprocess
import sys
import time

import pytest

from conftest import REPO_ROOT

pytestmark = [pytest.mark.ros]

TRIALS = 6
BURST = 50              # signals within about 50 ms, as from a dying orchestrator's threads
STOP_TIMEOUT = 20.0     # s: generous for a busy machine; a deadlocked node never exits


def _start_planner():
    return subprocess.Popen(
        [sys.executable, '-m', 'orienter_nodes.nodes.planner_node', '--ros-args',
         '--params-file', str(REPO_ROOT / 'config' / 'planner.yaml')],
        cwd=REPO_ROOT, env=dict(os.environ), stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE, text=True)


def _wait_until_ready(proc):
    for line in proc.stderr:
        if 'planner ready' in line:
            return
    pytest.fail(f'the planner exited before it was ready (code {proc.wait()})')


@pytest.mark.parametrize('signum', [signal.SIGTERM, signal.SIGINT], ids=['SIGTERM', 'SIGINT'])
def test_the_planner_stops_on_a_burst_of_signals_at_any_moment(signum):
    rng = random.Random(signum)
    for trial in range(TRIALS // 2):
        proc = _start_planner()
        try:
            _wait_until_ready(proc)
            time.sleep(rng.uniform(0.0, 1.0))
            for _ in range(BURST):
                proc.send_signal(signum)
                time.sleep(rng.uniform(0.0, 0.002))
            try:
                code = proc.wait(STOP_TIMEOUT)
            except subprocess.TimeoutExpired:
                pytest.fail(f'trial {trial}: the planner ignored {signum.name} for '
                            f'{STOP_TIMEOUT:g} s')
            assert code == 0, f'trial {trial}: exit code {code} after {signum.name}'
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
