"""The exact diameter function of a convex polygon as piecewise sinusoids (rao.md 1.2).

Convention (docs/conventions.md): phi is the part's orientation relative to the gripper, the
part's vertices in the gripper frame are R(phi) v, and d(phi) is the y-extent of R(phi) v, i.e.
d(phi) = max_i u(phi).v_i - min_i u(phi).v_i with u(phi) = (sin phi, cos phi).  An edge of
direction gamma is flush with the jaws at phi = -gamma (mod pi).

Between consecutive *transition orientations* (breakpoints, where an edge is flush) the contacts
are one antipodal vertex pair (top, bottom) and d(phi) = w.u(phi) = |w| cos(phi - atan2(w_x, w_y))
with w = v_top - v_bottom (rao.md 1.2).  The pairs are found by rotating calipers done as a
binary search of the polygon's sorted outward-normal angles, O(n log n) and vectorised.

At a breakpoint the slope of d jumps up by the length of the flush edge(s) (d + d'' is a positive
measure), and inside a piece the slope decreases.  So local minima are breakpoints where the slope
turns from negative to positive, every other breakpoint is a kink, and local maxima lie inside
pieces (Thm 3: MIN is a subset of the breakpoints, MAX avoids them).  Slopes within ``ANGLE_TOL``
of zero (an edge flush with the opposite vertex projecting exactly onto its end, e.g. a leg of a
right triangle: 'unilaterally unstable', rao.md 1.6) count as neither sign, and the extrema are
read off the sign changes of the cyclic slope sequence, so minima and maxima always alternate.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap, wrap_signed
from orienter_nodes.geometry.tolerances import ANGLE_TOL

HALF_TURN = math.pi


class DiameterFunction:
    """d(phi) of a convex polygon, exact, period pi (rao.md 1.2; Cauchy: integral = perimeter).

    Attributes (all over one period [0, pi)):

    * ``breakpoints``: (Z,) sorted transition orientations; piece k is [b_k, b_{k+1}), the last
      one wrapping to b_0 + pi.
    * ``pairs``: (Z, 2) hull-vertex indices (top, bottom) in contact on each piece.
    * ``chords``: (Z, 2) w = v_top - v_bottom, so d(phi) = w_x sin phi + w_y cos phi on the piece.
    * ``perimeter``: the hull's perimeter.
    """

    def __init__(self, hull: np.ndarray):
        """Build from a convex hull given counter-clockwise (``convex_hull``'s output)."""
        v = np.asarray(hull, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise InputError('a diameter function needs a convex polygon of at least 3 vertices '
                             f'as an (n, 2) array; got shape {v.shape}')
        self.hull = v
        edges = np.roll(v, -1, axis=0) - v
        self.perimeter = float(np.hypot(edges[:, 0], edges[:, 1]).sum())
        self.breakpoints = _transition_orientations(edges)
        self.pairs = _antipodal_pairs(v, edges, self.breakpoints)
        self.chords = v[self.pairs[:, 0]] - v[self.pairs[:, 1]]
        self._piece_ends = np.append(self.breakpoints[1:], self.breakpoints[0] + HALF_TURN)
        self._classify_extrema()

    def __call__(self, phi):
        """d(phi) for a scalar or array of orientations (rad), exact from the pieces."""
        phi = wrap(np.asarray(phi, dtype=np.float64), HALF_TURN)
        k = np.searchsorted(self.breakpoints, phi, side='right') - 1
        phi = np.where(k < 0, phi + HALF_TURN, phi)     # before b_0: the last piece, wrapped
        w = self.chords[k]
        return (w[..., 0] * np.sin(phi) + w[..., 1] * np.cos(phi))[()]

    def derivative(self, phi):
        """d'(phi) (right derivative at a breakpoint), scalar or array."""
        phi = wrap(np.asarray(phi, dtype=np.float64), HALF_TURN)
        k = np.searchsorted(self.breakpoints, phi, side='right') - 1
        phi = np.where(k < 0, phi + HALF_TURN, phi)
        w = self.chords[k]
        return (w[..., 0] * np.cos(phi) - w[..., 1] * np.sin(phi))[()]

    def minima(self) -> np.ndarray:
        """Local minima in [0, pi), sorted: the stable orientations (edge flush, Thm 3)."""
        return self._minima.copy()

    def maxima(self) -> np.ndarray:
        """Local maxima in [0, pi), sorted: the unstable equilibria (vertex-vertex contact)."""
        return self._maxima.copy()

    def kinks(self) -> np.ndarray:
        """Breakpoints in [0, pi) that are not minima (rao.md 2.1, 'Kinks and counts')."""
        return self.breakpoints[~self._is_minimum].copy()

    def _classify_extrema(self) -> None:
        """Minima, maxima and kinks from the signs of d' at both ends of every piece."""
        b, c, w = self.breakpoints, self._piece_ends, self.chords
        amplitude = np.hypot(w[:, 0], w[:, 1])
        slope_start = (w[:, 0] * np.cos(b) - w[:, 1] * np.sin(b)) / amplitude
        slope_end = (w[:, 0] * np.cos(c) - w[:, 1] * np.sin(c)) / amplitude
        slopes = np.stack([slope_start, slope_end], axis=1).ravel()   # s_0, e_0, s_1, e_1, ...
        signs = np.where(slopes > ANGLE_TOL, 1, np.where(slopes < -ANGLE_TOL, -1, 0))
        where = np.flatnonzero(signs)
        if len(where) == 0:
            raise InputError('the polygon has a constant diameter function; it cannot be '
                             'oriented by squeezing (rao.md 1.5)')
        here, after = where, np.roll(where, -1)
        change = signs[here] != signs[after]
        falling = change & (signs[here] > 0)
        rising = change & (signs[here] < 0)
        # A rise (min) happens at the first breakpoint after a negative slope: that is the start
        # of the next piece (entry i odd: i + 1; entry i even: the piece itself falls, so i + 2).
        rise_from = here[rising]
        min_piece = ((rise_from + np.where(rise_from % 2 == 1, 1, 2)) // 2) % len(b)
        self._is_minimum = np.zeros(len(b), dtype=bool)
        self._is_minimum[min_piece] = True
        self._minima = b[self._is_minimum]
        # A fall (max) happens inside the piece of the last positive slope, at the sinusoid's top.
        k = here[falling] // 2
        mid = 0.5 * (b[k] + c[k])
        top = mid + wrap_signed(np.arctan2(w[k, 0], w[k, 1]) - mid)
        self._maxima = np.sort(wrap(np.clip(top, b[k], c[k]), HALF_TURN))


def _transition_orientations(edges: np.ndarray) -> np.ndarray:
    """Sorted distinct phi in [0, pi) at which some edge is flush: phi = -gamma (mod pi)."""
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    phi = np.sort(wrap(-gamma, HALF_TURN))
    phi = np.where(phi > HALF_TURN - ANGLE_TOL, 0.0, phi)   # pi (mod pi) is 0 (rao.md 8)
    phi = np.sort(phi)
    fresh = np.concatenate([[True], np.diff(phi) > ANGLE_TOL])
    return phi[fresh]


def _antipodal_pairs(v: np.ndarray, edges: np.ndarray, breakpoints: np.ndarray) -> np.ndarray:
    """(top, bottom) vertex indices on each piece, by binary search of the normal angles.

    Vertex i maximises u.v for directions alpha in its normal cone [nu_{i-1}, nu_i], where
    nu_i = gamma_i - pi/2 is edge i's outward normal angle (increasing for a CCW polygon).
    u(phi) = (sin phi, cos phi) has direction angle alpha = pi/2 - phi.
    """
    n = len(v)
    gamma = np.arctan2(edges[:, 1], edges[:, 0])
    turn = wrap(np.roll(gamma, -1) - gamma)                     # exterior angle at vertex i+1
    normal = gamma[0] - 0.5 * math.pi + np.concatenate([[0.0], np.cumsum(turn[:-1])])
    ends = np.append(breakpoints[1:], breakpoints[0] + HALF_TURN)
    alpha = 0.5 * math.pi - 0.5 * (breakpoints + ends)

    def support(direction: np.ndarray) -> np.ndarray:
        unwrapped = normal[0] + wrap(direction - normal[0])
        return np.searchsorted(normal, unwrapped, side='right') % n

    return np.stack([support(alpha), support(alpha + math.pi)], axis=1)
