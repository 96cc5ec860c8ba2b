"""The squeeze transfer function Gamma of a convex polygon and its steps (Rao 1993, Sec. 1.4.1).

A squeeze sends phi to the nearest local minimum of d reached by moving in the direction of
decreasing d (Rao 1993, Sec. 1.4.1, Fact 1 and the proof of Thm 2).  So Gamma is a step function:
for consecutive local maxima b < c of d with the minimum a between them, Gamma = a on the step
[b, c), left-closed and right-open (the 'modified grasp' of Rao 1993, App. A.1).  Over [0, 2 pi)
there are 2 m steps, m = number of minima of d in [0, pi) (at most n: Rao 1993, Sec. 1.4.1,
Thm 1, after Goldberg 1993).

The period T (Gamma(phi + T) = Gamma(phi) + T, Rao 1993, Eq. 1.1) is read exactly off the cyclic
sequence of steps (width, offset of the fixed point), never by sampling.  For an r-fold symmetric
part it is ``squeeze_period(r)`` (Rao 1993, Ch. 3 intro); it is shorter only for the rare parts
whose d has more symmetry than the part itself (a hexagon with the d of a regular triangle, Rao
1993, Sec. 2.1.3, Figs. 2.2-2.3), and that shorter period is the one a squeeze plan can reach.

For an outline known to a length tolerance (``length_tol``, m) each step's width and fixed-point
offset carry the tolerances of the extrema that bound them (``DiameterFunction``), and two steps
are the same when they agree within those plus ``symmetry_tol``.  Once the period is found, the
steps are made exactly periodic: every symmetric copy of a step is the first copy turned by a
multiple of T.  Rounding then cannot make the copies differ, so Algorithm A, recognition and the
two-axis poses see the symmetry the drawing has, whatever the part's pose.
"""

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from orienter_nodes.geometry.angles import TWO_PI, wrap
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL
from orienter_nodes.planning.symmetry import (rotational_symmetry_order, smallest_cyclic_shift,
                                              squeeze_period)


@dataclass(frozen=True)
class Step:
    """One step of Gamma: every phi in [start, end) goes to ``fixed``, start < fixed < end.

    ``start`` is in [0, 2 pi); the last step of a ``SqueezeFunction`` may wrap past 2 pi, so
    ``end`` (and possibly ``fixed``) can exceed 2 pi: take ``fixed % (2 pi)`` as an orientation.
    """

    start: float
    fixed: float
    end: float

    @property
    def width(self) -> float:
        """end - start (rad)."""
        return self.end - self.start


class SqueezeFunction:
    """Gamma: phi -> phi' over [0, 2 pi), with its steps, period and stable orientations.

    Arrays (one entry per step, in order over [0, 2 pi)): ``step_starts`` (in [0, 2 pi)),
    ``step_fixed`` and ``step_ends`` (unwrapped: start < fixed < end, ends[i] = starts[i + 1] and
    the last end is starts[0] + 2 pi).
    """

    def __init__(self, hull: np.ndarray, *, symmetry_tol: float = ANGLE_TOL,
                 length_tol: float = 0.0):
        """Build from a convex hull, counter-clockwise (``convex_hull``'s output).

        ``length_tol`` (m): how far the outline's points may be from the drawing's (CAD
        precision, float32 rounding; docs/conventions.md, 'Tolerances'); it decides which edges
        are parallel, which extrema are one and which steps are the same.  ``symmetry_tol``
        (rad) is an extra angular slack for that last comparison.  The defaults suit outlines
        exact to float64.
        """
        self.hull = np.asarray(hull, dtype=np.float64)
        self.symmetry_tol = float(symmetry_tol)
        self.length_tol = float(length_tol)
        self.diameter = DiameterFunction(self.hull, length_tol=self.length_tol)
        maxima, minima = self.diameter._maxima, self.diameter._minima   # read-only here
        minimum_tol, maximum_tol = self.diameter._minimum_tol, self.diameter._maximum_tol
        starts = np.concatenate((maxima, maxima + math.pi))
        lows = np.concatenate((minima, minima + math.pi, minima[:1] + TWO_PI))
        low = np.searchsorted(lows, starts, side='right')
        fixed = lows[low]
        ends, features = _step_features(starts, fixed)
        rows = None
        if self.length_tol > 0.0:
            start_tol = np.concatenate((maximum_tol, maximum_tol))
            low_tol = np.concatenate((minimum_tol, minimum_tol, minimum_tol[:1]))
            rows = np.stack([start_tol + np.concatenate((start_tol[1:], start_tol[:1])),
                             start_tol + low_tol[low]], axis=1)
        # Algorithm A gains more than ANGLE_TOL per stage; steps periodic within
        # count * ANGLE_TOL at a shorter shift leave it no first stage (Goldberg's averaging:
        # the widest step is at least the mean gap between fixed points), so they are read as
        # periodic there.
        tol = max(self.symmetry_tol, len(starts) * ANGLE_TOL)
        shift = smallest_cyclic_shift(features, tol, rows)
        # T < pi: the steps become copies of the first T.  The copies can agree at a shorter
        # shift than the steps did (the first T was the most regular), and Algorithm A needs
        # the shortest period of the steps it sees, so the copying repeats until the shift is
        # the copies' own.
        while 2 * shift < len(starts):
            starts, fixed, source = _periodic(starts, fixed, shift, TWO_PI * shift / len(starts))
            ends, features = _step_features(starts, fixed)
            rows = None if rows is None else rows[source]
            finer = smallest_cyclic_shift(features, tol, rows)
            if finer >= shift:
                break
            shift = finer
        self.period = TWO_PI * shift / len(starts)
        """Exact period T of Gamma (rad); T divides pi."""
        self.step_starts, self.step_fixed, self.step_ends = starts, fixed, ends

    @classmethod
    def from_outline(cls, points, *, symmetry_tol: float = ANGLE_TOL, length_tol: float = 0.0,
                     **hull_kw) -> 'SqueezeFunction':
        """Build from any outline: its convex hull (``convex_hull(points, **hull_kw)``)."""
        return cls(convex_hull(points, **hull_kw), symmetry_tol=symmetry_tol,
                   length_tol=length_tol)

    def __call__(self, phi):
        """Gamma(phi) in [0, 2 pi) for a scalar or array of relative orientations (rad)."""
        phi = wrap(np.asarray(phi, dtype=np.float64))
        k = np.searchsorted(self.step_starts, phi, side='right') - 1   # -1: the wrapping step
        return wrap(self.step_fixed[k])

    def sensor(self, phi):
        """The jaw width read after a squeeze from phi: d(Gamma(phi)) (Rao 1993, Sec. 2.2.1)."""
        return self.diameter(self(phi))

    @cached_property
    def steps(self) -> tuple[Step, ...]:
        """The steps covering [0, 2 pi) in order (the last one may wrap past 2 pi)."""
        return tuple(Step(float(start), float(fixed), float(end))
                     for start, fixed, end in zip(self.step_starts, self.step_fixed,
                                                  self.step_ends))

    @property
    def stable_orientations(self) -> np.ndarray:
        """The fixed points of Gamma (local minima of d) in [0, 2 pi), sorted."""
        return np.sort(wrap(self.step_fixed))

    @property
    def unstable_orientations(self) -> np.ndarray:
        """Unstable equilibria (local maxima of d, the step boundaries) in [0, 2 pi), sorted."""
        return self.step_starts.copy()

    @cached_property
    def symmetry_order(self) -> int:
        """Order r of the hull's rotational symmetry (exact, ``rotational_symmetry_order``)."""
        tol = max(self.symmetry_tol, ANGLE_TOL)
        return rotational_symmetry_order(self.hull, length_rtol=max(tol, LENGTH_RTOL),
                                         angle_tol=tol, length_tol=self.length_tol)

    @property
    def symmetry_period(self) -> float:
        """``squeeze_period(symmetry_order)`` (Rao 1993, Ch. 3 intro); a multiple of ``period``."""
        return squeeze_period(self.symmetry_order)


def _step_features(starts: np.ndarray, fixed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(the steps' ends, their features: rows (width, offset of the fixed point))."""
    ends = np.concatenate((starts[1:], starts[:1] + TWO_PI))
    features = np.empty((len(starts), 2))
    np.subtract(ends, starts, out=features[:, 0])
    np.subtract(fixed, starts, out=features[:, 1])
    return ends, features


def _periodic(starts: np.ndarray, fixed: np.ndarray, shift: int,
              period: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Steps i + j * shift set to step i turned by j * period: (starts, fixed points, the step
    each one copies).

    A start pushed to 2 pi or beyond (a maximum within round-off of 0) wraps to the front, so
    the starts stay sorted in [0, 2 pi).
    """
    k = np.arange(len(starts))
    source = k % shift
    turned = (k // shift) * period
    starts, fixed = starts[source] + turned, fixed[source] + turned
    over = int(np.count_nonzero(starts >= TWO_PI))
    if over:
        starts = np.concatenate((starts[-over:] - TWO_PI, starts[:-over]))
        fixed = np.concatenate((fixed[-over:] - TWO_PI, fixed[:-over]))
        source = np.concatenate((source[-over:], source[:-over]))
    return starts, fixed, source
