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
Slopes within a tolerance of zero (an edge flush with the opposite vertex projecting exactly onto
its end, e.g. a leg of a right triangle: 'unilaterally unstable', Rao 1993, Sec. 1.4.4) count as
neither sign, and the extrema are read off the sign changes of the cyclic slope sequence, so
minima and maxima always alternate.

Outlines known only to a length tolerance (``length_tol``, m; docs/conventions.md, 'Tolerances')
are handled here, in one place, so that every user of d (squeeze function, plans, recognition,
two-axis poses) sees the same structure for a part and any rotated, translated or rounded copy:

* the direction of edge i is known to nu_i = length_tol / L_i (``direction_tolerances``, at
  most ``DIRECTION_TOL_MAX``), so two flush orientations closer than nu_a + nu_b are one
  breakpoint (edges parallel in the drawing stay parallel after rounding);
* the normalised slope of d at a breakpoint is the sine of the angle between the breakpoint and
  the piece's chord direction, so it counts as zero within the breakpoint's tolerance plus
  length_tol / |w|.  A maximum lies at its sinusoid's top, whose distance x from the breakpoint
  has |sin x| = |slope|: so an adjacent minimum-maximum pair closer than the tolerance is never
  created, the pair is read as one kink, and minima and maxima still alternate (no sliver steps).

With ``length_tol = 0`` every tolerance is ``ANGLE_TOL``: outlines exact to float64.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap, wrap_signed
from orienter_nodes.geometry.tolerances import ANGLE_TOL, direction_tolerances

HALF_TURN = math.pi


class DiameterFunction:
    """d(phi) of a convex polygon, exact, period pi (Rao 1993, Sec. 1.4.1; Cauchy: integral =
    perimeter).

    Attributes (all over one period [0, pi)):

    * ``breakpoints``: (Z,) sorted transition orientations; piece k is [b_k, b_{k+1}), the last
      one wrapping to b_0 + pi.
    * ``breakpoint_tol``: (Z,) how far (rad) the flush orientations merged into each breakpoint
      may lie from it, their direction tolerance included.
    * ``pairs``: (Z, 2) hull-vertex indices (top, bottom) in contact on each piece.
    * ``chords``: (Z, 2) w = v_top - v_bottom, so d(phi) = w_x sin phi + w_y cos phi on the piece.
    * ``perimeter``: the hull's perimeter; ``length_tol``: the length tolerance (m) it was built
      with.
    """

    def __init__(self, hull: np.ndarray, *, length_tol: float = 0.0):
        """Build from a convex hull given counter-clockwise (``convex_hull``'s output).

        ``length_tol`` (m, >= 0): how far the outline's points may be from the drawing's (CAD
        precision, float32 rounding); 0 for an outline exact to float64.
        """
        v = np.asarray(hull, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise InputError('a diameter function needs a convex polygon of at least 3 vertices '
                             f'as an (n, 2) array; got shape {v.shape}')
        self.hull = v
        self.length_tol = float(length_tol)
        edges = np.concatenate((v[1:], v[:1])) - v                  # edge i: v_{i+1} - v_i
        ex, ey = edges[:, 0], edges[:, 1]
        lengths = np.hypot(ex, ey)
        self.perimeter = float(lengths.sum())
        gamma = np.arctan2(ey, ex)                                  # edge directions, once
        self.breakpoints, self.breakpoint_tol = transition_orientations(
            gamma, direction_tolerances(self.length_tol, lengths))[:2]
        if len(self.breakpoints) < 2:
            raise InputError(f'the part is too small for the length tolerance {length_tol:g} m: '
                             'all its edges are parallel within it')
        self._piece_ends = np.concatenate((self.breakpoints[1:],
                                           self.breakpoints[:1] + HALF_TURN))
        self.pairs = _antipodal_pairs(gamma, self.breakpoints, self._piece_ends)
        self.chords = v[self.pairs[:, 0]] - v[self.pairs[:, 1]]
        self._classify_extrema()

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

    def extremum_tolerances(self) -> tuple[np.ndarray, np.ndarray]:
        """(tolerance of each minimum, of each maximum), rad, aligned with ``minima()`` and
        ``maxima()``: how far the rounding the length tolerance allows may move each of them."""
        return self._minimum_tol.copy(), self._maximum_tol.copy()

    def _classify_extrema(self) -> None:
        """Minima, maxima and kinks from the signs of d' at both ends of every piece."""
        b, c, w = self.breakpoints, self._piece_ends, self.chords
        z = len(b)
        wx, wy = w[:, 0], w[:, 1]
        amplitude = np.hypot(wx, wy)
        chord_tol = direction_tolerances(self.length_tol, amplitude)
        # c is b shifted by one piece (its last entry b_0 + pi), so one cos and one sin of
        # [b_0, ..., b_{Z-1}, b_0 + pi] give both ends of every piece.
        ends = np.concatenate((b, c[-1:]))
        cos_e, sin_e = np.cos(ends), np.sin(ends)
        slopes = np.empty(2 * z)                                    # s_0, e_0, s_1, e_1, ...
        slopes[0::2] = (wx * cos_e[:-1] - wy * sin_e[:-1]) / amplitude
        slopes[1::2] = (wx * cos_e[1:] - wy * sin_e[1:]) / amplitude
        bp_tol = self.breakpoint_tol
        zero_band = np.empty(2 * z)
        np.add(bp_tol, chord_tol, out=zero_band[0::2])
        np.add(np.concatenate((bp_tol[1:], bp_tol[:1])), chord_tol, out=zero_band[1::2])
        np.maximum(zero_band, ANGLE_TOL, out=zero_band)
        where = np.flatnonzero((slopes > zero_band) | (slopes < -zero_band))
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
        self._minimum_tol = bp_tol[self._is_minimum]
        # A fall (max) happens inside the piece of the last positive slope, at the sinusoid's top.
        k = where[change & positive] // 2
        lo, hi = b[k], c[k]
        mid = 0.5 * (lo + hi)
        top = mid + wrap_signed(np.arctan2(wx[k], wy[k]) - mid)
        maxima = wrap(np.minimum(np.maximum(top, lo), hi), HALF_TURN)
        order = np.argsort(maxima)
        self._maxima = maxima[order]
        self._maximum_tol = chord_tol[k][order]


def transition_orientations(gamma: np.ndarray, direction_tol: np.ndarray):
    """Distinct phi in [0, pi) at which some edge is flush (phi = -gamma mod pi), merged within
    the edges' direction tolerances.

    ``gamma`` holds the edge directions (rad) and ``direction_tol`` their tolerances (rad, 0 for
    exact edges).  In sorted order each breakpoint is represented by its first flush
    orientation r, and the next one x joins it while x is within max(ANGLE_TOL, nu_w + nu_x) of
    its predecessor w and within max(ANGLE_TOL, nu_r + nu_x) of r: every member lies within
    tolerance of the representative, so no chain of close orientations merges distinct
    directions.  The last breakpoint joins the first across pi = 0 when all its members lie
    within tolerance of the first's representative (+ pi).  Returns (breakpoints, sorted; their
    tolerances: the largest distance + direction tolerance of a member; the breakpoint index of
    each edge).
    """
    phi = np.mod(-gamma, HALF_TURN)
    phi[phi > HALF_TURN - ANGLE_TOL] = 0.0              # pi (mod pi) is 0: wrap's guard
    tol = np.asarray(direction_tol, dtype=np.float64)
    order = np.lexsort((tol, phi))
    phi, tol = phi[order], tol[order]
    # Runs of consecutive orientations within tolerance of each other, vectorised; a run whose
    # members are all within tolerance of its first is one breakpoint (the usual case), any
    # other is split member by member.
    fresh = np.empty(len(phi), dtype=bool)
    fresh[0] = True
    np.greater(phi[1:] - phi[:-1], np.maximum(tol[1:] + tol[:-1], ANGLE_TOL), out=fresh[1:])
    run = np.cumsum(fresh) - 1                          # breakpoint index of each sorted edge
    starts = np.flatnonzero(fresh)
    if len(starts) < len(phi):                          # some run has several members
        first = starts[run]
        loose = np.flatnonzero(phi - phi[first] > np.maximum(tol[first] + tol, ANGLE_TOL))
        if len(loose):
            starts = _split_runs(phi, tol, starts, set(run[loose].tolist()))
            fresh[:] = False
            fresh[starts] = True
            run = np.cumsum(fresh) - 1
    breakpoints = phi[starts]
    distance = phi - breakpoints[run]
    z = len(starts)
    if z > 1:
        tail = slice(starts[-1], None)                  # the last breakpoint's members
        if np.all(breakpoints[0] + HALF_TURN - phi[tail]
                  <= np.maximum(tol[0] + tol[tail], ANGLE_TOL)):
            distance[tail] = breakpoints[0] + HALF_TURN - phi[tail]
            run[tail] = 0
            z -= 1
    breakpoint_tol = np.maximum.reduceat(distance + tol, starts)
    if z < len(starts):                                 # the last run joined the first
        breakpoint_tol = breakpoint_tol[:-1]
        breakpoint_tol[0] = max(breakpoint_tol[0], float(np.max(distance[starts[-1]:]
                                                                + tol[starts[-1]:])))
    edge_breakpoint = np.empty(len(run), dtype=np.intp)
    edge_breakpoint[order] = run
    return breakpoints[:z], breakpoint_tol, edge_breakpoint


def _split_runs(phi, tol, starts, runs: set) -> np.ndarray:
    """``starts`` with the given runs split so that each breakpoint's members lie within
    max(ANGLE_TOL, nu_first + nu_member) of its first member (sequentially, in sorted order)."""
    ends = np.append(starts[1:], len(phi)).tolist()
    flush, tols = phi.tolist(), tol.tolist()
    out = []
    for k, (lo, hi) in enumerate(zip(starts.tolist(), ends)):
        out.append(lo)
        if k not in runs:
            continue
        rep = lo
        for i in range(lo + 1, hi):
            if flush[i] - flush[rep] > max(ANGLE_TOL, tols[rep] + tols[i]):
                out.append(i)
                rep = i
    return np.array(out, dtype=np.intp)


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
