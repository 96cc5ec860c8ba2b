"""Squeeze plans under Coulomb friction between the jaws and the part (Rao 1993, Sec. 3.5).

With friction coefficient mu (the smaller of the two jaws') and friction angle alpha = atan mu,
a part can wedge only at the *friction orientations*: within alpha of an end of a step or ramp
of the frictionless transfer function Gamma (Sec. 3.5.1).  Two models:

* **deterministic** (Sec. 3.5.2): inside the friction orientations the part always wedges,
  Gamma_f(x) = x, outside it never does.  Gamma_f is again a step-ramp function (each step
  [b, c) keeps its value on [b + alpha, c - alpha), the rest is ramp), so Algorithm A' plans
  it optimally (``deterministic_function``); its period may differ from Gamma's.  Above c_1
  a fixed point a can lie in the friction orientations.  A part turning towards it then
  wedges where it enters them, at b + alpha or c - alpha.  This reading keeps Gamma_f
  non-decreasing; the text does not say what happens there.
* **non-deterministic** (Sec. 3.5.3): for x within alpha of an end b, Gamma_f(x) is anywhere in
  [x, Gamma(x)].  The plan must hold whatever friction decides.  Theorem 19 bounds
  Gamma_f between Gamma_1 (the pointwise largest outcome) and Gamma_2 (the smallest,
  ``adversarial_bounds``).  When alpha < c_1 it plans by the box method with friction as an
  adversary (``guaranteed_stages``).  When alpha > c_2 it refuses.
* **Theorem 17 / Lemma 23**: under deterministic friction a polygon behaves like a
  frictionless GP-part; ``planning.lemma_23.lemma_23_part`` builds that part from Gamma_f.
  Below c_1 it exists for every polygon.  Above c_1, where this module's reading lets fixed
  points wedge at the end of their steps, a Gamma_f whose every fixed point wedges at the same
  end belongs to no GP-part, and the construction says so.

How c_2 was read.  The text prints c_2 = max over steps of (y - x).  The proof of Theorem 19
(2) says that alpha > c_2 makes *every* orientation a friction orientation.  That holds exactly
when alpha is at least the largest step half-width: a point of step [b, c) lies within alpha of
b or c iff (c - b) / 2 <= alpha, and on a ramp the part does not turn at all.  So this module
reads c_2 = max over steps of (c - b) / 2.  It is the tight value for the stated proof.  The
full width would also satisfy the theorem, but it would refuse later than necessary.  Above
c_2, Gamma_f under the deterministic model has no step left: no plan of either model moves
the part.  Between c_1 and c_2, Theorem 19 guarantees nothing; a plan exists under the
deterministic model only, and the answer says so (``DETERMINISTIC_ONLY``).

Which outcomes the adversary may pick.  The text allows Gamma_f(x) anywhere in [x, Gamma(x)],
and its footnote 18 offers the two ends {x, Gamma(x)} "for ease of understanding".  Theorem
19 (1) holds only for the two ends.  If the part may stop anywhere between, a part that starts
just past an end b can stop anywhere up to its fixed point.  Then the image of every arc that
holds such a start reaches that fixed point, and no guaranteed plan exists at any alpha > 0.
Letting it stop anywhere in the friction orientations it passes is not enough either.  In one
such case, a triangle at alpha = 0.75 c_1, one squeeze from an unknown orientation still leaves
outcomes over 137 deg of its 180 deg period.  The box search then finds no arc wider than
121 deg whose image fits into a narrower arc.  The guaranteed plans here therefore assume
the two outcomes of footnote 18: the part wedges where it is, or it turns as without friction.

The guaranteed plan is built so that each image is the hull of every outcome.  That hull is
the shortest arc of the circle of one period that holds them.  It lies within
[Gamma_2(x), Gamma_1(y-)] for Phi = [x, y) and is narrower when Phi reaches a copy of its own
fixed point.  The search follows Theorem 19's variant of the box method.  It places
bottom-left and top-right boxes at every piece end and at every edge of the friction
orientations, and grows each interval by bisection.  Like the theorem's plan, the result is
guaranteed but not necessarily the shortest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.algorithm_a_prime import (MAX_STAGES, plan_from_stages,
                                                       plan_step_ramp, Stage)
from orienter_nodes.planning.orient import checked_angle_tolerance, OrientationPlan, STRICT_SLACK
from orienter_nodes.planning.step_ramp import _rotated_to_zero, StepRampFunction

DETERMINISTIC = 'deterministic'
NON_DETERMINISTIC = 'non_deterministic'
MODELS = (DETERMINISTIC, NON_DETERMINISTIC)

GUARANTEED = 'guaranteed'
"""The plan holds whatever friction does: mu = 0, or alpha < c_1 under the
non-deterministic model (Theorem 19 (1))."""
DETERMINISTIC_ONLY = 'deterministic_only'
"""The plan is Algorithm A' on Gamma_f: it holds if the part wedges exactly as the
deterministic model says.  This is the case when that model is asked for, or when
c_1 <= alpha <= c_2, where no plan is guaranteed."""

MAX_FRICTION = 1e3
"""Largest friction coefficient accepted.  alpha = atan(1e3) is 89.94 deg, beyond every c_2."""

_TURNS = np.arange(-1, 3)
"""Turns over which the pieces are lifted, so that any interval of one period is covered."""

_BISECTIONS = 40
"""Halvings of one period when an interval is grown: 2 pi / 2**40 is 6e-12 rad, below ANGLE_TOL."""


@dataclass(frozen=True)
class FrictionBounds:
    """Theorem 19's bounds on the friction angle, in rad: ``c1`` (below it a guaranteed plan
    exists) and ``c2`` (above it none does)."""

    c1: float
    c2: float

    def describe(self) -> str:
        """Both bounds as angles and as friction coefficients, for a person."""
        return (f'c1 = {math.degrees(self.c1):.4g} deg (mu {_mu_text(self.c1)}), '
                f'c2 = {math.degrees(self.c2):.4g} deg (mu {_mu_text(self.c2)})')


BOUNDS_NOT_COMPUTED = FrictionBounds(0.0, 0.0)
"""The bounds of a frictionless plan, which does not compute them (its cost stays today's)."""


class NoGuaranteedPlan(InputError):
    """alpha > c_2: no plan of either model moves the part (Theorem 19 (2)).  ``alpha`` (rad)
    and ``bounds`` say by how much, for an answer that reports them."""

    def __init__(self, message: str, alpha: float, bounds: FrictionBounds):
        super().__init__(message)
        self.alpha, self.bounds = alpha, bounds


@dataclass(frozen=True)
class FrictionPlan:
    """A plan under friction and what it promises.

    ``case`` is ``GUARANTEED`` or ``DETERMINISTIC_ONLY`` (see those constants).  ``alpha`` (rad) is atan mu.
    ``bounds`` holds Theorem 19's c_1 and c_2.  ``message`` is one line for a person.
    """

    plan: OrientationPlan
    case: str
    model: str
    alpha: float
    bounds: FrictionBounds
    message: str


def friction_angle(mu) -> float:
    """alpha = atan mu (rad) for a friction coefficient 0 <= mu <= ``MAX_FRICTION``."""
    try:
        mu = float(mu)
    except (TypeError, ValueError):
        raise InputError(f'the friction coefficient must be a number, not {mu!r}') from None
    if not math.isfinite(mu) or mu < 0.0 or mu > MAX_FRICTION:
        raise InputError(f'the friction coefficient must be in [0, {MAX_FRICTION:g}], '
                         f'not {mu!r}')
    return math.atan(mu)


def friction_orientations(fn: StepRampFunction, mu) -> np.ndarray:
    """The friction orientations of ``fn`` at ``mu``: intervals [lo, hi] (rad, shape (k, 2),
    sorted, disjoint, lo in [0, 2 pi), hi possibly past 2 pi).  They lie within alpha of an end
    of a step or ramp.  They are empty for mu = 0 and cover the circle once alpha reaches half
    the widest gap between ends."""
    alpha = friction_angle(mu)
    if alpha == 0.0:
        return np.zeros((0, 2))
    ends = _piece_ends(fn)
    if len(ends) == 0:
        return np.zeros((0, 2))
    gaps = np.diff(np.append(ends, ends[0] + TWO_PI))
    if np.all(gaps <= 2.0 * alpha):
        return np.array([[0.0, TWO_PI]])
    keep = gaps > 2.0 * alpha                   # an interval ends where a gap stays open
    his = ends[keep] + alpha
    los = np.roll(np.append(ends[1:], ends[0] + TWO_PI)[keep], 1) - alpha
    los[0] -= TWO_PI
    out = np.stack([los, his], axis=1)
    turns = np.floor(out[:, 0] / TWO_PI)
    out -= (turns * TWO_PI)[:, None]
    return out[np.argsort(out[:, 0])]


def in_friction_orientation(fn: StepRampFunction, mu, x, zones=None) -> np.ndarray:
    """True where x (rad, relative to the gripper) is a friction orientation: within alpha of
    an end of ``fn`` or, when ``zones`` is given (intervals as ``friction_orientations``
    returns them, e.g. ``wedging.wedging_orientations``), inside one of them."""
    alpha = friction_angle(mu)
    x = np.asarray(x, dtype=np.float64)
    if zones is not None:
        lo, hi = _lifted_zones(zones, (-1, 0))         # an interval may reach past 2 pi
        inside = (lo <= x[..., None] % TWO_PI) & (x[..., None] % TWO_PI <= hi)
        return inside.any(axis=-1)
    ends = _piece_ends(fn)
    if len(ends) == 0 or alpha == 0.0:
        return np.zeros(x.shape, dtype=bool)
    offset = np.mod(x[..., None] - ends, TWO_PI)
    return np.minimum(offset, TWO_PI - offset).min(axis=-1) <= alpha


def theorem_19_bounds(fn: StepRampFunction) -> FrictionBounds:
    """c_1 = min over steps [b, c) with value a of min(a - b, c - a); c_2 = max over steps of
    (c - b) / 2 (the reading is explained in the module's docstring).  A step whose value lies
    outside it (a push-grasp) makes c_1 negative: no friction angle is then guaranteed."""
    if not fn.has_steps:
        raise InputError('the transfer function has no step: friction bounds are undefined')
    step = ~fn.ramp
    b, c, a = fn.starts[step], fn.ends[step], fn.values[step]
    return FrictionBounds(c1=float(np.min(np.minimum(a - b, c - a))),
                          c2=float(np.max(c - b) / 2.0))


def deterministic_function(fn: StepRampFunction, mu, zones=None) -> StepRampFunction:
    """Gamma_f under the deterministic model: the part wedges within alpha of every end.
    ``fn`` itself for mu = 0.  With ``zones`` (the friction orientations found otherwise, e.g.
    by the contact-chord condition) the part wedges inside them, and a part turning towards
    its fixed point stops where it enters one."""
    alpha = friction_angle(mu)
    if alpha == 0.0:
        return fn
    return _trimmed(fn, alpha, alpha) if zones is None else _wedged(fn, zones)


def adversarial_bounds(fn: StepRampFunction, mu) -> tuple[StepRampFunction, StepRampFunction]:
    """(Gamma_1, Gamma_2) of Theorem 19: the largest and the smallest outcome under the
    non-deterministic model.  For x in [b - alpha, b), Gamma_1(x) = x and Gamma_2(x) = Gamma(x).
    For x in [b, b + alpha), Gamma_1(x) = Gamma(x) and Gamma_2(x) = x.  Defined for
    alpha < c_1, where every fixed point lies outside the friction orientations."""
    alpha = friction_angle(mu)
    if alpha == 0.0:
        return fn, fn
    bounds = theorem_19_bounds(fn)
    if alpha >= bounds.c1:
        raise InputError(f'the friction angle {math.degrees(alpha):.4g} deg is not below '
                         f'c1: Gamma_1 and Gamma_2 bound friction only below c1 '
                         f'({bounds.describe()})')
    return _trimmed(fn, 0.0, alpha), _trimmed(fn, alpha, 0.0)


def guaranteed_stages(fn: StepRampFunction, mu, *, angle_tolerance: float = 0.0,
                      max_stages: int = MAX_STAGES, zones=None) -> list[Stage] | None:
    """Stages Phi_1..Phi_N (``Stage`` tuples, lifted) that orient the part whatever the
    friction does under the non-deterministic model, for alpha < c_1.  The result is None when
    the tolerance blocks every plan, or when ``zones`` (friction orientations found otherwise)
    hold every fixed point.  Phi_1 is the widest stretch of a step from which the part reaches
    its fixed point without meeting a friction orientation.  Each later Phi is the widest
    interval whose guaranteed image is narrower than the last (Theorem 19 (1), the box method on
    Gamma_1 and Gamma_2)."""
    tol = checked_angle_tolerance(angle_tolerance)
    adversarial_bounds(fn, mu)                  # refuses alpha >= c_1
    need = max(2.0 * tol, STRICT_SLACK)
    outcomes = _Outcomes(fn, friction_orientations(fn, mu) if zones is None else zones)
    stages = outcomes.first_stages()
    if not stages:
        return None
    width = stages[0][1] - stages[0][0]
    while width < fn.period - ANGLE_TOL:
        if width < need or len(stages) >= max_stages:
            return None
        stage = outcomes.widest(width - need)
        if stage[1] - stage[0] <= width + ANGLE_TOL:
            return None
        stages.append(stage)
        width = stage[1] - stage[0]
    return stages


def plan_with_friction(fn: StepRampFunction, mu, *, model: str = NON_DETERMINISTIC,
                       diameter=None, angle_tolerance: float = 0.0,
                       zones=None) -> FrictionPlan:
    """The plan for ``fn`` at friction ``mu`` under ``model``, with the case it falls in.

    At mu = 0 the plan is exactly ``plan_step_ramp(fn)``.  For alpha < c_1 under the
    non-deterministic model it is the guaranteed plan (Theorem 19 (1)).  Otherwise it is
    Algorithm A' on the deterministic Gamma_f, and its case is ``DETERMINISTIC_ONLY``.
    ``zones`` replaces the friction orientations of Sec. 3.5.1 (within alpha of the ends of
    ``fn``) with others, e.g. a polygon's ``wedging.wedging_orientations``; where they hold a
    fixed point, no plan is guaranteed and the answer is ``DETERMINISTIC_ONLY``.
    Raises ``NoGuaranteedPlan`` (an ``InputError``) naming c_1 and c_2 when alpha > c_2 (no
    guaranteed plan, Theorem 19 (2)), and ``InputError`` when the model is unknown or nothing
    absorbs the tolerance.
    """
    if model not in MODELS:
        raise InputError(f"unknown friction model {model!r}; use one of "
                         + ', '.join(repr(m) for m in MODELS))
    alpha = friction_angle(mu)
    tol = checked_angle_tolerance(angle_tolerance)
    if not fn.has_steps:
        plan = plan_step_ramp(fn, diameter=diameter, angle_tolerance=tol)
        return FrictionPlan(plan, GUARANTEED, model, alpha, FrictionBounds(math.inf, math.inf),
                            'constant width: always oriented, with or without friction')
    bounds = theorem_19_bounds(fn)
    mu_text = f'mu = {math.tan(alpha):.4g} (friction angle {math.degrees(alpha):.4g} deg)'
    if alpha == 0.0:
        plan = plan_step_ramp(fn, diameter=diameter, angle_tolerance=tol)
        return FrictionPlan(plan, GUARANTEED, model, alpha, bounds, 'frictionless plan')
    if alpha > bounds.c2:
        raise NoGuaranteedPlan(
            f'no plan is guaranteed at {mu_text}: it exceeds c2, so the part may wedge at '
            f'every orientation and no squeeze is sure to turn it (Rao 1993, Thm 19); below c1 '
            f'a plan is guaranteed; {bounds.describe()}', alpha, bounds)
    why = 'between c1 and c2 no plan is guaranteed'
    if alpha < bounds.c1 and model == NON_DETERMINISTIC:
        stages = guaranteed_stages(fn, mu, angle_tolerance=tol, zones=zones)
        if stages is not None:
            return FrictionPlan(plan_from_stages(stages, fn.period, diameter, tol), GUARANTEED,
                                model, alpha, bounds,
                                f'guaranteed at {mu_text}: the part ends in the predicted '
                                f'orientation whether it wedges or turns (below c1 no fixed '
                                f'point is disturbed, Rao 1993, Thm 19); {bounds.describe()}')
        if zones is None:
            raise InputError(f'no guaranteed plan under friction absorbs an angle tolerance of '
                             f'{tol:.6g} rad ({math.degrees(tol):.4g} deg) for this part')
        why = ('the contacts can wedge the part before it reaches a stable orientation, so no '
               'plan is guaranteed')
    elif alpha < bounds.c1:
        why = 'a guaranteed plan exists under the non-deterministic model'
    try:
        plan = plan_step_ramp(deterministic_function(fn, mu, zones), diameter=diameter,
                              angle_tolerance=tol)
    except InputError as exc:
        raise InputError(f'{exc} under jaw friction at {mu_text}, not even under the '
                         f'deterministic friction model ({why}; {bounds.describe()}); a smaller '
                         f'angular tolerance or less friction may allow one') from None
    return FrictionPlan(plan, DETERMINISTIC_ONLY, model, alpha, bounds,
                        f'holds under the deterministic friction model only at {mu_text}: '
                        f'the part ends in the predicted orientation if it wedges exactly in '
                        f'the friction orientations and nowhere else; real contact may leave '
                        f'it in another orientation ({why}); {bounds.describe()}')


def _piece_ends(fn: StepRampFunction) -> np.ndarray:
    """The ends of steps and ramps where the part can wedge, sorted in [0, 2 pi).  A boundary
    between two ramps does not count.  For the identity, nothing counts."""
    if not fn.has_steps:
        return np.zeros(0)
    after_ramp = np.roll(fn.ramp, 1)
    return fn.starts[~(fn.ramp & after_ramp)]


def _trimmed(fn: StepRampFunction, left: float, right: float) -> StepRampFunction:
    """``fn`` with the first ``left`` and the last ``right`` rad of every step turned into
    ramp; a step no wider than left + right becomes ramp entirely.  A fixed point inside the
    new ramp moves to the edge of the step that is left: the part turning towards it wedges as
    it enters the friction orientations, so the function stays non-decreasing."""
    starts, ramp, values = [], [], []
    for b, c, is_ramp, v in zip(fn.starts, fn.ends, fn.ramp, fn.values):
        keep = not is_ramp and c - b > left + right
        if keep and b <= v < c:                     # a disturbed fixed point: the part wedges
            v = min(max(v, b + left), c - right)    # where it enters the friction orientations
        pieces = ((b, True, math.nan), (b + left, False, v), (c - right, True, math.nan))
        lengths = (left, c - b - left - right, right) if keep else (c - b, 0.0, 0.0)
        for (start, kind, value), length in zip(pieces, lengths):
            if length > 0.0:
                starts.append(start)
                ramp.append(kind)
                values.append(value)
    return StepRampFunction(*_rotated_to_zero(np.array(starts), np.array(ramp),
                                              np.array(values)))


def _lifted_zones(zones, turns=(0,)) -> tuple[np.ndarray, np.ndarray]:
    """(lows, highs) of the intervals ``zones`` ((k, 2), rad) lifted over ``turns``."""
    zones = np.asarray(zones, dtype=np.float64).reshape(-1, 2)
    shift = TWO_PI * np.asarray(turns, dtype=np.float64)[:, None]
    return (zones[None, :, 0] + shift).ravel(), (zones[None, :, 1] + shift).ravel()


def _wedged(fn: StepRampFunction, zones) -> StepRampFunction:
    """Gamma_f when the part wedges exactly in ``zones``: ramp inside them; outside, the
    part turns towards its step's value and stops where it first enters one on its way."""
    zone_lo, zone_hi = _lifted_zones(zones, _TURNS)
    cuts = np.unique(np.concatenate((fn.starts, zone_lo % TWO_PI, zone_hi % TWO_PI)))
    ends = np.append(cuts[1:], cuts[0] + TWO_PI)
    keep = ends - cuts > ANGLE_TOL
    cuts, ends = cuts[keep], ends[keep]
    mids = 0.5 * (cuts + ends)
    inside = ((zone_lo[None, :] <= mids[:, None]) & (mids[:, None] <= zone_hi[None, :])).any(1)
    target = fn.lifted(mids)
    ramp = inside | (target == mids) | fn.ramp[np.searchsorted(fn.starts, mids) - 1]
    values = np.full(len(cuts), np.nan)
    for k in np.flatnonzero(~ramp):
        z, a = mids[k], float(target[k])
        if a > z:
            met = zone_lo[(zone_lo > z) & (zone_lo <= a)]
            values[k] = met.min() if len(met) else a
        else:
            met = zone_hi[(zone_hi < z) & (zone_hi >= a)]
            values[k] = met.max() if len(met) else a
    return StepRampFunction(*_rotated_to_zero(cuts, ramp, values))


class _Outcomes:
    """Where a squeeze can leave the part, as arcs on the circle of one period T.

    A part that starts at z in step [b, c) with value a ends at a, or stays wedged at z if z is
    a friction orientation (the two outcomes of Rao 1993, Sec. 3.5.3, footnote 18), or stops
    where it enters friction orientations on its way from z to a (it wedges there; with the
    orientations of Sec. 3.5.1 and alpha < c_1 no part meets any on its way).  On a ramp it
    stays where it is.  The image of Phi = [x, y) is the shortest arc of the T-circle that holds
    all of these outcomes.  This is T minus the widest gap between them.  It is never wider
    than [Gamma_2(x), Gamma_1(y-)] and can be narrower, when Phi reaches past a copy of its own
    fixed point.
    """

    def __init__(self, fn: StepRampFunction, zones):
        self.period = fn.period
        shift = (TWO_PI * _TURNS[:, None])
        self.starts = (fn.starts[None, :] + shift).ravel()
        self.ends = (fn.ends[None, :] + shift).ravel()
        self.ramp = np.tile(fn.ramp, len(_TURNS))
        self.values = (fn.values[None, :] + shift).ravel()
        self.zone_lo, self.zone_hi = _lifted_zones(zones, _TURNS)
        self.bounds = np.unique(np.concatenate((fn.starts, self.zone_lo, self.zone_hi))
                                % TWO_PI)

    def first_stages(self) -> list[Stage]:
        """[the widest interval of a step from which the part reaches the step's fixed point
        without meeting a friction orientation] (the earliest of equally wide ones), or []
        when friction orientations hold every fixed point."""
        best = None
        for b, c, is_ramp, a in zip(self.starts, self.ends, self.ramp, self.values):
            if is_ramp or not 0.0 <= b < TWO_PI:
                continue
            held = (self.zone_lo <= a) & (a <= self.zone_hi)
            if np.any(held):
                continue
            left = max(b, float(np.max(self.zone_hi[self.zone_hi < a], initial=-np.inf)))
            right = min(c, float(np.min(self.zone_lo[self.zone_lo > a], initial=np.inf)))
            if right > left and (best is None or right - left > best[1] - best[0] + ANGLE_TOL):
                best = (float(left), float(right), float(a), float(a))
        return [] if best is None else [best]

    def image(self, x: float, y: float) -> tuple[float, float]:
        """The image arc (lifted start, lifted end) of [x, y), y - x <= T."""
        lo, hi = np.maximum(self.starts, x), np.minimum(self.ends, y)
        on = lo < hi
        if not np.any(on):
            return x, x
        lo, hi, ramp, v = lo[on], hi[on], self.ramp[on], self.values[on]
        arcs_lo, arcs_hi = [np.where(ramp, lo, v)], [np.where(ramp, hi, v)]
        step = ~ramp
        if np.any(step) and len(self.zone_lo):
            lo, hi, v = lo[step, None], hi[step, None], v[step, None]
            zl, zh = self.zone_lo[None, :], self.zone_hi[None, :]
            w_lo, w_hi = np.maximum(lo, zl), np.minimum(hi, zh)
            wedged = w_lo < w_hi                        # stays where it starts
            enters_up = (lo < zl) & (zl <= v)           # turning up, it enters at zl
            enters_down = (v <= zh) & (zh < hi)         # turning down, at zh
            zl, zh = np.broadcast_to(zl, wedged.shape), np.broadcast_to(zh, wedged.shape)
            arcs_lo += [w_lo[wedged], zl[enters_up], zh[enters_down]]
            arcs_hi += [w_hi[wedged], zl[enters_up], zh[enters_down]]
        return _shortest_arc(np.concatenate(arcs_lo), np.concatenate(arcs_hi), self.period)

    def widest(self, reach: float) -> Stage:
        """The widest interval (at most T) from a candidate end whose image is at most
        ``reach``: left ends at every piece boundary and friction-zone edge, the right end
        as far as the image allows, and the mirror image (ties: the earliest start)."""
        best = None
        for edge in self.bounds:
            for stage in (self._grown(edge, reach, +1), self._grown(edge, reach, -1)):
                width = stage[1] - stage[0]
                if best is None or width > best[1] - best[0] + ANGLE_TOL:
                    best = stage
        return best

    def _grown(self, fixed: float, reach: float, sign: int) -> Stage:
        """The interval with one end at ``fixed`` grown (right for sign +1, left for -1) by
        bisection as long as its image stays within ``reach`` (images only grow with it)."""
        def interval(t):
            return (fixed, fixed + t) if sign > 0 else (fixed - t, fixed)
        good, bad = 0.0, self.period
        if self._width(*interval(bad)) <= reach:
            good = bad
        else:
            for _ in range(_BISECTIONS):
                mid = 0.5 * (good + bad)
                if self._width(*interval(mid)) <= reach:
                    good = mid
                else:
                    bad = mid
        x, y = interval(good)
        return (x, y, *self.image(x, y))

    def _width(self, x: float, y: float) -> float:
        lo, hi = self.image(x, y)
        return hi - lo


def _shortest_arc(los: np.ndarray, his: np.ndarray, period: float) -> tuple[float, float]:
    """The shortest arc of the circle of length ``period`` holding the arcs [los, his]."""
    if np.any(his - los >= period):
        return float(los[0]), float(los[0]) + period
    starts = np.mod(los, period)
    stops = starts + (his - los)
    order = np.argsort(starts)
    starts, stops = starts[order], np.maximum.accumulate(stops[order])
    gaps = np.append(starts[1:], starts[0] + period) - stops
    k = int(np.argmax(gaps))
    if gaps[k] <= 0.0:
        return float(starts[0]), float(starts[0]) + period
    first = float(starts[(k + 1) % len(starts)]) + (period if k + 1 == len(starts) else 0.0)
    return first, first + period - float(gaps[k])


def _mu_text(angle: float) -> str:
    """tan(angle) for a message; 'none' when the angle admits no friction at all."""
    return f'{math.tan(angle):.4g}' if 0.0 <= angle < math.pi / 2 else 'none'
