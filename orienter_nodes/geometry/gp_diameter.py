"""Exact diameter and radius functions of a GP-part, with their flat regions (Rao 1993, Sec. 3.3,
Lemmas 18-19; Sec. 3.4, the radius function).

Convention (docs/conventions.md): phi is the part's orientation relative to the gripper, the part
in the gripper frame is R(phi) x, and u(phi) = (sin phi, cos phi) is the gripper's y axis in the
part frame.  On a support piece of the hull (``SupportPieces``: a vertex, or an arc of centre c
and radius r) the support in direction u is c . u + r, so both functions of the jaws are, between
the orientations where a contact changes feature, one sinusoid plus a constant:

* diameter d(phi) = h(u) + h(-u) = (c_top - c_bottom) . u(phi) + (r_top + r_bottom), period pi;
* radius r(phi) = distance from the centre of mass m to the pushing (lower) jaw
  = m . u + h(-u) = (m - c_bottom) . u(phi) + r_bottom, period 2 pi (Rao 1993, Sec. 3.4).

Each piece is w . u(phi) + R.  Its extrema are where d' = 0 with both contacts tangent
(Situations A and B of Lemma 18): the value there is R + |w| or R - |w|, i.e. the sum of the
contact radii R = r_h + r_l is below d (a local maximum), above it (a local minimum), or, with
w = 0, equal to it over the whole piece: a flat region (Lemma 19, item 3; e.g. the pie's apex
against its arc, centred on the apex).  Where a segment is flush (|R_h| infinite, Situation C)
the slope jumps up by the segment's length, so a breakpoint where the slope turns from negative
to positive is a minimum.  The classification is read off the cyclic sequence of monotone runs
(``MonotoneRun``): falling then rising is a minimum, rising then falling a maximum, a run of
slope 0 is a flat region; so minima and maxima alternate around flat regions (Lemma 19).

The pieces come from one merge of the two sorted sequences of support breakpoints (at u and at
-u), linear in the number of features (Sec. 3.3.2, Lemmas 20-22: every pair of possibly opposite
features is met once).
"""

import math
from dataclasses import dataclass

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap
from orienter_nodes.geometry.gp_hull import SupportPieces
from orienter_nodes.geometry.tolerances import ANGLE_TOL, LENGTH_RTOL

HALF_TURN = math.pi


@dataclass(frozen=True)
class MonotoneRun:
    """[start, end) (rad, end may exceed the period by wrapping) where the function falls
    (``slope`` -1), rises (+1) or is constant (0: a flat region)."""

    start: float
    end: float
    slope: int


class SinusoidPieces:
    """f(phi) = w_k . u(phi) + R_k on piece k = [breakpoints[k], breakpoints[k + 1]), over one
    ``period`` (the last piece wraps).  ``scale``: the part's size; ``length_tol`` (m): how far
    the outline may be from the drawing (docs/conventions.md, 'Tolerances').  A piece is flat
    when |w| is within max(``LENGTH_RTOL`` * scale, length_tol) (two arcs concentric in the
    drawing stay concentric after rounding), and a monotone run narrower than
    max(``ANGLE_TOL``, length_tol / scale) joins its predecessor (no sliver steps).
    """

    def __init__(self, breakpoints, chords, constants, period: float, scale: float,
                 length_tol: float = 0.0):
        self.length_tol = float(length_tol)
        self.breakpoints = np.asarray(breakpoints, dtype=np.float64)
        self.chords = np.asarray(chords, dtype=np.float64)
        self.constants = np.asarray(constants, dtype=np.float64)
        self.period = float(period)
        self.scale = float(scale)
        self._ends = np.append(self.breakpoints[1:], self.breakpoints[0] + self.period)

    def __call__(self, phi):
        """f(phi), exact, for a scalar or array (rad)."""
        phi, k = self._piece(phi)
        w = self.chords[k]
        return (w[..., 0] * np.sin(phi) + w[..., 1] * np.cos(phi) + self.constants[k])[()]

    def derivative(self, phi):
        """f'(phi) (right derivative at a breakpoint)."""
        phi, k = self._piece(phi)
        w = self.chords[k]
        return (w[..., 0] * np.cos(phi) - w[..., 1] * np.sin(phi))[()]

    def radius_sum(self, phi):
        """R of the piece at phi: for d the sum r_h + r_l of the contacts' radii of curvature
        (0 at a vertex), the quantity Lemma 18 compares with d(phi)."""
        return self.constants[self._piece(phi)[1]][()]

    def _piece(self, phi):
        phi = wrap(np.asarray(phi, dtype=np.float64), self.period)
        k = np.searchsorted(self.breakpoints, phi, side='right') - 1
        return np.where(k < 0, phi + self.period, phi), k

    def flat(self) -> np.ndarray:
        """Per piece: True where f is constant (|w| within ``LENGTH_RTOL`` of the scale)."""
        return (np.hypot(self.chords[:, 0], self.chords[:, 1])
                <= max(LENGTH_RTOL * self.scale, self.length_tol))

    def monotone_runs(self) -> list[MonotoneRun]:
        """The maximal runs of constant slope sign over one period, cyclically merged.

        A piece splits at its interior stationary points phi* = atan2(w_x, w_y) (+ k pi); a
        sub-piece narrower than ``ANGLE_TOL`` joins its predecessor (round-off at a tangency).
        """
        cells = []
        flat = self.flat()
        for k, (lo, hi) in enumerate(zip(self.breakpoints.tolist(), self._ends.tolist())):
            if flat[k]:
                cells.append((lo, hi, 0))
                continue
            wx, wy = self.chords[k]
            top = math.atan2(wx, wy)
            cuts = [lo, hi]
            x = top + HALF_TURN * math.ceil((lo - top) / HALF_TURN)    # first one >= lo
            while x < hi:
                if x > lo:
                    cuts.append(x)
                x += HALF_TURN
            cuts.sort()
            for a, b in zip(cuts[:-1], cuts[1:]):
                mid = 0.5 * (a + b)
                slope = wx * math.cos(mid) - wy * math.sin(mid)
                cells.append((a, b, 1 if slope > 0.0 else -1))
        sliver = max(ANGLE_TOL, self.length_tol / self.scale)
        runs: list[list] = []
        for a, b, s in cells:
            if runs and (runs[-1][2] == s or b - a < sliver):
                runs[-1][1] = b
            else:
                runs.append([a, b, s])
        if len(runs) > 1 and runs[0][1] - runs[0][0] < sliver:    # a sliver at the start
            runs[-1][1] = runs.pop(0)[1] + self.period
        if len(runs) > 1 and runs[0][2] == runs[-1][2]:
            first = runs.pop(0)
            runs[-1][1] = first[1] + self.period
        if len(runs) == 1:
            runs[0][1] = runs[0][0] + self.period
        return [MonotoneRun(float(a), float(b), int(s)) for a, b, s in runs]

    def extrema(self) -> tuple[np.ndarray, np.ndarray, list[tuple[float, float]]]:
        """(local minima, local maxima, flat regions [start, end)) over one period, sorted:
        the output of Rao 1993, Sec. 3.3.1, STEP 2 (Lemma 19)."""
        runs = self.monotone_runs()
        minima, maxima, flats = [], [], []
        for prev, run in zip([runs[-1]] + runs[:-1], runs):
            if prev.slope < 0 < run.slope:
                minima.append(float(wrap(run.start, self.period)))
            elif prev.slope > 0 > run.slope:
                maxima.append(float(wrap(run.start, self.period)))
            if run.slope == 0:                      # the whole period for constant width
                flats.append((run.start, run.end))
        return np.sort(minima), np.sort(maxima), sorted(flats)


def gp_diameter_function(hull: SupportPieces, length_tol: float = 0.0) -> SinusoidPieces:
    """The diameter function d of a convex GP-part (period pi), exact with flat regions."""
    return _contact_pieces(hull, HALF_TURN, length_tol, lambda top, bottom: (
        hull.centres[top] - hull.centres[bottom], hull.radii[top] + hull.radii[bottom]))


def radius_function(hull: SupportPieces, centre_of_mass,
                    length_tol: float = 0.0) -> SinusoidPieces:
    """The radius function r of Rao 1993, Sec. 3.4 (period 2 pi): the distance from the centre
    of mass to the pushing jaw, the gripper's lower jaw (the one at -u(phi)), which a push along
    the gripper's +y axis brings against the part."""
    m = np.asarray(centre_of_mass, dtype=np.float64)
    if m.shape != (2,) or not np.all(np.isfinite(m)):
        raise InputError(f'the centre of mass must be a finite (x, y); got {centre_of_mass!r}')
    return _contact_pieces(hull, TWO_PI, length_tol, lambda top, bottom: (
        m - hull.centres[bottom], hull.radii[bottom]))


def _contact_pieces(hull: SupportPieces, period: float, length_tol: float,
                    combine) -> SinusoidPieces:
    """Pieces of a function of the two contacts (support at u(phi) and at -u(phi)).

    The support at u(phi) changes piece at phi = pi / 2 - alpha_k, the one at -u(phi) at
    -pi / 2 - alpha_k: the breakpoints are both sequences merged (mod ``period``).
    """
    alpha = hull.starts
    cuts = np.concatenate((wrap(0.5 * math.pi - alpha, period), wrap(-0.5 * math.pi - alpha,
                                                                      period)))
    cuts = np.sort(cuts, kind='stable')
    keep = np.append(True, np.diff(cuts) > ANGLE_TOL)
    if period - cuts[-1] + cuts[0] <= ANGLE_TOL and len(cuts) > 1:
        keep[-1] = False
    cuts = cuts[keep]
    ends = np.append(cuts[1:], cuts[0] + period)
    mid = 0.5 * (cuts + ends)
    top = hull.piece_at(0.5 * math.pi - mid)
    bottom = hull.piece_at(-0.5 * math.pi - mid)
    chords, constants = combine(top, bottom)
    return SinusoidPieces(cuts, chords, constants, period, hull.scale, length_tol)
