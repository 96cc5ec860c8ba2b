"""``/diagnostics`` of every node: its status, publish rates against their targets, requests
served and refused, and its last error, as ``diagnostic_msgs/DiagnosticArray`` once a second.

One ``Health`` per node (``health_of(node)``) keeps the counts, at a line or two per node module:
``common.guarded`` counts every guarded callback (served when it answers ``success: true``,
refused when it answers ``success: false``, its reason the last error, an internal error when it
raises), ``common.settle_goal`` every action goal, and ``health_of(node).watch(target_hz,
*publishers)`` what those publishers send; ``executable.spin_node`` starts the publisher.

Levels, as ``diagnostic_updater`` uses them: ERROR for ``ERROR_HOLD_S`` after an internal
error, WARN while a watched rate is below ``RATE_WARN_FRACTION`` of its target over the last
``RATE_WINDOW_S``, OK otherwise.  A refused request is the client's mistake, not the node's: it
is counted and kept as the last error, but leaves the level alone.
"""
from __future__ import annotations

import collections
import threading
import time
from typing import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup

from orienter_nodes.nodes import qos

PERIOD_S = 1.0              # how often /diagnostics is published (diagnostic_updater's default)
RATE_WINDOW_S = 5.0         # rates are measured over the last 5 s
RATE_WARN_FRACTION = 0.9    # a rate below 90 % of its target is a warning
ERROR_HOLD_S = 60.0         # an internal error keeps the level at ERROR this long
MAX_ERROR_TEXT = 300        # characters of the last error that are published

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class RateMeter:
    """Publish times of one topic over the last ``RATE_WINDOW_S``, and its target rate."""

    def __init__(self, topic: str, target_hz: float | None, clock=time.monotonic) -> None:
        self.topic, self.target_hz, self.clock = topic, target_hz, clock
        self.started = clock()
        self.times: collections.deque[float] = collections.deque()

    def tick(self) -> None:
        self.times.append(self.clock())

    def rate(self) -> float:
        """Messages per second over the last window (or since the start, if shorter)."""
        now = self.clock()
        while self.times and self.times[0] < now - RATE_WINDOW_S:
            self.times.popleft()
        span = min(RATE_WINDOW_S, now - self.started)
        return len(self.times) / span if span > 0 else 0.0

    def too_slow(self) -> bool:
        """Below its target for a whole window (a young node is given one window to start)."""
        return (self.target_hz is not None and self.clock() - self.started >= RATE_WINDOW_S
                and self.rate() < RATE_WARN_FRACTION * self.target_hz)


class CountedPublisher:
    """A publisher that ticks its ``RateMeter`` on every ``publish``; otherwise the same."""

    def __init__(self, publisher, meter: RateMeter) -> None:
        self._publisher, self._meter = publisher, meter

    def publish(self, msg) -> None:
        self._publisher.publish(msg)
        self._meter.tick()

    def __getattr__(self, name):
        return getattr(self._publisher, name)


class Health:
    """The counts one node reports on ``/diagnostics``; safe to update from any thread."""

    def __init__(self, name: str, clock: Callable[[], float] = time.monotonic) -> None:
        self.name, self.clock = name, clock
        self.started = clock()
        self._lock = threading.Lock()
        self.requests: dict[str, list[int]] = {}     # interface -> [served, refused]
        self.meters: list[RateMeter] = []
        self.internal_errors = 0
        self.last_error = ''
        self.last_error_at: float | None = None
        self.last_internal_error_at: float | None = None
        self.interface_names: dict = {}               # guarded callback -> interface name

    def watch(self, target_hz: float | None, *publishers):
        """Count what ``publishers`` send (``target_hz`` None: report the rate only); returns
        them wrapped, in the same order (one publisher: just it)."""
        wrapped = []
        for publisher in publishers:
            meter = RateMeter(publisher.topic_name, target_hz, self.clock)
            self.meters.append(meter)
            wrapped.append(CountedPublisher(publisher, meter))
        return wrapped[0] if len(wrapped) == 1 else tuple(wrapped)

    def record(self, interface: str, ok: bool, message: str = '', internal=False) -> None:
        """One request of ``interface`` answered: served (``ok``) or refused with ``message``;
        ``internal``: it raised (the level turns ERROR)."""
        with self._lock:
            self.requests.setdefault(interface, [0, 0])[0 if ok else 1] += 1
            if not ok:
                self.last_error, self.last_error_at = f'{interface}: {message}', self.clock()
            if internal:
                self.internal_errors += 1
                self.last_internal_error_at = self.last_error_at

    def level_and_message(self) -> tuple[bytes, str]:
        now = self.clock()
        if self.last_internal_error_at is not None and \
                now - self.last_internal_error_at < ERROR_HOLD_S:
            return ERROR, f'internal error {now - self.last_internal_error_at:.0f} s ago: ' \
                + self.last_error[:MAX_ERROR_TEXT]
        slow = [m for m in self.meters if m.too_slow()]
        if slow:
            return WARN, '; '.join(f'{m.topic} at {m.rate():.1f} Hz, target {m.target_hz:g} Hz'
                                   for m in slow)
        return OK, 'ok'

    def status(self, hardware_id: str = '') -> DiagnosticStatus:
        """This node's ``DiagnosticStatus`` now."""
        level, message = self.level_and_message()
        now = self.clock()
        with self._lock:
            values = [('uptime (s)', f'{now - self.started:.1f}'),
                      ('requests served', str(sum(c[0] for c in self.requests.values()))),
                      ('requests refused', str(sum(c[1] for c in self.requests.values()))),
                      ('internal errors', str(self.internal_errors))]
            for interface, (served, refused) in sorted(self.requests.items()):
                values += [(f'{interface} served', str(served)),
                           (f'{interface} refused', str(refused))]
            values += [('last error', self.last_error[:MAX_ERROR_TEXT]),
                       ('last error age (s)', '' if self.last_error_at is None
                        else f'{now - self.last_error_at:.1f}')]
        for m in self.meters:
            values.append((f'{m.topic} rate (Hz)', f'{m.rate():.2f}'))
            if m.target_hz is not None:
                values.append((f'{m.topic} target (Hz)', f'{m.target_hz:g}'))
        return DiagnosticStatus(level=level, name=self.name, message=message,
                                hardware_id=hardware_id,
                                values=[KeyValue(key=k, value=v) for k, v in values])


def health_of(node) -> Health:
    """The node's ``Health``, created on first use."""
    if '_orienter_health' not in node.__dict__:
        node.__dict__.setdefault('_orienter_health', Health(node.get_fully_qualified_name()))
    return node.__dict__['_orienter_health']


def record_goal(node, action: str, ok: bool, message: str) -> None:
    """Count one finished goal of ``action`` (a name relative to the node, as the server was
    created with): served when it succeeded, refused with ``message`` otherwise."""
    health_of(node).record(node.resolve_topic_name(action), ok, message)


def interface_name(node, callback) -> str:
    """The name a guarded callback is counted under: the service it serves (``/plan_orientation``)
    or, for a callback of no service, its own name without ``_on_``."""
    health = health_of(node)
    name = health.interface_names.get(callback)
    if name is None:
        served = [node.resolve_service_name(s.srv_name) for s in getattr(node, 'services', [])
                  if getattr(s.callback, '__func__', None) is callback]
        name = served[0] if served else callback.__name__.lstrip('_').removeprefix('on_')
        health.interface_names[callback] = name
    return name


class DiagnosticsPublisher:
    """Publishes the statuses of ``healths`` (by default the node's own) on ``/diagnostics``
    every ``PERIOD_S``, from a callback group of its own."""

    def __init__(self, node, healths=None, hardware_id: str = 'orienter cell') -> None:
        self.node, self.hardware_id = node, hardware_id
        self.healths = list(healths) if healths is not None else [health_of(node)]
        self.publisher = node.create_publisher(DiagnosticArray, '/diagnostics', qos.DIAGNOSTICS)
        self.timer = node.create_timer(PERIOD_S, self.publish,
                                       callback_group=MutuallyExclusiveCallbackGroup())

    def publish(self) -> None:
        msg = DiagnosticArray(status=[h.status(self.hardware_id) for h in self.healths])
        msg.header.stamp = self.node.get_clock().now().to_msg()
        self.publisher.publish(msg)


def publish_diagnostics(node, healths=None) -> DiagnosticsPublisher:
    """Start publishing ``/diagnostics`` for ``node`` (or for ``healths``, e.g. every module
    node one process hosts) once; a second call returns the running publisher."""
    if '_orienter_diagnostics' not in node.__dict__:
        node.__dict__.setdefault('_orienter_diagnostics', DiagnosticsPublisher(node, healths))
    return node.__dict__['_orienter_diagnostics']
