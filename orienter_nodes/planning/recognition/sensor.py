"""Sensor function sigma = d o Gamma of one part, reduced to what recognition needs.

Rao 1993, Sec. 2.2.1: a grasp squeezes the part to a stable orientation
Gamma(phi) and the instrumented gripper reads the jaw width d(Gamma(phi)).  For a polygon sigma is
a step function with at most |Gamma| steps (Thm 1), and so is the map "pre-grasp orientation ->
stable orientation".

Action convention (docs/conventions.md).  The part sits at relative orientation phi = psi - beta in
the gripper frame.  *Rotating the gripper by delta* (world, counter-clockwise) and squeezing moves
the part to Gamma(phi - delta) in the new gripper frame and reads d(Gamma(phi - delta)).  The
dissertation writes the same action as "grasp at alpha returns sigma(alpha + theta)", so
**alpha_rao = -delta**; :func:`from_rao_angle` / :func:`to_rao_angle` convert.

Orientations are kept modulo the part's symmetry period T (a divisor of pi): d has period pi and
Gamma(phi + T) = Gamma(phi) + T, so orientations that differ by a multiple of T can never be told
apart by any grasp.  A *class* is a stable orientation modulo T; its representative lies in [0, T).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL

#: Two widths closer than this fraction of the largest width are one reading when eps = 0.
WIDTH_REL_TOL = LENGTH_RTOL
HALF_TURN = math.pi
FULL_TURN = 2.0 * math.pi


def to_rao_angle(delta: float) -> float:
    """Gripper rotation delta (our convention) -> the dissertation's grasp angle alpha, mod pi."""
    return float((-delta) % HALF_TURN)


def from_rao_angle(alpha: float) -> float:
    """The dissertation's grasp angle alpha -> gripper rotation delta (our convention), mod pi."""
    return float((-alpha) % HALF_TURN)


def _symmetry_period(period: float) -> float:
    """The largest divisor pi/k of pi not above ``period`` (d always has period pi)."""
    if not math.isfinite(period) or period <= ANGLE_TOL:
        raise InputError(f'the symmetry period must be a positive angle, got {period!r}')
    k = max(1, round(HALF_TURN / min(period, HALF_TURN)))
    return HALF_TURN / k


@dataclass(frozen=True)
class SensorFunction:
    """Step structure of Gamma and sigma over one half-turn, with stable classes modulo T.

    ``breaks`` (sorted, in [0, pi)) start the pieces; piece i covers [breaks[i], breaks[i+1]) and
    the last one wraps to breaks[0] + pi.  ``fixed[i]`` is Gamma on piece i (a real number close to
    the piece, so Gamma(phi) = fixed[i] + (phi - x) for x the representative of phi in the piece),
    ``piece_class[i]`` the stable class it lands in, ``class_orientation[c]`` in [0, T) and
    ``class_width[c]`` = d at that class.
    """

    breaks: np.ndarray
    fixed: np.ndarray
    piece_class: np.ndarray
    class_orientation: np.ndarray
    class_width: np.ndarray
    period: float

    # ----------------------------------------------------------------- construction
    @classmethod
    def from_squeeze(cls, squeeze, class_tol: float = 0.0) -> 'SensorFunction':
        """Build from an analytic ``SqueezeFunction``: its steps (``step_starts``,
        ``step_fixed``), ``diameter`` and ``period``.

        ``class_tol`` (rad): stable orientations that agree within it modulo the period are
        snapped to one before they are grouped into classes (which merge within ANGLE_TOL only).
        Outlines that travelled as float32 (``geometry_msgs/Point32``) carry about 1e-7 rad of
        noise, so a regular hexagon would otherwise keep three classes instead of one; build
        the squeeze function with a matching ``symmetry_tol``.
        """
        starts, fixed = squeeze.step_starts, squeeze.step_fixed
        widths = np.asarray(squeeze.diameter(fixed), dtype=float)
        period = float(squeeze.period)
        if class_tol > 0.0:
            fixed = fixed + _snapped_offsets(np.mod(fixed, period), period, class_tol)
        return cls.from_steps(starts, fixed, widths, period=period)

    @classmethod
    def from_steps(cls, starts: Sequence[float], fixed: Sequence[float],
                   widths: Sequence[float] | Callable[[np.ndarray], np.ndarray],
                   period: float = HALF_TURN) -> 'SensorFunction':
        """Build from explicit steps [start_i, start_{i+1}) -> fixed_i and the width at each fixed.

        The steps may cover [0, pi) or [0, 2 pi) (they are reduced mod pi, where d and Gamma
        repeat); ``widths`` is a sequence parallel to ``fixed`` or a function of the fixed
        orientations.
        Used for transfer functions given only as step functions (Rao 1993, Sec. 2.2.6,
        Fig. 2.11).
        """
        starts_a = np.asarray(starts, dtype=float)
        fixed_a = np.asarray(fixed, dtype=float)
        if starts_a.shape != fixed_a.shape or starts_a.ndim != 1 or starts_a.size == 0:
            raise InputError('a step function needs as many step starts as fixed points (>= 1)')
        w = np.asarray(widths(fixed_a) if callable(widths) else widths, dtype=float)
        if w.shape != fixed_a.shape or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise InputError('every step needs a positive finite width at its fixed point')
        rel = (fixed_a - starts_a) % FULL_TURN          # fixed point ahead of its start
        b = starts_a % HALF_TURN
        order = np.argsort(b, kind='stable')
        b, rel, w = b[order], rel[order], w[order]
        keep = distinct_breaks(b)
        b, rel, w = b[keep], rel[keep], w[keep]
        fixed_u = b + rel
        T = _symmetry_period(period)
        rep = fixed_u % T
        rep = np.where(T - rep < ANGLE_TOL, 0.0, rep)
        order_c = np.argsort(rep)
        class_of = np.empty(rep.size, dtype=int)
        reps: list[float] = []
        cw: list[float] = []
        for i in order_c:
            if reps and abs(rep[i] - reps[-1]) < ANGLE_TOL:
                class_of[i] = len(reps) - 1
            elif reps and abs(rep[i] + T - reps[0]) < ANGLE_TOL:
                class_of[i] = 0
            else:
                reps.append(float(rep[i]))
                cw.append(float(w[i]))
                class_of[i] = len(reps) - 1
        return cls(breaks=b, fixed=fixed_u, piece_class=class_of,
                   class_orientation=np.asarray(reps), class_width=np.asarray(cw), period=T)

    # ----------------------------------------------------------------- evaluation
    @property
    def n_classes(self) -> int:
        """Number of stable orientations modulo the symmetry period."""
        return int(self.class_width.size)

    @property
    def n_stable(self) -> int:
        """Number of stable orientations in [0, pi) (the dissertation's vertex count)."""
        return self.n_classes * round(HALF_TURN / self.period)

    def piece_index(self, phi) -> np.ndarray:
        """Index of the piece containing each orientation (vectorised)."""
        x = wrap(np.asarray(phi, dtype=float), HALF_TURN)
        i = np.searchsorted(self.breaks, x, side='right') - 1
        return np.where(i < 0, self.breaks.size - 1, i)

    def transfer(self, phi) -> np.ndarray:
        """Gamma(phi) in [0, 2 pi), vectorised (Rao 1993, Sec. 1.4.1)."""
        phi = np.asarray(phi, dtype=float)
        x = wrap(phi, HALF_TURN)
        i = np.searchsorted(self.breaks, x, side='right') - 1
        before_first = i < 0                            # the last piece, wrapped
        i = np.where(before_first, self.breaks.size - 1, i)
        x = np.where(before_first, x + HALF_TURN, x)
        return wrap(phi - x + self.fixed[i])

    def __call__(self, phi) -> np.ndarray:
        """sigma(phi) = d(Gamma(phi)), vectorised (Rao 1993, Sec. 2.2.1)."""
        return self.class_width[self.piece_class[self.piece_index(phi)]]

    def grasp_class(self, cls: int, delta) -> np.ndarray:
        """Class reached from class ``cls`` by rotating the gripper by ``delta`` and squeezing."""
        return self.piece_class[self.piece_index(self.class_orientation[cls] - np.asarray(delta))]

    def delta_breaks(self, cls: int) -> np.ndarray:
        """Gripper rotations in [0, pi) at which the outcome class from ``cls`` can change."""
        b = self.breaks
        if b.size < 2:
            return np.empty(0)
        changes = self.piece_class != np.roll(self.piece_class, 1)
        return np.sort(wrap(self.class_orientation[cls] - b[changes], HALF_TURN))


def distinct_breaks(b: np.ndarray) -> np.ndarray:
    """Mask of the distinct angles mod pi among sorted, non-empty ``b`` in [0, pi): a break
    within ANGLE_TOL of the previous one, or the last one within ANGLE_TOL of b[0] + pi (b and
    b + pi are the same break), is a repeat."""
    keep = np.concatenate([[True], np.diff(b) > ANGLE_TOL])
    if b.size > 1 and b[-1] - b[0] > HALF_TURN - ANGLE_TOL:
        keep[-1] = False
    return keep


def _snapped_offsets(rep: np.ndarray, period: float, tol: float) -> np.ndarray:
    """Shifts that move representatives (in [0, period)) within ``tol`` of each other, or of
    0 / period, onto one value (the smallest of a chain; the class of 0 is 0)."""
    rep = np.where(period - rep < tol, rep - period, rep)
    order = np.argsort(rep)
    snapped = rep.copy()
    for prev, cur in zip(order[:-1], order[1:]):
        if rep[cur] - rep[prev] < tol:
            snapped[cur] = snapped[prev]
    snapped = np.where(np.abs(snapped) < tol, 0.0, snapped)
    return snapped - rep
