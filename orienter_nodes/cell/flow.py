"""One part's way through the cell, as an explicit state machine with stage times.

Rao 1993, Fig. 3.2: a part on the belt is sensed (or, with a known catalogue, recognized by the
instrumented gripper: Ch. 2), a plan is made for it, the feeder's grippers execute the plan
station by station, and the result is verified.  Every part ends in exactly one terminal state,
``delivered`` or ``rejected`` with a reason; a terminal part accepts no further transition, so
it cannot be counted twice.

    arrived --> sense --------> plan --> execute --> verify --> delivered
           \\-> recognize --/
    any state that is not terminal --> rejected (reason)
"""

from __future__ import annotations

from dataclasses import dataclass, field
import enum
import time
from typing import Callable


class Stage(str, enum.Enum):
    """The states of a part in the cell."""

    ARRIVED = 'arrived'
    SENSE = 'sense'
    RECOGNIZE = 'recognize'
    PLAN = 'plan'
    EXECUTE = 'execute'
    VERIFY = 'verify'
    DELIVERED = 'delivered'
    REJECTED = 'rejected'


class Reason(str, enum.Enum):
    """Why a part was rejected."""

    SENSING_FAILED = 'sensing_failed'          # the sensor read no usable hull
    UNRECOGNIZED = 'unrecognized'              # recognition named no catalogue part
    INDISTINGUISHABLE = 'indistinguishable'    # several catalogue parts fit the readings
    UNPLANNABLE = 'unplannable'                # the planner refused the outline
    VERIFICATION_MISMATCH = 'verification_mismatch'
    TIMEOUT = 'timeout'
    STATION_FAILURE = 'station_failure'
    BELT_FAILURE = 'belt_failure'              # the belt could not carry the part
    CANCELED = 'canceled'


TERMINAL = frozenset({Stage.DELIVERED, Stage.REJECTED})
TIMED_STAGES = (Stage.SENSE, Stage.RECOGNIZE, Stage.PLAN, Stage.EXECUTE, Stage.VERIFY)
"""The stages whose durations a report carries, in order."""

TRANSITIONS: dict[Stage, frozenset[Stage]] = {
    Stage.ARRIVED: frozenset({Stage.SENSE, Stage.RECOGNIZE}),
    Stage.SENSE: frozenset({Stage.PLAN}),
    Stage.RECOGNIZE: frozenset({Stage.PLAN}),
    Stage.PLAN: frozenset({Stage.EXECUTE}),
    Stage.EXECUTE: frozenset({Stage.VERIFY}),
    Stage.VERIFY: frozenset({Stage.DELIVERED}),
    Stage.DELIVERED: frozenset(),
    Stage.REJECTED: frozenset(),
}
"""Allowed forward transitions; every non-terminal state may also go to ``rejected``."""


class TransitionError(RuntimeError):
    """A transition the state machine does not allow (a bug of the driver, not of the input)."""


@dataclass
class PartFlow:
    """The state of one part: where it is, how long each stage took, how it ended."""

    part_id: int
    clock: Callable[[], float] = time.monotonic
    stage: Stage = Stage.ARRIVED
    reason: Reason | None = None
    message: str = ''
    started: float = field(default=0.0)
    stage_started: float = field(default=0.0)
    stage_times: dict[Stage, float] = field(default_factory=dict)
    history: list[Stage] = field(default_factory=lambda: [Stage.ARRIVED])

    def __post_init__(self):
        self.started = self.stage_started = self.clock()

    @property
    def finished(self) -> bool:
        """True once delivered or rejected."""
        return self.stage in TERMINAL

    @property
    def elapsed(self) -> float:
        """Seconds since the part arrived."""
        return self.clock() - self.started

    def enter(self, stage: Stage) -> None:
        """Move forward to ``stage``; TransitionError when the machine does not allow it."""
        if stage == Stage.REJECTED:
            raise TransitionError('use reject() to reject a part: it needs a reason')
        if stage not in TRANSITIONS[self.stage]:
            raise TransitionError(f'part {self.part_id}: no transition {self.stage.value} -> '
                                  f'{stage.value}')
        self._close_stage()
        self.stage = stage
        self.history.append(stage)

    def deliver(self, message: str = '') -> None:
        """The part is verified: terminal state ``delivered``."""
        self.enter(Stage.DELIVERED)
        self.message = message

    def reject(self, reason: Reason, message: str) -> None:
        """Terminal state ``rejected`` with its reason; TransitionError if already terminal."""
        if self.finished:
            raise TransitionError(f'part {self.part_id} is already {self.stage.value}')
        reason = Reason(reason)
        self._close_stage()
        self.stage, self.reason, self.message = Stage.REJECTED, reason, message
        self.history.append(Stage.REJECTED)

    def _close_stage(self) -> None:
        now = self.clock()
        if self.stage in TIMED_STAGES:
            self.stage_times[self.stage] = self.stage_times.get(self.stage, 0.0) + (
                now - self.stage_started)
        self.stage_started = now
