"""The exact diameter function of a convex polygon as piecewise sinusoids (Rao 1993, Sec. 1.4.1).

Convention (docs/conventions.md): phi is the part's orientation relative to the gripper, the
part's vertices in the gripper frame are R(phi) v, and d(phi) is the y-extent of R(phi) v, i.e.
d(phi) = max_i u(phi).v_i - min_i u(phi).v_i with u(phi) = (sin phi, cos phi).  An edge of
direction gamma is flush with the jaws at phi = -gamma (mod pi).

Between consecutive *transition orientations* (breakpoints, where an edge is flush) the contacts
are one antipodal vertex pair (top, bottom) and d(phi) = w.u(phi) = |w| cos(phi - atan2(w_x, w_y))
with w = v_top - v_bottom (Rao 1993, Sec. 1.4.1: d is piecewise sinusoidal).  The pairs are found
by rotating calipers done as a binary search of the polygon's sorted outward-normal angles,
O(n log n) and vectorised.

At a breakpoint the slope of d jumps up by the length of the flush edge(s) (d + d'' is a positive
measure), and inside a piece the slope decreases.  So local minima are breakpoints where the slope
turns from negative to positive, every other breakpoint is a kink, and local maxima lie inside
pieces (Rao 1993, Sec. 2.1.1, Thm 3: MIN is a subset of the breakpoints, MAX avoids them).
Slopes within ``ANGLE_TOL`` of zero (an edge flush with the opposite vertex projecting exactly
onto its end, e.g. a leg of a right triangle: 'unilaterally unstable', Rao 1993, Sec. 1.4.4)
count as neither sign, and the extrema are read off the sign changes of the cyclic slope
sequence, so minima and maxima always alternate.

The edge vectors and directions are computed once and shared by the breakpoints and the antipodal
pairs; hulls of at most ``_SMALL_HULL_VERTICES`` vertices are built by ``diameter_small`` (the
same operations in plain Python, identical results).
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import diameter_small as small
from orienter_nodes.geometry.angles import wrap, wrap_signed
from orienter_nodes.geometry.tolerances import ANGLE_TOL

HALF_TURN = math.pi

_SMALL_HULL_VERTICES = 12
"""Hulls of at most this many vertices are built by ``diameter_small`` (same floats, plain
Python), where numpy's per-call overhead would dominate."""


class DiameterFunction:
    """d(phi) of a convex polygon, exact, period pi (Rao 1993, Sec. 1.4.1; Cauchy: integral =
    perimeter).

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
        edges = np.concatenate((v[1:], v[:1])) - v                  # edge i: v_{i+1} - v_i
        ex, ey = edges[:, 0], edges[:, 1]
        self.perimeter = float(np.hypot(ex, ey).sum())
        gamma = np.arctan2(ey, ex)                                  # edge directions, once
        if len(v) <= _SMALL_HULL_VERTICES and math.isfinite(self.perimeter):
            if self._build_small(v, gamma):
                return
        self.breakpoints = _transition_orientations(gamma)
        self._piece_ends = np.concatenate((self.breakpoints[1:],
                                           self.breakpoints[:1] + HALF_TURN))
        self.pairs = _antipodal_pairs(gamma, self.breakpoints, self._piece_ends)
        self.chords = v[self.pairs[:, 0]] - v[self.pairs[:, 1]]
        self._classify_extrema()

    def _build_small(self, v: np.ndarray, gamma: np.ndarray) -> bool:
        """The same attributes by ``diameter_small`` (plain Python, identical floats).

        Returns False, having set nothing final, when a chord has zero length (then the
        vectorised code decides).
        """
        g = gamma.tolist()
        b = small.transition_orientations(g)
        ends = b[1:] + [b[0] + HALF_TURN]
        pairs = np.array(small.antipodal_pairs(g, b, ends), dtype=np.intp)
        chords = v[pairs[:, 0]] - v[pairs[:, 1]]
        try:
            extrema = small.classify_extrema(b, ends, chords)
        except ValueError:
            raise InputError('the polygon has a constant diameter function; it cannot be '
                             'oriented by squeezing (Rao 1993, Sec. 1.4.3)') from None
        if extrema is None:
            return False
        self.breakpoints, self._piece_ends = np.array(b), np.array(ends)
        self.pairs, self.chords = pairs, chords
        self._is_minimum = np.zeros(len(b), dtype=bool)
        self._is_minimum[extrema[0]] = True
        self._minima = self.breakpoints[self._is_minimum]
        self._maxima = np.array(extrema[1], dtype=np.float64)
        return True

    def __call__(self, phi):
        """d(phi) for a scalar or array of orientations (rad), exact from the pieces."""
        if isinstance(phi, (float, np.float64)):         # one orientation: same operations
            phi = wrap(np.float64(phi), HALF_TURN)
            k = int(np.searchsorted(self.breakpoints, phi, side='right')) - 1
            if k < 0:
                phi = phi + HALF_TURN                   # before b_0: the last piece, wrapped
            wx, wy = self.chords[k]
            return wx * np.sin(phi) + wy * np.cos(phi)
        phi, w = self._piece(phi)
        return (w[..., 0] * np.sin(phi) + w[..., 1] * np.cos(phi))[()]

    def derivative(self, phi):
        """d'(phi) (right derivative at a breakpoint), scalar or array."""
        phi, w = self._piece(phi)
        return (w[..., 0] * np.cos(phi) - w[..., 1] * np.sin(phi))[()]

    def _piece(self, phi):
        """(phi mod pi, moved into its piece [b_k, b_{k+1}), and that piece's chord w), arrays."""
        phi = wrap(np.asarray(phi, dtype=np.float64), HALF_TURN)
        k = np.searchsorted(self.breakpoints, phi, side='right') - 1
        phi = np.where(k < 0, phi + HALF_TURN, phi)     # before b_0: the last piece, wrapped
        return phi, self.chords[k]

    def minima(self) -> np.ndarray:
        """Local minima in [0, pi), sorted: the stable orientations (edge flush, Thm 3)."""
        return self._minima.copy()

    def maxima(self) -> np.ndarray:
        """Local maxima in [0, pi), sorted: the unstable equilibria (vertex-vertex contact)."""
        return self._maxima.copy()

    def kinks(self) -> np.ndarray:
        """Breakpoints in [0, pi) that are not minima (Rao 1993, Sec. 2.1.2: kinks, Lemma 2)."""
        return self.breakpoints[~self._is_minimum].copy()

    def _classify_extrema(self) -> None:
        """Minima, maxima and kinks from the signs of d' at both ends of every piece."""
        b, c, w = self.breakpoints, self._piece_ends, self.chords
        z = len(b)
        wx, wy = w[:, 0], w[:, 1]
        amplitude = np.hypot(wx, wy)
        # c is b shifted by one piece (its last entry b_0 + pi), so one cos and one sin of
        # [b_0, ..., b_{Z-1}, b_0 + pi] give both ends of every piece.
        ends = np.concatenate((b, c[-1:]))
        cos_e, sin_e = np.cos(ends), np.sin(ends)
        slopes = np.empty(2 * z)                                    # s_0, e_0, s_1, e_1, ...
        slopes[0::2] = (wx * cos_e[:-1] - wy * sin_e[:-1]) / amplitude
        slopes[1::2] = (wx * cos_e[1:] - wy * sin_e[1:]) / amplitude
        where = np.flatnonzero((slopes > ANGLE_TOL) | (slopes < -ANGLE_TOL))
        if len(where) == 0:
            raise InputError('the polygon has a constant diameter function; it cannot be '
                             'oriented by squeezing (Rao 1993, Sec. 1.4.3)')
        positive = slopes[where] > 0.0                              # sign of each nonzero slope
        change = positive != np.concatenate((positive[1:], positive[:1]))
        # A rise (min) happens at the first breakpoint after a negative slope: that is the start
        # of the next piece (entry i odd: (i + 1) / 2; entry i even: the piece itself falls, so
        # (i + 2) / 2; both are i // 2 + 1).
        min_piece = (where[change & ~positive] // 2 + 1) % z
        self._is_minimum = np.zeros(z, dtype=bool)
        self._is_minimum[min_piece] = True
        self._minima = b[self._is_minimum]
        # A fall (max) happens inside the piece of the last positive slope, at the sinusoid's top.
        k = where[change & positive] // 2
        lo, hi = b[k], c[k]
        mid = 0.5 * (lo + hi)
        top = mid + wrap_signed(np.arctan2(wx[k], wy[k]) - mid)
        self._maxima = np.sort(wrap(np.minimum(np.maximum(top, lo), hi), HALF_TURN))


def _transition_orientations(gamma: np.ndarray) -> np.ndarray:
    """Sorted distinct phi in [0, pi) at which some edge is flush: phi = -gamma (mod pi).

    ``gamma`` holds the edge directions (rad).
    """
    phi = np.mod(-gamma, HALF_TURN)
    phi[phi > HALF_TURN - ANGLE_TOL] = 0.0              # pi (mod pi) is 0: wrap's guard
    phi.sort()
    fresh = np.empty(len(phi), dtype=bool)
    fresh[0] = True
    np.greater(phi[1:] - phi[:-1], ANGLE_TOL, out=fresh[1:])
    return phi[fresh]


def _antipodal_pairs(gamma: np.ndarray, breakpoints: np.ndarray,
                     ends: np.ndarray) -> np.ndarray:
    """(top, bottom) vertex indices on each piece, by binary search of the normal angles.

    Vertex i maximises u.v for directions alpha in its normal cone [nu_{i-1}, nu_i], where
    nu_i = gamma_i - pi/2 is edge i's outward normal angle (increasing for a CCW polygon).
    u(phi) = (sin phi, cos phi) has direction angle alpha = pi/2 - phi.  ``ends`` are the
    pieces' right ends (breakpoints[1:] and breakpoints[0] + pi).
    """
    n, z = len(gamma), len(breakpoints)
    turn = wrap(np.concatenate((gamma[1:], gamma[:1])) - gamma)  # exterior angle at vertex i+1
    normal = np.empty(n)
    normal[0] = 0.0
    np.cumsum(turn[:-1], out=normal[1:])
    normal = gamma[0] - 0.5 * math.pi + normal
    alpha = 0.5 * math.pi - 0.5 * (breakpoints + ends)
    direction = np.concatenate((alpha, alpha + math.pi))         # tops, then bottoms
    unwrapped = normal[0] + wrap(direction - normal[0])
    support = np.searchsorted(normal, unwrapped, side='right') % n
    pairs = np.empty((z, 2), dtype=support.dtype)
    pairs[:, 0], pairs[:, 1] = support[:z], support[z:]
    return pairs
