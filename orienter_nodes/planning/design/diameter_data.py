"""A diameter function given by its breakpoints and its values there (Rao 1993, Sec. 2.1).

Between consecutive breakpoints phi_i < phi_{i+1} (gap D_i < pi) a good piecewise sinusoidal
function is the one sinusoid through both values,

    s_i(phi) = (d_i sin(phi_{i+1} - phi) + d_{i+1} sin(phi - phi_i)) / sin D_i,

so the breakpoints and values (over [0, pi), period pi, in this project's convention: the
breakpoint of an edge of direction gamma is -gamma mod pi) fix the function.  The slope of d
jumps at phi_j by the total length of the edges flush there, PARTIALS(phi_j) (the
partial-perimeter formula of Lemma 3, Eq. 2.3, written with slopes):

    PARTIALS_j = s_j'(phi_j) - s_{j-1}'(phi_j).

Multiplying by sin D_{j-1} sin D_j gives the linear system of App. A.3, Eq. A.6 in the values:

    PARTIALS_j sin D_{j-1} sin D_j
        = d_{j+1} sin D_{j-1} - d_j sin(phi_{j+1} - phi_{j-1}) + d_{j-1} sin D_j,

Z equations in Z unknowns with at most one solution (App. A.3), so d is recovered from ANGLES
and PARTIALS (``recover_values``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.diameter import DiameterFunction
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL

HALF_TURN = math.pi
MAX_BREAKPOINTS = 10_000
"""Largest number of breakpoints accepted (the size bound of every input)."""


@dataclass(frozen=True)
class Validity:
    """Whether breakpoints and values are a valid diameter function (Theorem 3), and if not,
    the reasons, one sentence each."""

    valid: bool
    reasons: tuple[str, ...]


def breakpoint_values(diameter: DiameterFunction) -> tuple[np.ndarray, np.ndarray]:
    """(breakpoints in [0, pi), d at each): the representation Theorem 3 and A.6 work on."""
    b = diameter.breakpoints.copy()
    return b, np.asarray(diameter(b), dtype=np.float64)


def end_slopes(breakpoints, values) -> tuple[np.ndarray, np.ndarray]:
    """(s_i'(phi_i), s_i'(phi_{i+1})) for every piece i: the slope just after each breakpoint
    and just before the next one.  Inputs as ``check_breakpoints`` accepts them."""
    phi, d = np.asarray(breakpoints, dtype=np.float64), np.asarray(values, dtype=np.float64)
    gap = np.diff(np.append(phi, phi[0] + HALF_TURN))
    nxt = np.roll(d, -1)
    sin_g, cos_g = np.sin(gap), np.cos(gap)
    return (nxt - d * cos_g) / sin_g, (nxt * cos_g - d) / sin_g


def slope_jumps(breakpoints, values) -> np.ndarray:
    """PARTIALS_j = s_j'(phi_j) - s_{j-1}'(phi_j) at every breakpoint (Lemma 3, Eq. 2.3)."""
    after, before = end_slopes(breakpoints, values)
    return after - np.roll(before, 1)


def check_breakpoints(breakpoints, values=None) -> None:
    """Raise ``InputError`` unless the breakpoints are 2..MAX_BREAKPOINTS finite, strictly
    increasing orientations in [0, pi) (and ``values``, if given, as many finite numbers)."""
    phi = np.asarray(breakpoints, dtype=np.float64)
    if phi.ndim != 1 or not 2 <= len(phi) <= MAX_BREAKPOINTS:
        raise InputError(f'a diameter function needs 2 to {MAX_BREAKPOINTS} breakpoints; '
                         f'got shape {phi.shape}')
    if not np.all(np.isfinite(phi)) or phi[0] < 0.0 or phi[-1] >= HALF_TURN:
        raise InputError('breakpoints must be finite orientations in [0, pi) rad')
    if np.any(np.diff(phi) <= ANGLE_TOL) or phi[0] + HALF_TURN - phi[-1] <= ANGLE_TOL:
        raise InputError('breakpoints must be strictly increasing, more than '
                         f'{ANGLE_TOL:g} rad apart (also across pi)')
    if values is not None:
        d = np.asarray(values, dtype=np.float64)
        if d.shape != phi.shape or not np.all(np.isfinite(d)):
            raise InputError(f'need one finite value per breakpoint: {len(phi)} breakpoints, '
                             f'values of shape {d.shape}')


def validity(breakpoints, values, rtol: float = LENGTH_RTOL) -> Validity:
    """Theorem 3: d is the diameter function of a polygon iff it is a good piecewise
    sinusoidal function of period pi (given so by construction) whose minima are all
    breakpoints and whose maxima are none.  Checked as: every value positive; no piece has an
    interior minimum (slope negative after its start and positive before its end); no
    breakpoint is a maximum and the slope rises at every breakpoint (PARTIALS > 0, the edge
    lengths App. A.3 needs).  Slopes within ``rtol`` of the largest value count as zero."""
    check_breakpoints(breakpoints, values)
    phi, d = np.asarray(breakpoints, dtype=np.float64), np.asarray(values, dtype=np.float64)
    reasons = []
    if np.any(d <= 0.0):
        reasons.append(f'd is not positive at {_degrees(phi[d <= 0.0])} deg')
        return Validity(False, tuple(reasons))
    tol = rtol * float(d.max())
    if np.any(np.diff(np.append(phi, phi[0] + HALF_TURN)) >= HALF_TURN - ANGLE_TOL):
        reasons.append('a piece spans half a turn: it would be a single sinusoid')
        return Validity(False, tuple(reasons))
    after, before = end_slopes(phi, d)
    dip = (after < -tol) & (before > tol)
    if np.any(dip):
        reasons.append('a minimum lies inside the piece starting at '
                       f'{_degrees(phi[dip])} deg (MIN must be breakpoints)')
    left = np.roll(before, 1)
    peak = (left > tol) & (after < -tol)
    if np.any(peak):
        reasons.append(f'the breakpoints {_degrees(phi[peak])} deg are maxima '
                       '(MAX must avoid the breakpoints)')
    falls = (after - left <= tol) & ~peak
    if np.any(falls):
        reasons.append(f'the slope does not rise at {_degrees(phi[falls])} deg: the edges '
                       'flush there would have no positive length')
    return Validity(not reasons, tuple(reasons))


def recover_values(breakpoints, partials) -> np.ndarray:
    """The values of d at its breakpoints from the breakpoints and PARTIALS there, by the
    linear system of Rao 1993, App. A.3, Eq. A.6 (a unique solution)."""
    check_breakpoints(breakpoints, partials)          # PARTIALS are checked as the values
    phi = np.asarray(breakpoints, dtype=np.float64)
    length = np.asarray(partials, dtype=np.float64)
    if np.any(length <= 0.0):
        raise InputError('PARTIALS must be positive lengths')
    z = len(phi)
    gap = np.diff(np.append(phi, phi[0] + HALF_TURN))      # D_j = phi_{j+1} - phi_j
    prev_gap = np.roll(gap, 1)                              # D_{j-1}
    a = np.zeros((z, z))
    rows = np.arange(z)
    np.add.at(a, (rows, (rows + 1) % z), np.sin(prev_gap))
    np.add.at(a, (rows, rows), -np.sin(prev_gap + gap))
    np.add.at(a, (rows, (rows - 1) % z), np.sin(gap))
    rhs = length * np.sin(prev_gap) * np.sin(gap)
    try:
        return np.linalg.solve(a, rhs)
    except np.linalg.LinAlgError as exc:
        raise InputError(f'the system A.6 is singular for these breakpoints: {exc}') from exc


def _degrees(angles: np.ndarray) -> str:
    return ', '.join(f'{math.degrees(a):.3f}' for a in np.atleast_1d(angles)[:8])
