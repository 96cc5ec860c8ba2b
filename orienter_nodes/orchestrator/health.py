"""The cell's health in the orchestrator's report: each node's last ``/diagnostics`` status.

The orchestrator listens to ``/diagnostics`` for the whole run; before it prints the report it
listens for one more period (every node publishes once a second), and at most ``SETTLE_S`` until
every node still reporting has sent a status after the scenarios ended, so the counts include
their last requests.  The module nodes of the swarm
(``/hex_module_<id>``, hundreds of them in a large run) are summed up in one line.
"""

from __future__ import annotations

import re
import time

from orienter_nodes.nodes.qos import DIAGNOSTICS

PERIOD_S = 1.2            # diagnostics come once a second: listen at least this long
SETTLE_S = 2.5            # and at most this long for a fresh status of every node
ALIVE_S = 3.0             # a node whose last status is older than this has stopped
LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}
MODULE = re.compile(r'^/hex_module_\d+$')


def _level(status) -> int:
    return status.level[0] if isinstance(status.level, (bytes, bytearray)) else int(status.level)


def _count(status, key: str) -> int:
    for kv in status.values:
        if kv.key == key:
            try:
                return int(kv.value)
            except ValueError:
                return 0
    return 0


class CellHealth:
    """Keeps the latest ``DiagnosticStatus`` of every node of the cell."""

    def __init__(self, node) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        self.node = node
        self.latest: dict[str, tuple[object, float]] = {}
        self.subscription = node.create_subscription(DiagnosticArray, '/diagnostics',
                                                     self._on_array, DIAGNOSTICS)

    def _on_array(self, msg) -> None:
        now = time.monotonic()
        for status in msg.status:
            self.latest[status.name] = (status, now)

    def settle(self) -> None:
        """Listen one period, and on until every node still reporting has sent a status after
        this call (at most ``SETTLE_S``)."""
        import rclpy
        asked = time.monotonic()
        alive = {n for n, (_, seen) in self.latest.items() if asked - seen < ALIVE_S}
        while True:
            waited = time.monotonic() - asked
            if waited >= SETTLE_S or (waited >= PERIOD_S and
                                      all(self.latest[n][1] > asked for n in alive)):
                return
            rclpy.spin_once(self.node, timeout_sec=0.05)

    def lines(self) -> list[str]:
        """One line per node: level, requests served and refused, internal errors, and the
        status message when it is not OK."""
        out, modules = [], []
        width = max([16] + [len(n) for n in self.latest if not MODULE.match(n)])
        for name, (status, _) in sorted(self.latest.items()):
            if MODULE.match(name):
                modules.append(status)
                continue
            level = _level(status)
            line = (f'{name:<{width}} {LEVELS.get(level, level):<5} '
                    f"{_count(status, 'requests served')} served, "
                    f"{_count(status, 'requests refused')} refused, "
                    f"{_count(status, 'internal errors')} internal error(s)")
            out.append(line + (f': {status.message}' if level else ''))
        if modules:
            bad = [s.name for s in modules if _level(s)]
            out.append(f"{'/hex_module_*':<{width}} {len(modules)} module node(s), "
                       + (f"not OK: {', '.join(bad)}" if bad else 'all OK'))
        return out
