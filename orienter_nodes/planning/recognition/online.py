"""On-line strategy (Rao 1993, Sec. 2.2.4, 'Grasp Strategy'): walk the plan with measured widths.

Each reading narrows the candidate set to the child whose width range holds it; the walk ends at
a leaf, which gives the part's identity (or its indistinguishable group) and orientation.  Each
step costs one range look-up (O(log n) with bisection; the branch lists are short).

``AnalyticGripper`` is the reference executor in our frame: the gripper at angle beta rotates by
delta, squeezes (psi -> beta + Gamma(psi - beta), docs/conventions.md) and reads
d(psi - beta).  Running a tree with it from any orientation must end in the leaf that holds the
true part at its true relative orientation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Iterable, Sequence

from orienter_nodes.errors import InputError
from orienter_nodes.planning.recognition.sensor import FULL_TURN
from orienter_nodes.planning.recognition.tree import Candidate, RecognitionTree


class UnexpectedWidth(InputError):
    """A reading falls in no branch: the part is not in the set or the sensor is off."""


@dataclass(frozen=True)
class Identification:
    """Outcome of one on-line run."""

    candidates: tuple[Candidate, ...]
    widths: tuple[float, ...]
    rotations: tuple[float, ...]
    leaf: int

    @property
    def parts(self) -> tuple[str, ...]:
        """Distinct candidate part names."""
        return tuple(dict.fromkeys(c.part for c in self.candidates))

    @property
    def identified(self) -> bool:
        """True when exactly one part remains."""
        return len(self.parts) == 1

    @property
    def part(self) -> str | None:
        """The part's name when identified, else None."""
        return self.parts[0] if self.identified else None

    @property
    def orientation(self) -> float | None:
        """Relative orientation (gripper frame of the last grasp) when unique, else None."""
        return self.candidates[0].orientation if len(self.candidates) == 1 else None

    @property
    def grasps(self) -> int:
        """Number of grasps used."""
        return len(self.widths)


@dataclass
class OnlineRecognizer:
    """Feed widths one at a time: ``next_rotation`` -> grasp -> ``observe(width)``."""

    tree: RecognitionTree
    node: int = 0
    widths: list[float] = field(default_factory=list)
    rotations: list[float] = field(default_factory=list)

    @property
    def finished(self) -> bool:
        """True at a leaf."""
        return self.tree.nodes[self.node].is_leaf

    @property
    def next_rotation(self) -> float | None:
        """Gripper rotation to make before the next grasp (None when finished)."""
        return None if self.finished else self.tree.nodes[self.node].rotate_by

    @property
    def candidates(self) -> list[Candidate]:
        """States still consistent with the readings."""
        return self.tree.nodes[self.node].candidates

    def observe(self, width: float) -> list[Candidate]:
        """Narrow the candidate set with one reading; return the new candidates."""
        if self.finished:
            raise InputError('the plan is finished; no further grasp is expected')
        current = self.tree.nodes[self.node]
        child = current.branch_for(float(width))
        if child is None:
            spans = ', '.join(f'[{lo:.6g}, {hi:.6g})'
                              for lo, hi in zip(current.branch_lo, current.branch_hi))
            raise UnexpectedWidth(f'jaw width {width:.6g} fits none of the expected ranges '
                                  f'{spans}: the part is not in the set, or the sensor error '
                                  'exceeds half the tolerance')
        self.rotations.append(current.rotate_by)
        self.widths.append(float(width))
        self.node = child
        return self.candidates

    def result(self) -> Identification:
        """The identification at the current (leaf) node."""
        if not self.finished:
            raise InputError('the plan is not finished; more readings are needed')
        return Identification(tuple(self.candidates), tuple(self.widths), tuple(self.rotations),
                              self.node)


def confirm_reading(width: float, samples: Sequence[float], tolerance: float, required: bool,
                    stream: str = 'the width stream') -> bool:
    """True when a sample of the width stream lies within ``tolerance`` (m) of the grasp's
    reading ``width``: the stream confirms the reading.

    No sample at all means the sensor is not publishing: an ``InputError``.  An unconfirmed
    reading is an ``InputError`` only when ``required``; ``stream`` names the stream in it.
    """
    if not samples:
        raise InputError(f'no {stream} sample arrived during the grasp: is the gripper '
                         'publishing the jaw width?')
    closest = min(samples, key=lambda s: abs(s - width))
    matched = abs(closest - width) <= tolerance
    if not matched and required:
        raise InputError(f'no {stream} sample matches the reading {width:.6g} m (closest '
                         f'{closest:.6g} m)')
    return matched


def identify(tree: RecognitionTree, widths: Iterable[float]) -> Identification:
    """Consume a stream of measured widths until the plan ends."""
    run = OnlineRecognizer(tree)
    for w in widths:
        run.observe(w)
        if run.finished:
            return run.result()
    raise InputError(f'the width stream ended after {len(run.widths)} readings; the plan needs '
                     'more')


def run_plan(tree: RecognitionTree, grasp: Callable[[float], float]) -> Identification:
    """Drive a gripper: ``grasp(rotate_by)`` rotates, squeezes and returns the jaw width."""
    run = OnlineRecognizer(tree)
    while not run.finished:
        run.observe(grasp(run.next_rotation))
    return run.result()


class AnalyticGripper:
    """Reference executor for a part with a known squeeze function, in the world frame."""

    def __init__(self, squeeze, psi: float, beta: float = 0.0, *, diameter=None) -> None:
        """``squeeze`` has ``squeeze(phi)`` = Gamma(phi) and ``squeeze.diameter(phi)`` = d(phi);
        ``diameter``, when given, is read instead of ``squeeze.diameter``."""
        self.transfer = squeeze
        self.diameter = squeeze.diameter if diameter is None else diameter
        self.psi = float(psi) % FULL_TURN
        self.beta = float(beta) % FULL_TURN

    @classmethod
    def from_sensor(cls, sensor, psi: float, beta: float = 0.0) -> 'AnalyticGripper':
        """Executor for a ``SensorFunction`` (steps only); sigma = d at stable orientations."""
        return cls(sensor.transfer, psi, beta, diameter=sensor)

    @property
    def relative(self) -> float:
        """phi = psi - beta in [0, 2 pi)."""
        return (self.psi - self.beta) % FULL_TURN

    def __call__(self, rotate_by: float) -> float:
        """Rotate the gripper by ``rotate_by``, squeeze, return the jaw width."""
        self.beta = (self.beta + rotate_by) % FULL_TURN
        self.psi = (self.beta + float(self.transfer(self.relative))) % FULL_TURN
        return float(self.diameter(self.relative))
