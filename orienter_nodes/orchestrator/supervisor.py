"""Start the cell's nodes as processes on one domain, wait for them, notice any that dies."""

from __future__ import annotations

from dataclasses import dataclass, field
import os
import pathlib
import sys
import threading
import time

from orienter_nodes.orchestrator.process import ManagedProcess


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


@dataclass
class Cell:
    """The running cell: its processes, their shared environment, and a watchdog."""

    root: pathlib.Path
    domain_id: int
    log_dir: pathlib.Path
    processes: dict[str, ManagedProcess] = field(default_factory=dict)
    died: list[ChildDied] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._stop_watch = threading.Event()
        self._watchdog = threading.Thread(target=self._watch, name='watchdog', daemon=True)
        self._watchdog.start()

    @property
    def env(self) -> dict[str, str]:
        env = dict(os.environ)
        env.update(ROS_DOMAIN_ID=str(self.domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                   PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0')
        env.pop('ROS_LOCALHOST_ONLY', None)
        return env

    def start(self, spec: NodeSpec) -> ManagedProcess:
        return self.start_process(spec.name, spec.argv(self.root))

    def start_process(self, name: str, argv: list[str]) -> ManagedProcess:
        """Start and supervise any child of the cell (a node, the recorder)."""
        if name in self.processes:
            raise ValueError(f"a process named '{name}' is already running")
        proc = ManagedProcess(name, argv, self.env, self.log_dir, cwd=str(self.root))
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
            for name, proc in list(self.processes.items()):
                code = proc.returncode()
                if code is not None and not proc.expected_exit and \
                        not any(d.name == name for d in self.died):
                    self.died.append(ChildDied(name, code, proc.last_lines()))

    def check(self) -> None:
        """Raise ``ChildDied`` for the first child that died unexpectedly."""
        if self.died:
            raise self.died[0]

    def stop(self, name: str) -> int | None:
        return self.processes.pop(name).stop()

    def shutdown(self) -> dict[str, int | None]:
        """Stop every child (SIGINT first); return their exit codes."""
        self._stop_watch.set()
        for proc in self.processes.values():
            proc.expected_exit = True
        codes = {name: proc.stop() for name, proc in reversed(list(self.processes.items()))}
        self.processes.clear()
        return codes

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
