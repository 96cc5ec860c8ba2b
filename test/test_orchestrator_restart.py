"""The orchestrator's restart policy (launch's respawn, with a limit and a back-off).

A stand-in child that exits at once is restarted up to its limit, with growing delays, each
restart recorded; past the limit it is reported as died; without a policy a death is an error
at once, and a shutdown never restarts anything.
"""

import sys
import time

import pytest

from orienter_nodes.orchestrator.supervisor import Cell, ChildDied, NodeSpec, RestartPolicy
from conftest import REPO_ROOT


def exiting_spec(name, policy, code=3):
    """A 'node' that prints a line and exits with ``code``."""
    return NodeSpec(name, 'this.module.is.not.used', restart=policy)


class ExitingCell(Cell):
    """A cell whose children run a one-line Python program instead of a node module."""

    def __init__(self, *args, program, **kwargs):
        super().__init__(*args, **kwargs)
        self.program = program

    def start(self, spec):
        spec = NodeSpec(spec.name, spec.module, restart=spec.restart)
        object.__setattr__(spec, 'argv', lambda root: [sys.executable, '-c', self.program])
        return super().start(spec)


def wait_until(predicate, timeout=20.0):
    deadline = time.monotonic() + timeout
    while not predicate() and time.monotonic() < deadline:
        time.sleep(0.05)
    return predicate()


def test_the_policy_backs_off_and_stops_at_its_limit():
    policy = RestartPolicy(limit=3, delay=0.5, backoff=2.0, max_delay=1.5)
    assert [policy.delay_before(k) for k in (1, 2, 3, 4)] == [0.5, 1.0, 1.5, 1.5]
    assert [policy.allows(k) for k in (1, 3, 4)] == [True, True, False]
    assert RestartPolicy(limit=-1).allows(10_000) and not RestartPolicy().allows(1)
    for bad in ({'limit': -2}, {'delay': -1.0}, {'backoff': 0.5}, {'delay': 20.0}):
        with pytest.raises(ValueError):
            RestartPolicy(**bad)


def test_a_dying_child_is_restarted_up_to_the_limit_then_reported(tmp_path):
    cell = ExitingCell(REPO_ROOT, 0, tmp_path, program='print("up"); raise SystemExit(3)')
    try:
        cell.start(exiting_spec('flaky', RestartPolicy(limit=2, delay=0.1, backoff=2.0)))
        assert wait_until(lambda: cell.died), 'the child was never reported as died'
        assert [(r.name, r.exit_code, r.attempt) for r in cell.restarts] == \
            [('flaky', 3, 1), ('flaky', 3, 2)]
        assert [r.delay for r in cell.restarts] == [0.1, 0.2]
        assert len({r.pid for r in cell.restarts}) == 2
        with pytest.raises(ChildDied, match="'flaky' died with exit code 3"):
            cell.check()
        assert (tmp_path / 'flaky.died1.log').read_text().strip() == 'up'
        assert 'restarted after 0.1 s' in cell.restart_report()[0]
    finally:
        cell.shutdown()


def test_without_a_policy_a_death_is_an_error_and_shutdown_restarts_nothing(tmp_path):
    cell = ExitingCell(REPO_ROOT, 0, tmp_path, program='import time; time.sleep(60)')
    cell.start(exiting_spec('steady', RestartPolicy(limit=5, delay=0.0)))
    cell.start(exiting_spec('fragile', RestartPolicy()))
    cell.processes['fragile'].kill()
    assert wait_until(lambda: cell.died)
    assert cell.died[0].name == 'fragile' and not cell.restarts
    cell.shutdown()
    time.sleep(0.5)
    assert not cell.restarts and not cell.processes
