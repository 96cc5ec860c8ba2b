"""One supervised child process: start, capture its log, stop cleanly."""

from __future__ import annotations

import collections
import os
import pathlib
import signal
import subprocess
import threading

LOG_TAIL_LINES = 40


class ManagedProcess:
    """A child process in its own process group, with its output kept and logged to a file."""

    def __init__(self, name: str, argv: list[str], env: dict[str, str],
                 log_dir: pathlib.Path, cwd: str | None = None) -> None:
        self.name = name
        self.argv = argv
        self.log_path = log_dir / f'{name}.log'
        self.tail: collections.deque[str] = collections.deque(maxlen=LOG_TAIL_LINES)
        self.expected_exit = False
        log_dir.mkdir(parents=True, exist_ok=True)
        self._log = open(self.log_path, 'w', buffering=1)
        self.proc = subprocess.Popen(
            argv, env=env, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True, bufsize=1, start_new_session=True)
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
