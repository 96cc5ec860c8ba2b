"""Step-ramp transfer functions of curved parts (Rao 1993, Sec. 1.4.1, Thm 2; Secs. 3.2-3.4).

A step-ramp function partitions S^1 into left-closed, right-open pieces [b, c) (the modified
grasp of Rao 1993, App. A.1): on a *step* it is a constant a, on a *ramp* the identity.  A
squeeze sends phi to the nearest local minimum of d in the direction of decreasing d, or leaves
it where d is constant (Fact 1): so a falling run of d maps to its end, a rising run to its
start, a flat run is a ramp, and a step is a falling run and the rising run after it
(``squeeze_function``).  The push function p is the same construction on the radius function
(Fact 2), and the push-grasp function is Gamma o p (Fact 3, ``compose``); its steps need not
contain their fixed points, so a step's value may lie anywhere.

Values are *lifted*: F(x + 2 pi) = F(x) + 2 pi and F is non-decreasing on the real line, so the
image of an interval [x, y) is [F(x), F(y-)] and its measure F(y-) - F(x) (Rao 1993, Sec. 3.1.1:
Gamma(Phi) is the hull of the images).

The period T (F(x + T) = F(x) + T, Rao 1993, Eq. 1.1) is read exactly off the cyclic sequence of
pieces (width, kind, offset of the value), never by sampling.  A function without steps (a part
of constant width: a disc, a Reuleaux polygon) is the identity and the part is always oriented
(Rao 1993, Sec. 1.4.3, Sec. 3.2 footnote): ``has_steps`` is False.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap
from orienter_nodes.geometry.gp_diameter import gp_diameter_function, MonotoneRun
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.symmetry import smallest_cyclic_shift

BOUNDARY_EPS = 1e-12
"""rad: a point this close to a piece's start is at it (x + 2 pi - 2 pi is not x in float64);
far below ``ANGLE_TOL``, the narrowest piece kept."""


class StepRampFunction:
    """A step-ramp function over [0, 2 pi) with its period.

    Arrays, one entry per piece in order: ``starts`` (in [0, 2 pi)), ``ends`` (= the next start;
    the last is starts[0] + 2 pi), ``ramp`` (bool) and ``values`` (the lifted constant of a step;
    NaN on a ramp).  ``low`` / ``high`` are F at the piece's start and just before its end.
    """

    def __init__(self, starts, ramp, values, symmetry_tol: float = ANGLE_TOL):
        """Pieces from their starts (any order within one turn after ``_rotated_to_zero``),
        ramp flags and lifted step values.  ``symmetry_tol`` (rad): how far two pieces' widths
        and value offsets may differ and still be copies of one another (the period)."""
        starts = np.asarray(starts, dtype=np.float64)
        ramp = np.asarray(ramp, dtype=bool)
        values = np.where(ramp, np.nan, np.asarray(values, dtype=np.float64))
        starts, ramp, values = _merged(starts, ramp, values)
        self.starts, self.ramp, self.values = starts, ramp, values
        self.ends = np.append(starts[1:], starts[0] + TWO_PI)
        self.low = np.where(ramp, starts, values)
        self.high = np.where(ramp, self.ends, values)
        self.period = self._period(float(symmetry_tol))
        """Exact period T (rad) of the function; it divides 2 pi."""

    @classmethod
    def from_runs(cls, runs: list[MonotoneRun], period: float,
                  symmetry_tol: float = ANGLE_TOL) -> 'StepRampFunction':
        """The transfer function that minimises the given function (Facts 1-2): a falling run
        maps to its end, a rising run to its start, a flat run is a ramp.  ``runs`` cover one
        ``period`` of the function (pi for d, 2 pi for the radius), repeated over 2 pi."""
        copies = int(round(TWO_PI / period))
        starts, ramp, values = [], [], []
        for k in range(copies):
            shift = k * period
            for run in runs:
                starts.append(run.start + shift)
                ramp.append(run.slope == 0)
                values.append((run.end if run.slope < 0 else run.start) + shift)
        return cls(*_rotated_to_zero(np.array(starts), np.array(ramp), np.array(values)),
                   symmetry_tol=symmetry_tol)

    @classmethod
    def from_squeeze(cls, squeeze: SqueezeFunction) -> 'StepRampFunction':
        """The step function of a polygon's ``SqueezeFunction`` (no ramps), piece for piece."""
        fn = cls.__new__(cls)
        fn.starts = squeeze.step_starts.copy()
        fn.ends = squeeze.step_ends.copy()
        fn.ramp = np.zeros(len(fn.starts), dtype=bool)
        fn.values = squeeze.step_fixed.copy()
        fn.low = fn.values
        fn.high = fn.values
        fn.period = float(squeeze.period)
        return fn

    @property
    def has_steps(self) -> bool:
        """False for the identity (constant diameter or radius): always oriented."""
        return not bool(np.all(self.ramp))

    def __call__(self, phi):
        """F(phi) in [0, 2 pi) for a scalar or array (rad)."""
        return wrap(self.lifted(wrap(np.asarray(phi, dtype=np.float64))))

    def lifted(self, x):
        """The lifted F(x) for any real x (scalar or array): non-decreasing,
        F(x + 2 pi) = F(x) + 2 pi."""
        return self._lift(x, 'right')

    def lifted_before(self, x):
        """The lifted left limit F(x-) for any real x (scalar or array)."""
        return self._lift(x, 'left')

    def _lift(self, x, side: str):
        x = np.asarray(x, dtype=np.float64)
        turns = np.floor((x - self.starts[0]) / TWO_PI)
        base = x - turns * TWO_PI                       # in [starts[0], starts[0] + 2 pi)
        nudge = BOUNDARY_EPS if side == 'right' else -BOUNDARY_EPS
        k = np.searchsorted(self.starts, base + nudge, side=side) - 1
        before = k < 0                                  # before starts[0]: the last piece of
        base = np.where(before, base + TWO_PI, base)    # the turn before
        turns = np.where(before, turns - 1, turns)
        k = np.where(before, len(self.starts) - 1, k)
        value = np.where(self.ramp[k], base, self.values[k])
        return (value + turns * TWO_PI)[()]

    def pieces_per_period(self) -> int:
        """Pieces in one period T."""
        return max(1, round(len(self.starts) * self.period / TWO_PI))

    def _period(self, symmetry_tol: float) -> float:
        if not self.has_steps:
            return 0.0
        n = len(self.starts)
        offsets = np.where(self.ramp, 0.0, self.values - self.starts)
        features = np.stack([self.ends - self.starts, self.ramp.astype(float), offsets], axis=1)
        shift = smallest_cyclic_shift(features, max(symmetry_tol, n * ANGLE_TOL))
        return TWO_PI * shift / n


def squeeze_function(part: GPPart, length_tol: float = 0.0,
                     symmetry_tol: float = ANGLE_TOL) -> tuple[StepRampFunction, object]:
    """(the squeeze transfer function Gamma of ``part``, its diameter function d).

    A polygon goes through the polygon planner's own pieces (``convex_hull``,
    ``SqueezeFunction``), so its steps, and Algorithm A' on them, are exactly Algorithm A's; a
    part with arcs through its exact GP diameter function (Rao 1993, Sec. 3.3).  ``length_tol``
    (m): how far the outline may be from the drawing; ``symmetry_tol`` (rad): the extra slack
    for symmetric copies (docs/conventions.md, 'Tolerances'; the planner's parameters).
    """
    if part.is_polygon:
        squeeze = SqueezeFunction(convex_hull(part.vertices), length_tol=length_tol,
                                  symmetry_tol=symmetry_tol)
        return StepRampFunction.from_squeeze(squeeze), squeeze.diameter
    hull = gp_convex_hull(part)
    diameter = gp_diameter_function(hull, length_tol)
    slack = symmetry_tol + boundary_angle_uncertainty(hull, length_tol)
    return StepRampFunction.from_runs(diameter.monotone_runs(), math.pi, slack), diameter


MAX_BOUNDARY_SLACK = 1e-2
"""Largest angular slack (rad) the outline's length tolerance may add to the comparison of
symmetric copies: the planner's default symmetry slack for measured outlines."""


def boundary_angle_uncertainty(hull, length_tol: float) -> float:
    """How far (rad) the angles of the hull's piece boundaries can move when every centre and
    radius of its pieces is known only to ``length_tol`` (m); at most ``MAX_BOUNDARY_SLACK``.

    Consecutive pieces (vertices and arcs) meet along the segment tangent to both, of length
    L = sqrt(D^2 - (r2 - r1)^2) for centres D apart; its normal, a boundary of the support
    function and so an end of the diameter function's pieces, turns by at most
    3 length_tol / L when both centres and the radii' difference err by length_tol.  A polygon's
    equivalent is the per-extremum tolerance of ``DiameterFunction``; without it a symmetric
    curved part rounded to float32 far from the origin loses its period.
    """
    if length_tol <= 0.0 or len(hull.starts) < 2:
        return 0.0
    gaps = np.diff(np.vstack((hull.centres, hull.centres[:1])), axis=0)
    spans = np.diff(np.append(hull.radii, hull.radii[0]))
    lengths = np.sqrt(np.maximum(np.einsum('ij,ij->i', gaps, gaps) - spans ** 2, 0.0))
    lengths = lengths[lengths > 3.0 * length_tol]
    if len(lengths) == 0:
        return 0.0
    return min(3.0 * length_tol / float(lengths.min()), MAX_BOUNDARY_SLACK)


def compose(outer: StepRampFunction, inner: StepRampFunction,
            symmetry_tol: float = ANGLE_TOL) -> StepRampFunction:
    """outer o inner, e.g. the push-grasp function Gamma o p (Rao 1993, Sec. 3.4, Fact 3).

    A step of ``inner`` gives the constant outer(value); a ramp of ``inner`` passes its
    stretch of orientations to ``outer``, whose pieces there are kept.
    """
    turns = np.arange(-1, 3)                            # outer's pieces over four turns
    lifted_starts = (outer.starts[None, :] + TWO_PI * turns[:, None]).ravel()
    lifted_values = (outer.values[None, :] + TWO_PI * turns[:, None]).ravel()
    outer_ramp = np.tile(outer.ramp, len(turns))
    starts, ramp, values = [], [], []
    for b, c, is_ramp, v in zip(inner.starts, inner.ends, inner.ramp, inner.values):
        if not is_ramp:
            starts.append(b)
            ramp.append(False)
            values.append(float(outer.lifted(v)))
            continue
        first = int(np.searchsorted(lifted_starts, b + BOUNDARY_EPS, side='right')) - 1
        stop = int(np.searchsorted(lifted_starts, c - BOUNDARY_EPS, side='left'))
        starts += [b] + lifted_starts[first + 1:stop].tolist()
        ramp += outer_ramp[first:stop].tolist()
        values += lifted_values[first:stop].tolist()
    return StepRampFunction(*_rotated_to_zero(np.array(starts), np.array(ramp),
                                              np.array(values)), symmetry_tol=symmetry_tol)


def _rotated_to_zero(starts, ramp, values):
    """Pieces with lifted starts covering one turn, reordered so the starts lie in [0, 2 pi)."""
    turns = np.floor(starts / TWO_PI)
    starts = starts - turns * TWO_PI
    values = values - turns * TWO_PI
    order = np.argsort(starts, kind='stable')
    return starts[order], ramp[order], values[order]


def _merged(starts, ramp, values):
    """Pieces narrower than ``ANGLE_TOL`` are dropped; neighbouring ramps, and neighbouring
    steps with the same value (within ``ANGLE_TOL``), become one piece; so do the last and first
    pieces across 2 pi."""
    if len(starts) == 0:
        raise InputError('a transfer function needs at least one piece')
    wide = np.diff(np.append(starts, starts[0] + TWO_PI)) > ANGLE_TOL
    if np.any(wide):                # slivers of round-off belong to the piece before them
        starts, ramp, values = starts[wide], ramp[wide], values[wide]
    keep = np.ones(len(starts), dtype=bool)
    prev_ramp, prev_value = ramp[-1], values[-1] - TWO_PI
    for k in range(len(starts)):
        same = (ramp[k] and prev_ramp) or (not ramp[k] and not prev_ramp
                                           and abs(values[k] - prev_value) <= ANGLE_TOL)
        if same and k > 0:
            keep[k] = False
        prev_ramp, prev_value = ramp[k], values[k]
    starts, ramp, values = starts[keep], ramp[keep], values[keep]
    if len(starts) > 1:
        same = (ramp[0] and ramp[-1]) or (not ramp[0] and not ramp[-1]
                                          and abs(values[0] + TWO_PI - values[-1]) <= ANGLE_TOL)
        if same:                    # the first piece continues the last: the last wraps
            starts, ramp, values = starts[1:], ramp[1:], values[1:]
    return starts, ramp, values
