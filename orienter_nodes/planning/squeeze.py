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

    def __init__(self, hull: np.ndarray, *, symmetry_tol: float = ANGLE_TOL):
        """Build from a convex hull, counter-clockwise (``convex_hull``'s output).

        ``symmetry_tol`` (rad): two steps whose widths and fixed-point offsets agree within it are
        the same when the period is read off the step sequence. The default suits outlines exact
        to float64; outlines that travelled as float32 (``geometry_msgs/Point32``) carry relative
        errors near 6e-8 and need about 1e-5 (the planner node's ``symmetry_tolerance``).
        """
        self.hull = np.asarray(hull, dtype=np.float64)
        self.symmetry_tol = float(symmetry_tol)
        self.diameter = DiameterFunction(self.hull)
        maxima, minima = self.diameter._maxima, self.diameter._minima   # read-only here
        starts = np.concatenate((maxima, maxima + math.pi))
        lows = np.concatenate((minima, minima + math.pi, minima[:1] + TWO_PI))
        self.step_starts = starts
        self.step_ends = np.concatenate((starts[1:], starts[:1] + TWO_PI))
        self.step_fixed = lows[np.searchsorted(lows, starts, side='right')]
        features = np.empty((len(starts), 2))           # (width, offset of the fixed point)
        np.subtract(self.step_ends, starts, out=features[:, 0])
        np.subtract(self.step_fixed, starts, out=features[:, 1])
        shift = smallest_cyclic_shift(features, self.symmetry_tol)
        self.period = TWO_PI * shift / len(starts)
        """Exact period T of Gamma (rad); T divides pi."""

    @classmethod
    def from_outline(cls, points, *, symmetry_tol: float = ANGLE_TOL,
                     **hull_kw) -> 'SqueezeFunction':
        """Build from any outline: its convex hull (``convex_hull(points, **hull_kw)``)."""
        return cls(convex_hull(points, **hull_kw), symmetry_tol=symmetry_tol)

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
                                         angle_tol=tol)

    @property
    def symmetry_period(self) -> float:
        """``squeeze_period(symmetry_order)`` (Rao 1993, Ch. 3 intro); a multiple of ``period``."""
        return squeeze_period(self.symmetry_order)
