"""Algorithm A': the shortest plan from any step-ramp transfer function (Rao 1993, Sec. 3.2).

Algorithm A (Goldberg 1993; ``planning.orient``) with one change: an *interval* [b, c) needs only
one end at a piece boundary, the other may lie inside a ramp.  Phi_1 is the widest step; then
Phi_{i+1} is the widest interval whose image is narrower than Phi_i (|Gamma(Phi)| < |Phi_i|,
widths at most the period T), until |Phi_N| = T.  The plan comes from the intervals by Eq. 3.1
(``orient.plan_from_intervals``, shared with Algorithm A), is complete (Thm 13) and the shortest
(Thm 14).  N is not bounded by the number of pieces (Thm 12): a single step of width 2z beside a
ramp grows each interval by z, N ~ (pi - 2z) / z.

Two implementations of the iteration (Thm 11):

* **box placement**, O(n) per iteration: a square of side |Phi_i| - slack is set with its
  bottom-left corner on the graph of F at every piece's left end (the widest interval to the
  right whose image fits), and with its top-right corner at every piece's right end (the widest
  to the left).  Where the box's edge crosses a ramp the interval ends at the crossing.
* **measure space**, O(n^2 log n) once, then O(log n) per iteration: every fixed interval (both
  ends at piece boundaries) is a point (|Phi|, |Gamma(Phi)|), every variable interval (one end
  sliding through a ramp) a slope-1 segment; their envelope E(y) = the widest interval with
  image at most y is built by sorting and a sweep, and each iteration reads E(|Phi_i| - slack).

``method='auto'`` runs the box method for about 2 n log n iterations and then switches to the
measure space (Thm 11: O(min(N n, N + n^2 log n))).  On a polygon (no ramps) the box method is
exactly Algorithm A: the same candidates, the same ties (``ANGLE_TOL``, the earliest start
wins), so the same plan.
"""

import heapq
import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap, wrap_float
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.orient import (apply_plan, checked_angle_tolerance, OrientationPlan,
                                            plan_from_intervals, STRICT_SLACK)
from orienter_nodes.planning.step_ramp import StepRampFunction

METHODS = ('auto', 'box', 'measure')

MAX_STAGES = 100_000
"""Default bound on the plan length N: N is unbounded in the number of pieces (Thm 12), so a
part whose narrowest step is tiny against its ramps is refused rather than planned for ever."""

MAX_MEASURE_OBJECTS = 4_000_000
"""Largest number of measure-space objects (fixed and variable intervals) built; beyond it
``auto`` keeps the box method and ``measure`` is refused (memory is linear in the objects)."""

__all__ = ['METHODS', 'algorithm_a_prime', 'apply_plan', 'plan_from_stages', 'plan_step_ramp',
           'Stage']

Stage = tuple[float, float, float, float]
"""(start, end, image start, image end) of one interval Phi and its image, lifted (rad)."""


def plan_step_ramp(fn: StepRampFunction, *, diameter=None, method: str = 'auto',
                   angle_tolerance: float = 0.0) -> OrientationPlan:
    """The shortest plan for transfer function ``fn`` as an ``OrientationPlan``.

    ``diameter`` (callable, optional) gives ``final_width`` at the final orientation (NaN
    without it).  A function without steps (constant width) is always oriented: the plan has
    no actions, no final orientations and period 0 (Rao 1993, Sec. 3.2, footnote).  Raises
    ``InputError`` for an unknown method, a bad tolerance or a tolerance no plan absorbs.
    """
    tol = checked_angle_tolerance(angle_tolerance)
    if not fn.has_steps:
        width = float(diameter(0.0)) if diameter is not None else math.nan
        return OrientationPlan(gripper_angles=(), final_orientations=(), period=0.0,
                               final_width=width, margins=(), intervals=(), images=(),
                               angle_tolerance=tol)
    stages = algorithm_a_prime(fn, method=method, angle_tolerance=tol)
    if stages is None:
        raise InputError(f'no plan absorbs an angle tolerance of {tol:.6g} rad '
                         f'({math.degrees(tol):.4g} deg) for this part')
    return plan_from_stages(stages, fn.period, diameter, tol)


def plan_from_stages(stages: list[Stage], period: float, diameter, tol: float
                     ) -> OrientationPlan:
    """The ``OrientationPlan`` of stages Phi_1..Phi_N by Eq. 3.1: the final orientation is the
    value of Phi_1, ``final_width`` d there (NaN without ``diameter``)."""
    final = wrap_float(stages[0][2])
    width = float(diameter(final)) if diameter is not None else math.nan
    return plan_from_intervals([(s[0], s[1]) for s in stages], [(s[2], s[3]) for s in stages],
                               period, final, width, tol)


def algorithm_a_prime(fn: StepRampFunction, *, method: str = 'auto',
                      angle_tolerance: float = 0.0, switch_after: int | None = None,
                      max_stages: int = MAX_STAGES):
    """Stages Phi_1..Phi_N of Algorithm A' (list of ``Stage``), or None when the tolerance
    blocks every plan.  ``switch_after``: box iterations before ``auto`` switches to the
    measure space (default about 2 n log2 n, n pieces per turn).  Raises ``InputError`` when
    the plan would be longer than ``max_stages`` or the measure space too large."""
    if method not in METHODS:
        raise InputError(f'unknown method {method!r}; use one of {", ".join(METHODS)}')
    if not fn.has_steps:
        raise InputError('the transfer function has no step: the part is always oriented')
    pieces = _Pieces(fn)
    need = max(2.0 * angle_tolerance, STRICT_SLACK)
    n = len(fn.starts)
    if switch_after is None:
        switch_after = math.ceil(2 * n * math.log2(n + 1))
    objects = 3 * n * pieces.per_period
    if method == 'measure' and objects > MAX_MEASURE_OBJECTS:
        raise InputError(f'the measure space of {n} pieces would hold about {objects} '
                         f'intervals; at most {MAX_MEASURE_OBJECTS} are built: use the box '
                         "method ('box' or 'auto')")
    use_box = method != 'measure'
    space = None if use_box else _MeasureSpace(pieces)
    stages = [pieces.widest_step()]
    width = stages[0][1] - stages[0][0]
    period = fn.period
    while width < period - ANGLE_TOL:
        if width < need:
            return None
        if len(stages) >= max_stages:
            raise InputError(f'the plan needs more than {max_stages} actions (Rao 1993, '
                             'Thm 12: a step far narrower than the ramps beside it); the part '
                             'is too close to one of constant width to orient')
        if (use_box and method == 'auto' and len(stages) > switch_after
                and objects <= MAX_MEASURE_OBJECTS):
            use_box = False
            space = _MeasureSpace(pieces)
        stage = pieces.box_step(width - need) if use_box else space.step(width - need)
        if stage is None or stage[1] - stage[0] <= width + ANGLE_TOL:
            return None
        stages.append(stage)
        width = stage[1] - stage[0]
    return stages


def _two_turns(a: np.ndarray) -> np.ndarray:
    """``a`` followed by ``a`` one turn later."""
    return np.concatenate((a, a + TWO_PI))


class _Pieces:
    """The pieces over two turns (index k + n is piece k one turn later), lifted."""

    def __init__(self, fn: StepRampFunction):
        self.fn = fn
        self.n = n = len(fn.starts)
        self.period = fn.period
        self.per_period = fn.pieces_per_period()
        self.starts, self.ends = _two_turns(fn.starts), _two_turns(fn.ends)
        self.ramp = np.concatenate((fn.ramp, fn.ramp))
        self.low, self.high = _two_turns(fn.low), _two_turns(fn.high)

    def widest_step(self) -> Stage:
        """Phi_1: the widest step (ties within ``ANGLE_TOL``: the first)."""
        widths = np.where(self.fn.ramp, -1.0, self.fn.ends - self.fn.starts)
        k = int(np.argmax(widths >= widths.max() - ANGLE_TOL))
        v = float(self.fn.values[k])
        return float(self.fn.starts[k]), float(self.fn.ends[k]), v, v

    def box_step(self, reach: float) -> Stage | None:
        """The widest interval with image at most ``reach``, over all bottom-left and
        top-right box placements (Rao 1993, Thm 11, the box-placement implementation).

        Interval ends and image ends are taken from the piece arrays wherever they are piece
        boundaries (no round-off moves them off a step), and from the box's edge where it
        crosses a ramp.
        """
        n, period = self.n, self.period
        s, e, ramp, low, high = self.starts, self.ends, self.ramp, self.low, self.high
        # Bottom-left corner at (s_i, F(s_i)): the last piece whose lowest value fits.
        level = low[:n] + reach
        j = np.searchsorted(low, level, side='right') - 1
        crossing = ramp[j] & (level < e[j])
        bl_end = np.where(crossing, level, e[j])
        bl_image = np.where(crossing, level, high[j])
        # Top-right corner at (e_j, F(e_j-)), e_j one turn on: the first piece that reaches.
        level = high[n:] - reach
        i = np.searchsorted(high, level, side='left')
        crossing = ramp[i] & (level > s[i])
        tr_start = np.where(crossing, level, s[i])
        tr_image = np.where(crossing, level, low[i])
        starts = np.concatenate((s[:n], tr_start))
        ends = np.concatenate((bl_end, e[n:]))
        widths = np.minimum(ends - starts, period)
        best = widths.max()
        tied = np.flatnonzero(widths >= best - ANGLE_TOL)
        order = np.lexsort((tied, wrap(starts[tied])))          # earliest start, BL first
        k = int(tied[order[0]])
        if k < n:
            lo, image_lo = float(s[k]), float(low[k])
            hi, image_hi = float(bl_end[k]), float(bl_image[k])
        else:
            jl, il = k - n, int(i[k - n])
            lo, image_lo = float(tr_start[jl]), float(tr_image[jl])
            hi, image_hi = float(e[n + jl]), float(high[n + jl])
            if il >= n:                                 # the whole interval one turn back
                hi, image_hi = float(e[jl]), float(high[jl])
                lo, image_lo = ((float(s[il - n]), float(low[il - n])) if lo == s[il]
                                else (lo - TWO_PI, image_lo - TWO_PI))
        return self.capped(lo, hi, image_lo, image_hi)

    def capped(self, lo: float, hi: float, image_lo: float, image_hi: float) -> Stage:
        """The stage, at most one period wide (the right end pulled in if needed)."""
        if hi - lo > self.period:
            hi = lo + self.period
            image_hi = float(self.fn.lifted_before(hi))
        return lo, hi, image_lo, image_hi


class _MeasureSpace:
    """The envelope of all intervals in measure space (Rao 1993, Thm 11, the measure-space
    implementation, Fig. 3.7): E(y) = the widest interval whose image is at most y.

    Points (fixed intervals, and the far ends of variable ones) give a staircase, the running
    maximum of width by image; the slope-1 segments of variable intervals add y + (width -
    image) over their image range, the largest such offset per gap found by a sweep.
    """

    def __init__(self, pieces: _Pieces):
        self.pieces = pieces
        n, m, period = pieces.n, pieces.per_period, pieces.period
        s, e, ramp, low, high = (pieces.starts, pieces.ends, pieces.ramp, pieces.low,
                                 pieces.high)
        i = np.repeat(np.arange(n), m)
        j = i + np.tile(np.arange(m), n)
        ok = e[j] - s[i] <= period + ANGLE_TOL
        i, j = i[ok], j[ok]
        # Fixed intervals [s_i, e_j): points (width, image).
        point_a = e[j] - s[i]
        point_b = high[j] - low[i]
        point_lo, point_hi = s[i], e[j]
        # Variable intervals, left end s_i, right end in ramp k = j (j >= i).
        bl = ramp[j]
        bl_i, bl_k = i[bl], j[bl]
        # Variable intervals, left end in ramp k = i, right end e_j (j >= k).
        tr = ramp[i]
        tr_k, tr_j = i[tr], j[tr]
        # Segments: start point (a0, b0), length c, and how a point on it maps to an interval.
        seg_a0 = np.concatenate((s[bl_k] - s[bl_i], e[tr_j] - e[tr_k]))
        seg_b0 = np.concatenate((s[bl_k] - low[bl_i], high[tr_j] - e[tr_k]))
        seg_c = np.concatenate((e[bl_k] - s[bl_k], e[tr_k] - s[tr_k]))
        seg_c = np.maximum(np.minimum(seg_c, period - seg_a0), 0.0)     # widths up to T
        self.seg_kind = np.concatenate((np.zeros(len(bl_k), int), np.ones(len(tr_k), int)))
        self.seg_anchor = np.concatenate((s[bl_i], e[tr_j]))       # the fixed end
        self.seg_anchor_image = np.concatenate((low[bl_i], high[tr_j]))
        self.seg_base = np.concatenate((s[bl_k], e[tr_k]))         # where the sliding end starts
        # All points: fixed intervals and the far ends of the segments.
        a = np.concatenate((point_a, seg_a0 + seg_c))
        b = np.concatenate((point_b, seg_b0 + seg_c))
        self._fixed = (point_lo, point_hi, low[i], high[j])
        self._n_fixed = len(point_a)
        self.seg_a0, self.seg_b0, self.seg_c = seg_a0, seg_b0, seg_c
        ys = np.unique(np.concatenate((b, seg_b0, seg_b0 + seg_c)))
        self.ys = ys
        order = np.argsort(b, kind='stable')
        runmax = np.maximum.accumulate(a[order])
        arg = np.maximum.accumulate(np.where(a[order] >= runmax, np.arange(len(a)), 0))
        count = np.searchsorted(b[order], ys, side='right')
        self.flat = np.where(count > 0, runmax[np.maximum(count - 1, 0)], -np.inf)
        self.flat_id = order[arg[np.maximum(count - 1, 0)]]
        self.diag, self.diag_id = self._diagonals(ys, seg_a0 - seg_b0, seg_b0, seg_b0 + seg_c)

    @staticmethod
    def _diagonals(ys, offset, lo, hi):
        """Per gap [ys[g], ys[g + 1]): the largest offset of a segment covering it, by a sweep."""
        g_lo = np.searchsorted(ys, lo, side='left')
        g_hi = np.searchsorted(ys, hi, side='left')         # the gap starting at hi is out
        best = np.full(len(ys), -np.inf)
        best_id = np.full(len(ys), -1)
        order = np.argsort(g_lo, kind='stable').tolist()
        g_lo, g_hi, offset = g_lo.tolist(), g_hi.tolist(), offset.tolist()
        heap: list[tuple[float, int]] = []
        pos = 0
        for g in range(len(ys)):
            while pos < len(order) and g_lo[order[pos]] <= g:
                k = order[pos]
                heapq.heappush(heap, (-offset[k], k))
                pos += 1
            while heap and g_hi[heap[0][1]] <= g:
                heapq.heappop(heap)
            if heap:
                best[g], best_id[g] = -heap[0][0], heap[0][1]
        return best, best_id

    def step(self, reach: float) -> Stage | None:
        """E(reach) and the interval that attains it."""
        g = int(np.searchsorted(self.ys, reach, side='right')) - 1
        if g < 0:
            return None
        flat, diag = self.flat[g], reach + self.diag[g]
        if flat >= diag - ANGLE_TOL and np.isfinite(flat):
            k = int(self.flat_id[g])
            if k < self._n_fixed:
                return self.pieces.capped(*(float(x[k]) for x in self._fixed))
            k -= self._n_fixed
            return self._segment_stage(k, float(self.seg_c[k]))
        if np.isfinite(diag):
            k = int(self.diag_id[g])
            return self._segment_stage(k, reach - float(self.seg_b0[k]))
        return None

    def _segment_stage(self, k: int, t: float) -> Stage:
        """The interval at distance t along segment k, with its image."""
        t = min(max(t, 0.0), float(self.seg_c[k]))
        anchor, base, anchor_image = (float(self.seg_anchor[k]), float(self.seg_base[k]),
                                      float(self.seg_anchor_image[k]))
        fn = self.pieces.fn
        if self.seg_kind[k] == 0:                   # left end fixed, right end in a ramp
            hi = base + t                           # (at t = 0 the image ends before the ramp)
            return self.pieces.capped(anchor, hi, anchor_image, float(fn.lifted_before(hi)))
        lo = base - t
        if lo >= TWO_PI:                            # a ramp wrapping past 2 pi: a turn back
            lo, anchor, anchor_image = lo - TWO_PI, anchor - TWO_PI, anchor_image - TWO_PI
        return self.pieces.capped(lo, anchor, float(fn.lifted(lo)), anchor_image)
