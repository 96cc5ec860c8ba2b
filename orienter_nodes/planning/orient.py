"""Goldberg's Algorithm A with plan recovery: the shortest sensorless squeeze plan.

Goldberg 1993 (Algorithmica 10), as restated in Rao 1993, Sec. 3.1.1.  An interval Phi = [b, c)
is a run of consecutive steps of Gamma; its image Gamma(Phi) is the arc [first fixed point, last
fixed point].  Algorithm A:

1. Phi_1 <- the widest single step;
2. while |Phi_i| < T: Phi_{i+1} <- the widest interval with |Gamma(Phi_{i+1})| < |Phi_i|;

(widths within ANGLE_TOL of the widest tie, and the first such interval is taken)

and it is complete and optimal (its plan is the shortest: Goldberg 1993; Rao 1993, Sec. 3.2.2,
Thms 13-14 prove both for the generalisation A').  A run of more than the m steps of one period
has an image of at least T, so runs are at most m long and Phi_N, m steps wide, is exactly T.

Each iteration is vectorised: the image of the run from step i to step j is A[j] - A[i] with A the
unwrapped fixed points, so for every start i the furthest admissible end is one ``searchsorted``
of A[i] + |Phi_i| in A; the widest run is then one ``argmax`` (``_widest``).

Plan recovery is Rao 1993, Eq. 3.1 (from Goldberg 1993), with phi_j the left end of Phi_j:
beta_N = 0,
beta_j = Gamma(Phi_{j+1})_left - phi_j - (|Phi_j| - |Gamma(Phi_{j+1})|) / 2 + beta_{j+1},
which centres the image of each stage inside the next interval; beta_N is executed first.  A
squeeze by a gripper at beta maps the part orientation psi to beta + Gamma(psi - beta)
(docs/conventions.md).

With ``angle_tolerance`` tol > 0 every stage must satisfy |Gamma(Phi_{i+1})| + 2 tol <= |Phi_i|:
the image then fits inside the next interval even if the gripper's rotation between the two
squeezes is off by up to tol either way.
"""

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap, wrap_float
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.squeeze import SqueezeFunction

STRICT_SLACK = ANGLE_TOL
"""|Gamma(Phi_{i+1})| < |Phi_i| is tested as |Gamma(Phi_{i+1})| <= |Phi_i| - STRICT_SLACK."""

_TOLERANCE_SEARCH_STEPS = 40


@dataclass(frozen=True)
class OrientationPlan:
    """A sensorless squeeze plan and what it guarantees.

    * ``gripper_angles``: beta_N, ..., beta_1 in execution order (rad, world frame, [0, 2 pi)).
    * ``final_orientations``: the part's orientation relative to the last gripper angle after the
      plan, every symmetric copy in [0, 2 pi), sorted (spaced by ``period``).
    * ``period``: T of Gamma (rad); the part ends in one orientation modulo T.
    * ``final_width``: d at the final orientation: the jaw width read after the last squeeze.
    * ``margins``: per executed step (aligned with ``gripper_angles``), the slack of Eq. 3.1,
      (|Phi_j| - |Gamma(Phi_{j+1})|) / 2: how far (rad) the gripper may rotate off the plan,
      relative to the previous squeeze, before that step can fail.  The first step acts on an
      unknown orientation, so no error can hurt it: its margin is ``math.inf``.
    * ``intervals``: Phi_1, ..., Phi_N of Algorithm A as (start, end) in rad, relative to the
      gripper of that stage (``intervals[::-1]`` is aligned with ``gripper_angles``).
    * ``images``: Gamma(Phi_j) as (first fixed point, last fixed point), same order as intervals.
    * ``push_distance``: for a push-grasp plan, how far (m) each push must carry the part once
      the jaw touches it (Rao 1993, Sec. 3.4; ``push_grasp.push_distance``); 0 for squeezes.
    """

    gripper_angles: tuple[float, ...]
    final_orientations: tuple[float, ...]
    period: float
    final_width: float
    margins: tuple[float, ...]
    intervals: tuple[tuple[float, float], ...]
    images: tuple[tuple[float, float], ...]
    angle_tolerance: float = 0.0
    push_distance: float = 0.0

    @property
    def length(self) -> int:
        """Number of squeezes N."""
        return len(self.gripper_angles)


def plan_orientation(squeeze_or_outline, *, angle_tolerance: float = 0.0) -> OrientationPlan:
    """The shortest squeeze plan that leaves the part in one orientation modulo its period.

    ``squeeze_or_outline`` is a ``SqueezeFunction`` or an outline accepted by ``convex_hull``.
    Raises ``InputError`` for a bad outline, a bad ``angle_tolerance``, or a tolerance no plan can
    absorb (the message gives the largest one that works).
    """
    squeeze = (squeeze_or_outline if isinstance(squeeze_or_outline, SqueezeFunction)
               else SqueezeFunction.from_outline(squeeze_or_outline))
    tol = checked_angle_tolerance(angle_tolerance)
    steps = _StepArrays(squeeze)
    stages = _algorithm_a(steps, tol)
    if stages is None:
        best = largest_angle_tolerance(squeeze)
        raise InputError(
            f'no squeeze plan absorbs an angle tolerance of {tol:.6g} rad '
            f'({math.degrees(tol):.4g} deg) for this part; the largest tolerance that works is '
            f'{best:.6g} rad ({math.degrees(best):.4g} deg)')
    return _recover_plan(steps, stages, tol)


def largest_angle_tolerance(squeeze: SqueezeFunction) -> float:
    """The largest ``angle_tolerance`` (rad) any plan absorbs (``math.inf`` for 1-step plans).

    Feasibility is monotone in the tolerance, so bisection finds it to ~1e-12 rad; the value
    returned is the smallest margin of the plan found there, which is achievable exactly.
    """
    steps = _StepArrays(squeeze)
    stages = _algorithm_a(steps, 0.0)
    if stages is None:                  # ties of every copy, beyond what the period reads
        raise InputError(
            'no squeeze plan orients this part: its steps are symmetric to within round-off, '
            f'but not within the tolerances that give the period ({math.degrees(steps.period):.4g}'
            ' deg); a larger length or symmetry tolerance reads that symmetry')
    if len(stages) == 1:
        return math.inf
    lo, hi = 0.0, 0.5 * squeeze.period
    for _ in range(_TOLERANCE_SEARCH_STEPS):
        mid = 0.5 * (lo + hi)
        if _algorithm_a(steps, mid) is None:
            hi = mid
        else:
            lo = mid
    plan = _recover_plan(steps, _algorithm_a(steps, lo), lo)
    return float(min(plan.margins))


def apply_plan(squeeze: SqueezeFunction, gripper_angles, psi0):
    """Part orientation after squeezing at each gripper angle in turn (vectorised over psi0).

    A squeeze at beta maps psi -> beta + Gamma(psi - beta) (docs/conventions.md).  ``squeeze``
    may be any transfer function called on relative orientations: a ``StepRampFunction``
    (``planning.step_ramp``) applies a squeeze or push-grasp plan of a curved part the same way.
    """
    psi = wrap(np.asarray(psi0, dtype=np.float64))
    for beta in gripper_angles:
        psi = wrap(beta + squeeze(psi - beta))
    return psi


def checked_angle_tolerance(angle_tolerance) -> float:
    try:
        tol = float(angle_tolerance)
    except (TypeError, ValueError):
        raise InputError('angle_tolerance must be a number (rad), got '
                         f'{angle_tolerance!r}') from None
    if not math.isfinite(tol) or tol < 0.0:
        raise InputError(f'angle_tolerance must be a finite number >= 0 (rad), got {tol!r}')
    return tol


class _StepArrays:
    """The step arrays Algorithm A and plan recovery share, built once per plan.

    ``starts``, ``fixed``, ``ends`` are the steps of Gamma; ``fixed_ext`` and ``ends_ext`` append
    their copies one turn later, so a run of steps from i to j (j unwrapped, j < 2 n) reads
    ``fixed_ext[j]`` and ``ends_ext[j]``.
    """

    def __init__(self, squeeze: SqueezeFunction):
        self.squeeze = squeeze
        starts, fixed, ends = squeeze.step_starts, squeeze.step_fixed, squeeze.step_ends
        self.starts, self.fixed, self.ends = starts, fixed, ends
        self.period = squeeze.period
        n = len(starts)
        self.fixed_ext = np.concatenate((fixed, fixed + TWO_PI))
        self.ends_ext = np.concatenate((ends, ends + TWO_PI))
        self.per_period = max(1, round(n * self.period / TWO_PI))
        self.last_in_period = np.arange(self.per_period - 1, n + self.per_period - 1)
        """For each start i, the last step i + per_period - 1 a run from i may reach."""


def _algorithm_a(steps: _StepArrays, tol: float) -> list[tuple[int, int]] | None:
    """Stages (i, j) of Algorithm A: Phi = steps i..j (j unwrapped), or None if tol blocks it."""
    starts, fixed, ends = steps.starts, steps.fixed, steps.ends
    fixed_ext, ends_ext = steps.fixed_ext, steps.ends_ext
    period = steps.period
    need = max(2.0 * tol, STRICT_SLACK)
    first = _widest(ends - starts)
    stages = [(first, first)]
    width = ends[first] - starts[first]
    while width < period - ANGLE_TOL:
        if width < need:
            return None
        end = np.searchsorted(fixed_ext, fixed + (width - need), side='right') - 1
        np.minimum(end, steps.last_in_period, out=end)
        widths = ends_ext[end] - starts
        best = _widest(widths)
        if widths[best] <= width + ANGLE_TOL:
            return None
        stages.append((best, int(end[best])))
        width = widths[best]
    return stages


def _widest(widths: np.ndarray) -> int:
    """Index of the widest entry; entries within ``ANGLE_TOL`` of it tie and the first wins.

    A symmetric part has exactly equal widths, which round-off orders at random; reading them as
    ties makes the plan independent of the last bit of the transcendental functions (numpy's and
    libm's, used by the compiled kernel, differ there).
    """
    return int(np.argmax(widths >= widths.max() - ANGLE_TOL))


def _recover_plan(steps: _StepArrays, stages: list[tuple[int, int]],
                  tol: float) -> OrientationPlan:
    """Gripper angles by Eq. 3.1, the final orientations and the margins."""
    starts, fixed = steps.starts.tolist(), steps.fixed.tolist()
    fixed_ext, ends_ext = steps.fixed_ext, steps.ends_ext
    intervals = [(starts[i], float(ends_ext[j])) for i, j in stages]
    images = [(fixed[i], float(fixed_ext[j])) for i, j in stages]
    final_fixed = fixed[stages[0][0]]
    return plan_from_intervals(intervals, images, steps.period, final_fixed,
                               float(steps.squeeze.diameter(final_fixed)), tol)


def plan_from_intervals(intervals: list[tuple[float, float]], images: list[tuple[float, float]],
                        period: float, final: float, final_width: float,
                        tol: float) -> OrientationPlan:
    """The ``OrientationPlan`` of stages Phi_1..Phi_N (``intervals``, (start, end)) and their
    images Gamma(Phi_j) (``images``): gripper angles by Rao 1993, Eq. 3.1, margins, and the
    final orientations ``final`` + k ``period`` (the value of the step Phi_1).

    Shared by Algorithm A and Algorithm A' (Rao 1993, Sec. 3.2: A' outputs intervals the same
    way, so Eq. 3.1 converts them unchanged).
    """
    betas = [0.0]                               # beta_N, then beta_{N-1}, ..., beta_1
    slacks = []
    for k in range(len(intervals) - 2, -1, -1):
        phi_left, phi_right = intervals[k]
        image_left, image_right = images[k + 1]
        slack = 0.5 * ((phi_right - phi_left) - (image_right - image_left))
        betas.append(image_left - phi_left - slack + betas[-1])
        slacks.append(slack)
    copies = round(TWO_PI / period)
    final_orientations = sorted(wrap_float(final + period * k) for k in range(copies))
    return OrientationPlan(
        gripper_angles=tuple(wrap_float(beta) for beta in betas),
        final_orientations=tuple(final_orientations),
        period=float(period),
        final_width=float(final_width),
        margins=(math.inf, *slacks),
        intervals=tuple(intervals),
        images=tuple(images),
        angle_tolerance=tol,
    )
