"""Start the cell's nodes as processes on one domain, wait for them, notice any that dies.

A node that dies is an error of the cell (``ChildDied``) unless its ``RestartPolicy`` allows a
restart, as ``respawn`` does in ROS 2 launch: a process that exits while the cell is not
shutting down is started again with the same command line, after a delay, at most ``limit``
times over the cell's life (-1: no limit).  Unlike launch's fixed ``respawn_delay`` the delay
backs off: ``delay`` before the first restart, times ``backoff`` before each further one, capped
at ``max_delay``, so a node that dies at once on every start does not spin.  Every restart is
recorded (``Cell.restarts``) for the orchestrator's report; the dead process's log is kept as
``<name>.died<k>.log``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import os
import pathlib
import sys
import threading
import time

from orienter_nodes.nodes.dds_profile import use_project_profile
from orienter_nodes.orchestrator.process import ManagedProcess


@dataclass(frozen=True)
class RestartPolicy:
    """How often and how soon a node that died is started again (``respawn`` of launch)."""

    limit: int = 0              # restarts allowed; 0 = none (a death is an error), -1 = any
    delay: float = 0.5          # s before the first restart
    backoff: float = 2.0        # factor of the delay before each further restart
    max_delay: float = 10.0     # s, longest delay

    def __post_init__(self):
        if not (isinstance(self.limit, int) and self.limit >= -1):
            raise ValueError(f'restart limit must be a whole number >= -1; got {self.limit!r}')
        if not (0.0 <= self.delay <= self.max_delay and self.backoff >= 1.0):
            raise ValueError('restart delays need 0 <= delay <= max_delay and backoff >= 1; got '
                             f'{self.delay!r}, {self.max_delay!r}, {self.backoff!r}')

    def allows(self, attempt: int) -> bool:
        """May the node be restarted an ``attempt``-th time (1-based)?"""
        return self.limit < 0 or attempt <= self.limit

    def delay_before(self, attempt: int) -> float:
        """Seconds to wait before the ``attempt``-th restart."""
        return min(self.max_delay, self.delay * self.backoff ** (attempt - 1))


@dataclass(frozen=True)
class Restart:
    """One restart: which node, how its process ended, which attempt, after how long."""

    name: str
    exit_code: int | None
    attempt: int
    delay: float
    pid: int = 0                # the new process

    def describe(self, policy: RestartPolicy) -> str:
        limit = 'no limit' if policy.limit < 0 else f'{self.attempt}/{policy.limit}'
        return (f'{self.name} exited with code {self.exit_code}; restarted after '
                f'{self.delay:.1f} s as pid {self.pid} ({limit})')


@dataclass(frozen=True)
class NodeSpec:
    """How to start one process of the cell (from the ``nodes:`` list of cell.yaml)."""

    name: str
    module: str                      # module with a main(), e.g. orienter_nodes.nodes.planner_node
    params_file: str | None = None   # ROS parameter YAML (node_name: ros__parameters: ...)
    args: tuple[str, ...] = ()       # extra command-line arguments before --ros-args
    ros_args: tuple[str, ...] = ()   # extra ROS arguments (-p name:=value, -r ...)
    ready_services: tuple[str, ...] = ()
    ready_topics: tuple[str, ...] = ()
    ready_actions: tuple[str, ...] = ()
    restart: RestartPolicy = RestartPolicy()

    def argv(self, root: pathlib.Path) -> list[str]:
        argv = [sys.executable, '-m', self.module, *self.args, '--ros-args']
        if self.params_file:
            argv += ['--params-file', str(root / self.params_file)]
        return argv + list(self.ros_args)


class ChildDied(RuntimeError):
    """A node process exited while the cell needed it."""

    def __init__(self, name: str, code: int | None, last_lines: list[str]) -> None:
        self.name = name
        self.code = code
        self.last_lines = last_lines
        tail = '\n'.join(f'    | {line}' for line in last_lines) or '    | (no output)'
        super().__init__(f"node process '{name}' died with exit code {code}; last log lines:\n"
                         f'{tail}')


LOG_FORMAT = '[{severity}] [{date_time_with_ms}] [{name}]: {message}'
"""rcutils' console format of the nodes' log lines: local date and time to the millisecond
instead of epoch seconds (a user's own ``RCUTILS_CONSOLE_OUTPUT_FORMAT`` wins)."""


@dataclass
class Cell:
    """The running cell: its processes, their shared environment, and a watchdog."""

    root: pathlib.Path
    domain_id: int
    log_dir: pathlib.Path
    discovery_range: str = 'LOCALHOST'   # ROS_AUTOMATIC_DISCOVERY_RANGE: LOCALHOST or SUBNET
    processes: dict[str, ManagedProcess] = field(default_factory=dict)
    died: list[ChildDied] = field(default_factory=list)
    specs: dict[str, NodeSpec] = field(default_factory=dict)
    restarts: list[Restart] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._lock = threading.Lock()
        self._due: dict[str, tuple[float, int, int | None]] = {}   # restarts waiting their delay
        self._stop_watch = threading.Event()
        self._watchdog = threading.Thread(target=self._watch, name='watchdog', daemon=True)
        self._watchdog.start()

    @property
    def env(self) -> dict[str, str]:
        env = dict(os.environ)
        env.update(ROS_DOMAIN_ID=str(self.domain_id),
                   ROS_AUTOMATIC_DISCOVERY_RANGE=self.discovery_range,
                   PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0')
        env.setdefault('RCUTILS_CONSOLE_OUTPUT_FORMAT', LOG_FORMAT)
        env.pop('ROS_LOCALHOST_ONLY', None)
        use_project_profile(env)
        return env

    def start(self, spec: NodeSpec) -> ManagedProcess:
        if spec.name in self.processes:
            raise ValueError(f"a process named '{spec.name}' is already running")
        with self._lock:
            self.specs[spec.name] = spec
        return self.start_process(spec.name, spec.argv(self.root))

    def start_process(self, name: str, argv: list[str]) -> ManagedProcess:
        """Start and supervise any child of the cell (a node, the recorder); a child without a
        ``NodeSpec`` (``start``) has no restart policy."""
        if name in self.processes:
            raise ValueError(f"a process named '{name}' is already running")
        proc = ManagedProcess(name, argv, self.env, self.log_dir, cwd=str(self.root))
        with self._lock:
            self.processes[name] = proc
        return proc

    def start_recorder(self, bag_dir: pathlib.Path) -> ManagedProcess:
        """Record every topic of the cell's domain to a rosbag2 bag (MCAP) in ``bag_dir``, in a
        process of its own (``orienter bag record -a``).  Started before the nodes, it is
        stopped after them, so the bag holds the whole run."""
        return self.start_process('recorder', [sys.executable, '-m', 'orienter_nodes.cli.main',
                                               'bag', 'record', '-a', '-o', str(bag_dir)])

    def _watch(self) -> None:
        while not self._stop_watch.wait(0.2):
            with self._lock:
                self._notice_exits()
                self._run_due_restarts()

    def _notice_exits(self) -> None:
        """A child that exited unexpectedly: schedule its restart, or record it as died."""
        for name, proc in self.processes.items():
            code = proc.returncode()
            if code is None or proc.expected_exit or name in self._due or \
                    any(d.name == name for d in self.died):
                continue
            spec = self.specs.get(name)
            attempt = 1 + sum(r.name == name for r in self.restarts)
            if spec is not None and spec.restart.allows(attempt):
                self._due[name] = (time.monotonic() + spec.restart.delay_before(attempt),
                                   attempt, code)
            else:
                self.died.append(ChildDied(name, code, proc.last_lines()))

    def _run_due_restarts(self) -> None:
        now = time.monotonic()
        for name, (due, attempt, code) in list(self._due.items()):
            if now < due or self._stop_watch.is_set():
                continue
            del self._due[name]
            old, spec = self.processes[name], self.specs[name]
            old.last_lines()                                  # its log is complete
            kept = self.log_dir / f'{name}.died{attempt}.log'
            if old.log_path.exists():
                os.replace(old.log_path, kept)
            proc = ManagedProcess(name, spec.argv(self.root), self.env, self.log_dir,
                                  cwd=str(self.root))
            self.processes[name] = proc
            self.restarts.append(Restart(name, code, attempt,
                                         spec.restart.delay_before(attempt), proc.pid))

    def restart_report(self) -> list[str]:
        """One line per restart so far, in order."""
        with self._lock:
            return [r.describe(self.specs[r.name].restart) for r in self.restarts]

    def check(self) -> None:
        """Raise ``ChildDied`` for the first child that died unexpectedly."""
        if self.died:
            raise self.died[0]

    def stop(self, name: str) -> int | None:
        with self._lock:
            proc = self.processes.pop(name)
        return proc.stop()

    def shutdown(self) -> dict[str, int | None]:
        """Stop every child (SIGINT first); return their exit codes."""
        self._stop_watch.set()
        with self._lock:
            self._due.clear()
            procs = list(self.processes.items())
            self.processes.clear()
            for _, proc in procs:
                proc.expected_exit = True
        return {name: proc.stop() for name, proc in reversed(procs)}

    def __enter__(self) -> 'Cell':
        return self

    def __exit__(self, *exc) -> None:
        self.shutdown()


def wait_until_ready(node, cell: Cell, specs, timeout: float, progress=print) -> None:
    """Wait until every spec's services, actions and topics are visible, or a child dies.

    ``node`` is the orchestrator's own rclpy node (discovery happens while it spins).
    """
    import rclpy
    pending = {(spec.name, kind, name) for spec in specs
               for kind, names in (('service', spec.ready_services),
                                   ('action', spec.ready_actions),
                                   ('topic', spec.ready_topics)) for name in names}
    deadline = time.monotonic() + timeout
    while pending:
        cell.check()
        services = {n for n, _ in node.get_service_names_and_types()}
        topics = {n for n, _ in node.get_topic_names_and_types()}
        for item in list(pending):
            _, kind, name = item
            if kind == 'service' and name in services:
                pending.discard(item)
            elif kind == 'action' and f'{name}/_action/send_goal' in services:
                pending.discard(item)
            elif kind == 'topic' and name in topics and node.count_publishers(name) > 0:
                pending.discard(item)
        if not pending:
            break
        if time.monotonic() > deadline:
            missing = ', '.join(f'{k} {n} (from {s})' for s, k, n in sorted(pending))
            raise TimeoutError(f'the cell did not come up within {timeout:g} s; missing: {missing}')
        rclpy.spin_once(node, timeout_sec=0.1)
    progress(f'all {len(specs)} node process(es) ready')
