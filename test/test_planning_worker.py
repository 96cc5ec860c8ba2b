"""``planning.worker.PlanningWorker``: a planning call in a child process, bounded in time."""

import math
import os
import signal
import time

import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.planning.recognition import plan_recognition
from orienter_nodes.planning.recognition.budget import BudgetExceeded, PlanningBudget
from orienter_nodes.planning.worker import PlanningTimeout, PlanningWorker, WorkerError

SQUARE = [(0.0, 0.0), (0.02, 0.0), (0.02, 0.02), (0.0, 0.02)]
RECT = [(0.0, 0.0), (0.04, 0.0), (0.04, 0.02), (0.0, 0.02)]
PROMPT = 2.0             # s: how soon an abandoned call returns (slack for a busy machine)


@pytest.fixture(scope='module')
def worker():
    w = PlanningWorker('test-planner')
    yield w
    w.close()


def test_a_plan_comes_back_as_the_core_made_it(worker):
    parts = {'square': SQUARE, 'rect': RECT}
    plan = worker.call(plan_recognition, parts, timeout=60.0, tolerance=1e-4)
    here = plan_recognition(parts, tolerance=1e-4)
    assert plan.tree.to_plain() == here.tree.to_plain() and plan.names == ['square', 'rect']
    assert worker.pid != os.getpid()


def test_a_refusal_is_raised_here_with_its_class_and_reason(worker):
    with pytest.raises(InputError, match='lie on one line'):
        worker.call(plan_recognition, {'a': [(0, 0), (1, 1), (2, 2)]}, timeout=60.0)
    gons = {f'g{k}': [(0.02 * math.cos(t), 0.02 * math.sin(t))
                      for t in [2 * math.pi * (i + 0.37 * (k % 3)) / 61 for i in range(61)]]
            for k in range(10)}
    # A budget of 1 ns has run out before the child even receives the call (a pipe round
    # trip takes microseconds), so the planner's first check refuses: no race with its speed.
    with pytest.raises(BudgetExceeded, match='budget of 1e-09 s'):
        worker.call(plan_recognition, gons, timeout=60.0, tolerance=1e-4,
                    budget=PlanningBudget(1e-9))


def test_another_error_is_reported_with_its_traceback(worker):
    with pytest.raises(WorkerError, match='ZeroDivisionError'):
        worker.call(divmod, 1, 0, timeout=60.0)
    assert worker.call(math.sqrt, 9.0, timeout=60.0) == 3.0


def test_an_overrun_kills_the_child_and_the_next_call_gets_a_fresh_one(worker):
    worker.call(math.sqrt, 1.0, timeout=60.0)             # the child is up
    before = worker.pid
    start = time.monotonic()
    with pytest.raises(PlanningTimeout, match='no plan within 0.3 s'):
        worker.call(time.sleep, 30.0, timeout=0.3)
    assert time.monotonic() - start < 0.3 + PROMPT
    assert worker.pid != before
    assert worker.call(math.sqrt, 4.0, timeout=60.0) == 2.0


def test_a_caller_that_stops_waiting_gets_an_answer_at_once(worker):
    asked = time.monotonic() + 0.2
    with pytest.raises(InputError, match='shutting down'):
        worker.call(time.sleep, 30.0, timeout=60.0,
                    keep_waiting=lambda: time.monotonic() < asked)
    assert time.monotonic() - asked < PROMPT
    assert worker.call(math.sqrt, 16.0, timeout=60.0) == 4.0


def test_a_child_that_dies_is_reported_and_replaced(worker):
    worker.call(math.sqrt, 1.0, timeout=60.0)
    os.kill(worker.pid, signal.SIGKILL)
    time.sleep(0.2)
    assert worker.call(math.sqrt, 25.0, timeout=60.0) == 5.0     # a fresh child
    with pytest.raises(WorkerError, match='died while planning'):
        worker.call(os.kill, worker.pid, signal.SIGKILL, timeout=60.0)
    assert worker.call(math.sqrt, 36.0, timeout=60.0) == 6.0


def test_a_closed_worker_refuses_calls():
    w = PlanningWorker('closed-planner')
    child = w.pid
    w.close()
    assert w.pid is None
    with pytest.raises(InputError, match='closed'):
        w.call(math.sqrt, 1.0, timeout=10.0)
    with pytest.raises(ProcessLookupError):
        os.kill(child, 0)
