"""The class of every orientation of a part and the grasp quality of its stable ones (Rao 1993,
Secs. 1.4.2-1.4.3).

A squeeze lowers the diameter function d, so the class of an orientation phi is read off the
signs of d' just before and just after it (Sec. 1.4.2, the sign table, ``SIGN_TABLE``).  The
signs are constant on the monotone runs of d (falling, rising, flat; ``MonotoneRun``), so the
classes are: at each run's start the pair (previous run's sign, this run's sign), inside a run
the pair (sign, sign).  A polygon has no flat runs (no ramps), so only stable, unstable
equilibrium and unstable orientations occur on it (Fig. 1.5); a part with arcs can also have
neutral, semistable and semiunstable ones.

The grasp quality of a stable orientation (Sec. 1.4.3, the metric of [WVW85]) is how far the
part can be turned before it switches orientation: the distance to the nearest other
equilibrium.  A stable orientation starts a rising run and ends a falling one, and the run ends
on either side are equilibria of another class (unstable, semistable or semiunstable, never
stable), so the quality is the shorter of the two runs.  The orientations that maximise it
are the optimal grasp orientations; over a full turn there are 2 pi / T of them, T the period of
the squeeze function.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap, wrap_signed
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.gp_diameter import MonotoneRun
from orienter_nodes.geometry.tolerances import ANGLE_TOL

HALF_TURN = math.pi


class OrientationClass(enum.Enum):
    """The classes of Rao 1993, Sec. 1.4.2 (an unstable orientation is not an equilibrium)."""

    STABLE = 'stable'
    UNSTABLE_EQUILIBRIUM = 'unstable equilibrium'
    UNSTABLE = 'unstable'
    NEUTRAL = 'neutral'
    SEMISTABLE = 'semistable'
    SEMIUNSTABLE = 'semiunstable'


SIGN_TABLE = {
    (+1, +1): OrientationClass.UNSTABLE, (-1, -1): OrientationClass.UNSTABLE,
    (0, 0): OrientationClass.NEUTRAL,
    (-1, +1): OrientationClass.STABLE,
    (+1, -1): OrientationClass.UNSTABLE_EQUILIBRIUM,
    (-1, 0): OrientationClass.SEMISTABLE, (0, +1): OrientationClass.SEMISTABLE,
    (+1, 0): OrientationClass.SEMIUNSTABLE, (0, -1): OrientationClass.SEMIUNSTABLE,
}
"""(sign of d'(phi - delta), sign of d'(phi + delta)) -> class (Rao 1993, Sec. 1.4.2)."""


@dataclass(frozen=True)
class OrientationRegion:
    """Orientations [start, end] (rad, within one period of d) of one class: a single
    orientation when ``start == end``, else the open interval between them."""

    start: float
    end: float
    kind: OrientationClass

    @property
    def is_point(self) -> bool:
        return self.start == self.end


@dataclass(frozen=True)
class GraspQuality:
    """A stable orientation (rad, in [0, pi)) and how far (rad) it can be turned either way and
    still come back to it (Rao 1993, Sec. 1.4.3)."""

    orientation: float
    quality: float


def polygon_runs(diameter: DiameterFunction) -> list[MonotoneRun]:
    """The monotone runs of a polygon's d over [0, pi): rising from each minimum to the next
    maximum, falling from each maximum to the next minimum (they alternate, Thm 3)."""
    ends = sorted([(float(m), +1) for m in diameter.minima()]
                  + [(float(m), -1) for m in diameter.maxima()])
    following = ends[1:] + [(ends[0][0] + HALF_TURN, ends[0][1])]
    return [MonotoneRun(start, nxt, slope) for (start, slope), (nxt, _) in zip(ends, following)]


def orientation_classes(runs: Sequence[MonotoneRun]) -> list[OrientationRegion]:
    """Every orientation's class over one period of d, from its monotone runs (cyclic, sorted,
    as ``polygon_runs`` or ``SinusoidPieces.monotone_runs`` give them), in order."""
    runs = list(runs)
    if not runs:
        raise InputError('a diameter function needs at least one monotone run')
    regions = []
    for prev, run in zip(runs[-1:] + runs[:-1], runs):
        if len(runs) > 1:
            regions.append(OrientationRegion(run.start, run.start,
                                             SIGN_TABLE[(prev.slope, run.slope)]))
        regions.append(OrientationRegion(run.start, run.end,
                                         SIGN_TABLE[(run.slope, run.slope)]))
    return regions


def classify(regions: Sequence[OrientationRegion], phi: float, period: float = HALF_TURN,
             tol: float = ANGLE_TOL) -> OrientationClass:
    """The class of orientation ``phi`` (rad): an equilibrium within ``tol`` of it wins."""
    for r in regions:
        if r.is_point and abs(wrap_signed(phi - r.start, period)) <= tol:
            return r.kind
    for r in regions:
        if not r.is_point and wrap(phi - r.start, period) < r.end - r.start:
            return r.kind
    raise InputError(f'orientation {phi!r} is in no region')


def grasp_qualities(runs: Sequence[MonotoneRun]) -> list[GraspQuality]:
    """The grasp quality of every stable orientation (Rao 1993, Sec. 1.4.3), in order."""
    runs = list(runs)
    out = []
    for prev, run in zip(runs[-1:] + runs[:-1], runs):
        if prev.slope < 0 < run.slope:
            out.append(GraspQuality(float(wrap(run.start, HALF_TURN)),
                                    min(prev.end - prev.start, run.end - run.start)))
    return out


def optimal_grasp_orientations(runs: Sequence[MonotoneRun], tol: float = ANGLE_TOL
                               ) -> np.ndarray:
    """The optimal grasp orientations over a full turn [0, 2 pi), sorted: the stable
    orientations whose quality is within ``tol`` (rad) of the best (Rao 1993, Sec. 1.4.3)."""
    qualities = grasp_qualities(runs)
    if not qualities:
        return np.empty(0)
    best = max(q.quality for q in qualities)
    half = np.array([q.orientation for q in qualities if q.quality >= best - tol])
    return np.sort(wrap(np.concatenate((half, half + HALF_TURN)), TWO_PI))

