"""A planning call in a child process: the caller's threads keep running, and an overrun is killed.

The planners are numpy code on small arrays, which holds Python's global interpreter lock nearly
all the time; a plan of seconds in one thread of a node therefore delays every other callback of
that node (``bench/results/recognition.md`` measures it).  ``PlanningWorker`` runs each call in
one long-lived child process instead: the calling thread only waits on a pipe, without the lock.

A call that has not answered within its ``timeout`` is not waited for: the child is killed (its
memory goes with it) and a fresh one is started for the next call, and the caller gets a
``PlanningTimeout`` naming the limit.  The child ignores SIGINT (a Ctrl-C of the node's process
group is the parent's to handle) and exits when the parent closes the pipe.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
import time
import traceback
from typing import Any, Callable

from orienter_nodes.errors import InputError

POLL_INTERVAL = 0.05
"""s between two looks at ``keep_waiting`` while a call runs."""
JOIN_TIMEOUT = 2.0
"""s a child gets to exit when asked before it is killed."""


class PlanningTimeout(InputError):
    """The call did not answer within its time limit; the child running it was killed."""


class WorkerError(RuntimeError):
    """The call raised something other than ``InputError`` in the child, or the child died."""


def _serve(connection) -> None:
    """The child's loop: (function, args, kwargs) in, ('ok', value) / ('refused', InputError) /
    ('error', text) out, until the pipe closes or None arrives."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            job = connection.recv()
        except (EOFError, OSError):
            return
        if job is None:
            return
        function, args, kwargs = job
        try:
            answer = ('ok', function(*args, **kwargs))
        except InputError as exc:
            answer = ('refused', exc)
        except Exception as exc:  # noqa: B902 - reported to the caller, the child serves on
            answer = ('error', f'{type(exc).__name__}: {exc}\n{traceback.format_exc()}')
        try:
            connection.send(answer)
        except (BrokenPipeError, EOFError, OSError):
            return
        except Exception as exc:  # noqa: B902 - an answer that does not pickle
            connection.send(('error', f'the answer could not be sent back: {exc}'))


class PlanningWorker:
    """One child process that runs planning calls one at a time (``call``).

    ``name`` names the child (in ``ps`` and in reasons).  The child is started at once, so that
    its imports are done before the first call; ``close`` stops it.
    """

    def __init__(self, name: str = 'planning-worker', start_method: str = 'spawn') -> None:
        self.name = name
        self._context = multiprocessing.get_context(start_method)
        self._lock = threading.Lock()
        self._process = None
        self._connection = None
        self._closed = False
        self._start()

    def _start(self) -> None:
        parent, child = self._context.Pipe()
        process = self._context.Process(target=_serve, args=(child,), name=self.name,
                                        daemon=True)
        process.start()
        child.close()
        self._process, self._connection = process, parent

    def _stop(self, ask: bool) -> None:
        """Stop the child: ask it to exit (``ask``), else (or if it does not) kill it."""
        process, connection = self._process, self._connection
        self._process = self._connection = None
        if process is None:
            return
        if ask:
            try:
                connection.send(None)
            except (BrokenPipeError, EOFError, OSError):
                pass
            process.join(JOIN_TIMEOUT)
        if process.is_alive():
            process.kill()
            process.join(JOIN_TIMEOUT)
        connection.close()

    @property
    def pid(self) -> int | None:
        """Process id of the current child (None when there is none)."""
        return None if self._process is None else self._process.pid

    def call(self, function: Callable[..., Any], *args, timeout: float,
             keep_waiting: Callable[[], bool] | None = None, **kwargs) -> Any:
        """``function(*args, **kwargs)`` in the child; its value, or its ``InputError`` raised
        here.

        ``function`` and the arguments must pickle (a module-level function of the core and
        plain data).  Raises ``PlanningTimeout`` when there is no answer within ``timeout`` s,
        ``InputError`` when ``keep_waiting()`` turns false or ``close`` is called first (the
        caller is shutting down),
        ``WorkerError`` for any other failure in the child; in all three cases the child is
        replaced.
        """
        with self._lock:
            if self._closed:
                raise InputError(f'the {self.name} process is closed')
            if self._process is None or not self._process.is_alive():
                self._stop(ask=False)
                self._start()
            self._connection.send((function, args, kwargs))
            deadline = time.monotonic() + timeout
            while not self._connection.poll(min(POLL_INTERVAL, max(0.0, deadline
                                                                   - time.monotonic()))):
                if self._closed or (keep_waiting is not None and not keep_waiting()):
                    self._replace()
                    raise InputError('the planner is shutting down; the plan was abandoned')
                if not self._process.is_alive():
                    self._replace()
                    raise WorkerError(f'the {self.name} process died while planning')
                if time.monotonic() >= deadline:
                    self._replace()
                    raise PlanningTimeout(f'no plan within {timeout:g} s; the planning was '
                                          'stopped')
            try:
                status, value = self._connection.recv()
            except (EOFError, OSError):
                self._replace()
                raise WorkerError(f'the {self.name} process died while planning') from None
        if status == 'ok':
            return value
        if status == 'refused':
            raise value
        raise WorkerError(value)

    def _replace(self) -> None:
        """Kill the child (it is busy with an abandoned call) and start a fresh one."""
        self._stop(ask=False)
        if not self._closed:
            self._start()

    def close(self) -> None:
        """Stop the child; a running call is abandoned and later calls are refused."""
        self._closed = True
        with self._lock:
            self._stop(ask=True)
