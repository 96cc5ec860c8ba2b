"""One supervised child process: start, capture its log, stop cleanly, never outlive us.

Every child runs in its own process group (a Ctrl-C in the terminal reaches the orchestrator
only, which then stops the children in order) and dies with the orchestrator: the Linux
parent-death signal (``prctl(PR_SET_PDEATHSIG)``) sends it SIGTERM when the orchestrator is gone,
even by ``kill -9``, so no node outlives its cell to answer calls for a cell that is gone. SIGTERM,
not SIGKILL: every node stops on it as on Ctrl-C (``executable.spin_node``) once its current callback
returns, and leaves DDS cleanly, so other programs see it go at once instead of after its
participant's lease (20 s) and no shared-memory segments are left behind. The kernel sends the
signal when the *thread* that forked the child exits, so children are forked only by threads that
live as long as the process: the main thread, or one spawner thread for calls from any other
thread.
"""

from __future__ import annotations

import collections
from concurrent.futures import ThreadPoolExecutor
import ctypes
import os
import pathlib
import signal
import subprocess
import threading

LOG_TAIL_LINES = 40
PR_SET_PDEATHSIG = 1           # linux/prctl.h
_LIBC = ctypes.CDLL(None, use_errno=True)   # resolved here: the child only calls into it
_SPAWNER = ThreadPoolExecutor(max_workers=1, thread_name_prefix='spawner')


def _child_setup(parent_pid: int) -> None:
    """Runs in the child between fork and exec: die with the parent, default SIGINT/SIGTERM.

    A cell started in the background of a non-interactive shell inherits SIGINT ignored, and an
    ignored signal stays ignored across exec; the nodes get the default dispositions back so that
    ``stop()`` (SIGINT first) works. Only C calls here: the child of a threaded parent must not
    take locks another thread may have held at fork time.
    """
    _LIBC.prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
    if os.getppid() != parent_pid:          # the parent died before prctl took effect
        os._exit(1)
    for sig in (signal.SIGINT, signal.SIGTERM):
        _LIBC.signal(int(sig), 0)           # SIG_DFL


def spawn(argv: list[str], **popen_kwargs) -> subprocess.Popen:
    """``subprocess.Popen`` for a child that dies with this process (see the module docstring)."""
    parent = os.getpid()

    def start() -> subprocess.Popen:
        return subprocess.Popen(argv, preexec_fn=lambda: _child_setup(parent),
                                start_new_session=True, **popen_kwargs)
    if threading.current_thread() is threading.main_thread():
        return start()
    return _SPAWNER.submit(start).result()


class ManagedProcess:
    """A child process in its own process group, dying with us, its output kept and logged."""

    def __init__(self, name: str, argv: list[str], env: dict[str, str],
                 log_dir: pathlib.Path, cwd: str | None = None) -> None:
        self.name = name
        self.argv = argv
        self.log_path = log_dir / f'{name}.log'
        self.tail: collections.deque[str] = collections.deque(maxlen=LOG_TAIL_LINES)
        self.expected_exit = False
        log_dir.mkdir(parents=True, exist_ok=True)
        self._log = open(self.log_path, 'w', buffering=1)
        self.proc = spawn(argv, env=env, cwd=cwd, stdin=subprocess.DEVNULL,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
        self._reader = threading.Thread(target=self._pump, name=f'log-{name}', daemon=True)
        self._reader.start()

    def _pump(self) -> None:
        for line in self.proc.stdout:
            line = line.rstrip('\n')
            self.tail.append(line)
            self._log.write(line + '\n')
        self._log.close()

    @property
    def pid(self) -> int:
        return self.proc.pid

    def returncode(self) -> int | None:
        """Exit code, or None while it runs."""
        return self.proc.poll()

    def last_lines(self, n: int = 15) -> list[str]:
        self._reader.join(timeout=0.5) if self.proc.poll() is not None else None
        return list(self.tail)[-n:]

    def stop(self, timeout: float = 5.0) -> int | None:
        """SIGINT (rclpy shuts down cleanly), then SIGTERM, then SIGKILL; returns the exit code."""
        self.expected_exit = True
        for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
            if self.proc.poll() is not None:
                break
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        self._reader.join(timeout=2.0)
        return self.proc.poll()

    def kill(self) -> None:
        """Kill without warning (used by tests that check crash reporting)."""
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
