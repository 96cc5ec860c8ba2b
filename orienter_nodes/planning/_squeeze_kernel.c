/*
 * _squeeze_kernel: the shortest sensorless squeeze plan of an outline, in one compiled call.
 *
 * This is the hot path of the /plan_orientation service (orienter_nodes.planning.fast_plan).
 * It is the reference Python pipeline, step for step and with the same tolerances:
 *
 *   convex_hull          geometry/hull.py (monotone chain in passes, then the simplification
 *                        passes; a part acts as its hull: Rao 1993, Sec. 1.4, assumption 2)
 *   DiameterFunction     geometry/diameter.py (breakpoints merged within the edges' direction
 *                        tolerances, antipodal pairs, extrema with the slopes' zero band;
 *                        Rao 1993, Sec. 1.4.1 and Sec. 2.1.1, Thm 3: minima are breakpoints,
 *                        maxima lie inside pieces)
 *   SqueezeFunction      planning/squeeze.py (steps of Gamma, Rao 1993, Sec. 1.4.1, Thm 1; the
 *                        period read off the step sequence, never by sampling: Rao 1993, Ch. 3
 *                        intro; then the steps made exactly periodic)
 *   _algorithm_a         planning/orient.py (Goldberg 1993, Algorithm A; Rao 1993, Sec. 3.1.1)
 *   _recover_plan        planning/orient.py (gripper angles by Rao 1993, Eq. 3.1, margins, final
 *                        width)
 *
 * Every comparison against a tolerance is the reference's, with the same length tolerance
 * (tolerances.covering_length_tol of the caller's length_tol and coordinate rounding).  The
 * arithmetic is the same IEEE double arithmetic in the same order; only the transcendental
 * functions (atan2, sin, cos, hypot) come from libm instead of numpy, which can differ in the
 * last bit, so the results agree with the reference to round-off (test/test_fast_plan.py checks
 * this on random, symmetric, rotated and rounded, and near-degenerate parts).
 *
 * The kernel only takes the happy path.  It returns None, and the caller runs the reference
 * pipeline (which words the error or handles the case), whenever the input is not plainly fine:
 * a non-finite coordinate, fewer than 3 distinct points, a degenerate hull, too many hull
 * vertices, a hull thinner than min_width, a constant diameter function, edges all parallel within the length tolerance, a
 * zero-length chord, or an angle tolerance no plan absorbs.
 */

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Tolerances: geometry/tolerances.py and planning/orient.py (STRICT_SLACK = ANGLE_TOL). */
#define ANGLE_TOL 1e-9
#define LENGTH_RTOL 1e-9
#define COLLINEAR_RTOL 1e-13
#define AREA_RTOL 1e-9
#define ROUNDING_LENGTH_FACTOR 4.0
#define DIRECTION_TOL_MAX 1e-3
#define MAX_VECTOR_PASSES 48 /* hull.py _MAX_VECTOR_PASSES */

static const double HALF_TURN = 3.14159265358979323846;
static const double TWO_PI = 2.0 * 3.14159265358979323846;

typedef struct {
    double x, y;
    Py_ssize_t index; /* input position: makes the sort stable, as Python's and numpy's */
} Point;

/* ---------------------------------------------------------------- angles (geometry/angles.py) */

/* a mod b with the sign of b: Python's float % and numpy's np.mod (fmod, then adjusted). */
static double mod_floor(double a, double b)
{
    double m = fmod(a, b);
    if (m != 0.0) {
        if ((b < 0.0) != (m < 0.0))
            m += b;
    } else {
        m = copysign(0.0, b);
    }
    return m;
}

/* angles.wrap: a mod period in [0, period), guarding round-off at the upper end. */
static double wrap(double a, double period)
{
    double r = mod_floor(a, period);
    return r >= period ? 0.0 : r;
}

/* angles.wrap_signed with period 2 pi: into [-pi, pi). */
static double wrap_signed(double a)
{
    return wrap(a + HALF_TURN, TWO_PI) - HALF_TURN;
}

/* numpy.searchsorted(sorted, x, side='right'): the number of entries <= x. */
static Py_ssize_t count_not_above(const double *sorted, Py_ssize_t n, double x)
{
    Py_ssize_t lo = 0, hi = n;
    while (lo < hi) {
        Py_ssize_t mid = lo + (hi - lo) / 2;
        if (sorted[mid] <= x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ------------------------------------------------------------------- hull (geometry/hull*.py) */

static int compare_points(const void *a, const void *b)
{
    const Point *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    if (p->y != q->y)
        return p->y < q->y ? -1 : 1;
    return (p->index > q->index) - (p->index < q->index);
}

/* z of (a - o) x (b - o); positive for a left (CCW) turn. */
static double cross(const Point *o, const Point *a, const Point *b)
{
    return (a->x - o->x) * (b->y - o->y) - (a->y - o->y) * (b->x - o->x);
}

/* hull._convex_chain: keep the vertices of an x-monotone chain that turn strictly left,
 * in passes that each drop every other vertex at once, then the sequential loop. In place;
 * returns the new length. */
static Py_ssize_t convex_chain(Point *chain, Py_ssize_t n, double area_tol)
{
    for (int pass = 0; pass < MAX_VECTOR_PASSES; pass++) {
        if (n < 3)
            return n;
        /* Decide every vertex on the chain as it was (the pass reads the old neighbours). */
        Point prev = chain[0];
        Py_ssize_t kept = 1;
        for (Py_ssize_t i = 1; i + 1 < n; i++) {
            Point here = chain[i];
            if (cross(&prev, &here, &chain[i + 1]) > area_tol)
                chain[kept++] = here;
            prev = here;
        }
        if (kept == n - 1)
            return n;
        chain[kept++] = chain[n - 1];
        n = kept;
    }
    Py_ssize_t kept = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        Point p = chain[i];
        while (kept >= 2 && cross(&chain[kept - 2], &chain[kept - 1], &p) <= area_tol)
            kept--;
        chain[kept++] = p;
    }
    return kept;
}

/* hull._simplified: drop repeats of the predecessor, else collinear vertices, in passes.
 * In place; returns the new length (0 when every vertex was dropped). */
static Py_ssize_t simplified(Point *hull, Py_ssize_t n, double area_tol, double length_tol,
                             char *drop)
{
    while (n >= 3) {
        int any = 0, all = 1;
        for (Py_ssize_t i = 0; i < n; i++) {
            const Point *p = &hull[i], *q = &hull[(i + n - 1) % n];
            double dx = p->x - q->x, dy = p->y - q->y;
            drop[i] = fabs(dx) <= length_tol && fabs(dy) <= length_tol &&
                      hypot(dx, dy) <= length_tol;
            any |= drop[i];
            all &= drop[i];
        }
        if (!any) {
            all = 1;
            for (Py_ssize_t i = 0; i < n; i++) {
                drop[i] = cross(&hull[(i + n - 1) % n], &hull[i], &hull[(i + 1) % n]) <=
                          area_tol;
                any |= drop[i];
                all &= drop[i];
            }
            if (!any)
                break;
        }
        if (all)
            return 0;
        Py_ssize_t kept = 0;
        for (Py_ssize_t i = 0; i < n; i++)
            if (!drop[i])
                hull[kept++] = hull[i];
        n = kept;
    }
    return n;
}

/* convex_hull's happy path: the hull CCW from the lexicographically smallest vertex, into
 * ``hull`` (room for 2 m points). Returns its length, or -1 when the reference must decide
 * (fewer than 3 distinct points, zero area). ``pts`` (m points) is sorted in place. */
static Py_ssize_t convex_hull(Point *pts, Py_ssize_t m, Point *hull, Point *upper, char *drop)
{
    double xmin = pts[0].x, xmax = pts[0].x, ymin = pts[0].y, ymax = pts[0].y;
    for (Py_ssize_t i = 1; i < m; i++) {
        xmin = fmin(xmin, pts[i].x), xmax = fmax(xmax, pts[i].x);
        ymin = fmin(ymin, pts[i].y), ymax = fmax(ymax, pts[i].y);
    }
    double scale = hypot(xmax - xmin, ymax - ymin);
    double area_tol = COLLINEAR_RTOL * scale * scale, length_tol = LENGTH_RTOL * scale;

    qsort(pts, (size_t)m, sizeof(Point), compare_points);
    Py_ssize_t distinct = 1;                 /* exact repeats removed, the first of a run kept */
    for (Py_ssize_t i = 1; i < m; i++)
        if (pts[i].x != pts[distinct - 1].x || pts[i].y != pts[distinct - 1].y)
            pts[distinct++] = pts[i];
    if (distinct < 3)
        return -1;

    /* Split by the line from the first to the last point: lower chain, upper chain reversed. */
    const Point first = pts[0], last = pts[distinct - 1];
    double ux = last.x - first.x, uy = last.y - first.y;
    Py_ssize_t nl = 0, nu = 0;
    for (Py_ssize_t i = 0; i < distinct; i++) {
        double side = ux * (pts[i].y - first.y) - uy * (pts[i].x - first.x);
        if (side <= 0.0)
            hull[nl++] = pts[i];
    }
    for (Py_ssize_t i = distinct - 1; i >= 0; i--) {
        double side = ux * (pts[i].y - first.y) - uy * (pts[i].x - first.x);
        if (side >= 0.0)
            upper[nu++] = pts[i];
    }
    nl = convex_chain(hull, nl, area_tol);
    nu = convex_chain(upper, nu, area_tol);
    Py_ssize_t n = nl - 1;                   /* lower[:-1] + upper[:-1] */
    memmove(hull + n, upper, (size_t)(nu - 1) * sizeof(Point));
    n += nu - 1;
    n = simplified(hull, n, area_tol, length_tol, drop);
    if (n < 3)
        return -1;
    double dot_xy = 0.0, dot_yx = 0.0;       /* hull.polygon_area, shoelace */
    for (Py_ssize_t i = 0; i < n; i++) {
        dot_xy += hull[i].x * hull[(i + 1) % n].y;
        dot_yx += hull[i].y * hull[(i + 1) % n].x;
    }
    if (0.5 * (dot_xy - dot_yx) <= AREA_RTOL * scale * scale)
        return -1;
    return n;
}

/* hull.minimum_width: the smallest, over the edges, of the farthest vertex's distance from the
 * edge's line, by rotating calipers (the farthest vertex moves forward with the edge). A vertex
 * the walk stops short of can only make the width smaller, so an input near the limit is
 * declined and the reference decides. */
static double minimum_width(const Point *v, Py_ssize_t n)
{
    double best = INFINITY;
    Py_ssize_t j = 1;
    for (Py_ssize_t i = 0; i < n; i++) {
        const Point *a = &v[i], *b = &v[(i + 1) % n];
        double ex = b->x - a->x, ey = b->y - a->y;
        double height = ex * (v[j].y - a->y) - ey * (v[j].x - a->x);
        for (Py_ssize_t steps = 0; steps < n; steps++) {
            Py_ssize_t k = (j + 1) % n;
            double next = ex * (v[k].y - a->y) - ey * (v[k].x - a->x);
            if (next < height)
                break;
            j = k, height = next;
        }
        best = fmin(best, height / hypot(ex, ey));
    }
    return best;
}

/* ------------------------------------------------------------ the plan: work arrays and steps */

typedef struct {
    double length_tol; /* m, as covering_length_tol gives it; 0 for exact outlines */
    /* diameter function over [0, pi): z pieces */
    Py_ssize_t z;
    double *breakpoints, *breakpoint_tol, *piece_ends, *wx, *wy, *chord_tol;
    /* extrema: m minima and m maxima with their tolerances */
    double *minima, *minimum_tol, *maxima, *maximum_tol;
    /* steps of Gamma over [0, 2 pi): count = 2 m */
    Py_ssize_t count;
    double *starts, *fixed, *ends; /* fixed and ends unwrapped */
    double period;
} Squeeze;

typedef struct {
    double phi, tol; /* a flush orientation and the direction tolerance of its edge */
} Flush;

/* numpy.lexsort((tol, phi)): by phi, then by tol. */
static int compare_flush(const void *a, const void *b)
{
    const Flush *p = a, *q = b;
    if (p->phi != q->phi)
        return p->phi < q->phi ? -1 : 1;
    return (p->tol > q->tol) - (p->tol < q->tol);
}

/* tolerances.direction_tolerances of one length: length_tol / length, at most
 * DIRECTION_TOL_MAX; 0 for exact outlines. */
static double direction_tol(double length_tol, double length)
{
    return length_tol > 0.0 ? fmin(length_tol / length, DIRECTION_TOL_MAX) : 0.0;
}

/* diameter.transition_orientations: the flush orientations merged within their edges' direction
 * tolerances (each member within tolerance of its predecessor and of its breakpoint's first)
 * into s->breakpoints, with their tolerances. ``flush`` holds the n orientations and is sorted
 * in place. Returns the number of breakpoints. */
static Py_ssize_t transition_orientations(Flush *flush, Py_ssize_t n, Squeeze *s, double *spread,
                                          Py_ssize_t *run)
{
    qsort(flush, (size_t)n, sizeof(Flush), compare_flush);
    Py_ssize_t z = 1, first = 0;
    s->breakpoints[0] = flush[0].phi;
    run[0] = 0;
    for (Py_ssize_t i = 1; i < n; i++) {
        if (flush[i].phi - flush[i - 1].phi > fmax(flush[i].tol + flush[i - 1].tol, ANGLE_TOL) ||
            flush[i].phi - flush[first].phi > fmax(flush[first].tol + flush[i].tol, ANGLE_TOL)) {
            first = i;
            s->breakpoints[z++] = flush[i].phi;
        }
        run[i] = z - 1;
    }
    for (Py_ssize_t i = 0; i < n; i++)
        spread[i] = flush[i].phi - s->breakpoints[run[i]];
    int tail_joins = z > 1;             /* the last breakpoint joins the first across pi = 0 */
    for (Py_ssize_t i = 0; i < n && tail_joins; i++)
        if (run[i] == z - 1)
            tail_joins = s->breakpoints[0] + HALF_TURN - flush[i].phi <=
                         fmax(flush[0].tol + flush[i].tol, ANGLE_TOL);
    if (tail_joins) {
        for (Py_ssize_t i = 0; i < n; i++)
            if (run[i] == z - 1) {
                spread[i] = s->breakpoints[0] + HALF_TURN - flush[i].phi;
                run[i] = 0;
            }
        z--;
    }
    for (Py_ssize_t k = 0; k < z; k++)
        s->breakpoint_tol[k] = 0.0;
    for (Py_ssize_t i = 0; i < n; i++)
        s->breakpoint_tol[run[i]] = fmax(s->breakpoint_tol[run[i]], spread[i] + flush[i].tol);
    return z;
}

static int compare_extrema(const void *a, const void *b)
{
    return compare_doubles(a, b);   /* (value, tolerance) pairs, by value */
}

/* One sign change of d' after slope entry ``index`` (2 k + e: end e of piece k): a minimum
 * flag at the breakpoint after it, or the maximum of piece k (the sinusoid's top, clamped to the
 * piece) with its tolerance, as in diameter._classify_extrema. */
static void note_extremum(const Squeeze *s, Py_ssize_t index, int was_positive, char *is_minimum,
                          double *maxima, Py_ssize_t *m_max)
{
    Py_ssize_t k = index / 2;
    if (!was_positive) {
        is_minimum[(k + 1) % s->z] = 1;
        return;
    }
    double lo = s->breakpoints[k], hi = s->piece_ends[k], mid = 0.5 * (lo + hi);
    double top = mid + wrap_signed(atan2(s->wx[k], s->wy[k]) - mid);
    maxima[2 * *m_max] = wrap(fmin(fmax(top, lo), hi), HALF_TURN);
    maxima[2 * *m_max + 1] = s->chord_tol[k];
    (*m_max)++;
}

/* DiameterFunction: breakpoints, antipodal pairs, chords and extrema. ``v`` is the hull (n
 * vertices); ``work`` has room for 5 n doubles and ``flush`` for n orientations.
 * Returns the number of minima m (= number of maxima), or -1 when the reference must decide. */
static Py_ssize_t build_diameter(const Point *v, Py_ssize_t n, Squeeze *s, double *work,
                                 Flush *flush, Py_ssize_t *run)
{
    double *gamma = work, *normal = work + n, *spread = work + 2 * n, *pairs = work + 3 * n;
    for (Py_ssize_t i = 0; i < n; i++) {
        const Point *p = &v[i], *q = &v[(i + 1) % n];
        double dx = q->x - p->x, dy = q->y - p->y;
        gamma[i] = atan2(dy, dx);
        double phi = mod_floor(-gamma[i], HALF_TURN);
        flush[i].phi = phi > HALF_TURN - ANGLE_TOL ? 0.0 : phi;
        flush[i].tol = direction_tol(s->length_tol, hypot(dx, dy));
    }
    Py_ssize_t z = transition_orientations(flush, n, s, spread, run);
    s->z = z;
    if (z < 2)              /* every edge parallel within the tolerance: the reference words it */
        return -1;
    double *b = s->breakpoints, *c = s->piece_ends;
    for (Py_ssize_t k = 0; k + 1 < z; k++)
        c[k] = b[k + 1];
    c[z - 1] = b[0] + HALF_TURN;

    /* outward normal angles, increasing: gamma_0 - pi/2 + cumulative exterior angles */
    double offset = gamma[0] - 0.5 * HALF_TURN, total = 0.0;
    normal[0] = offset + 0.0;
    for (Py_ssize_t i = 0; i + 1 < n; i++) {
        double turn = wrap(gamma[i + 1] - gamma[i], TWO_PI);
        total = i == 0 ? turn : total + turn;
        normal[i + 1] = offset + total;
    }
    double base = normal[0];
    for (Py_ssize_t k = 0; k < z; k++) {
        double alpha = 0.5 * HALF_TURN - 0.5 * (b[k] + c[k]);
        Py_ssize_t top = count_not_above(normal, n, base + wrap(alpha - base, TWO_PI)) % n;
        Py_ssize_t bottom =
            count_not_above(normal, n, base + wrap((alpha + HALF_TURN) - base, TWO_PI)) % n;
        s->wx[k] = v[top].x - v[bottom].x;
        s->wy[k] = v[top].y - v[bottom].y;
    }

    /* extrema from the signs of d' at both ends of every piece (slopes within the breakpoint's
     * tolerance plus the chord's of zero count as neither sign): a change from - to + is a
     * minimum at the next breakpoint, one from + to - a maximum inside the piece of the + slope */
    char *is_minimum = (char *)spread;                /* z <= n flags in n doubles */
    memset(is_minimum, 0, (size_t)z);
    Py_ssize_t nonzero = 0, previous_index = -1, m_max = 0;
    int first_positive = 0, previous_positive = 0;
    for (Py_ssize_t k = 0; k < z; k++) {
        double amplitude = hypot(s->wx[k], s->wy[k]);
        if (amplitude == 0.0)
            return -1;
        s->chord_tol[k] = direction_tol(s->length_tol, amplitude);
    }
    for (Py_ssize_t k = 0; k < z; k++) {
        double amplitude = hypot(s->wx[k], s->wy[k]);
        double at[2] = {b[k], k + 1 < z ? b[k + 1] : c[z - 1]};
        double band[2] = {fmax(s->breakpoint_tol[k] + s->chord_tol[k], ANGLE_TOL),
                          fmax(s->breakpoint_tol[(k + 1) % z] + s->chord_tol[k], ANGLE_TOL)};
        for (int e = 0; e < 2; e++) {
            double slope = (s->wx[k] * cos(at[e]) - s->wy[k] * sin(at[e])) / amplitude;
            if (!(slope > band[e] || slope < -band[e]))
                continue;
            int positive = slope > 0.0;
            if (nonzero == 0)
                first_positive = positive;
            else if (positive != previous_positive)
                note_extremum(s, previous_index, previous_positive, is_minimum, pairs, &m_max);
            previous_index = 2 * k + e, previous_positive = positive;
            nonzero++;
        }
    }
    if (nonzero == 0)
        return -1;                                    /* constant d: the reference words it */
    if (previous_positive != first_positive)          /* the cyclic change, last to first */
        note_extremum(s, previous_index, previous_positive, is_minimum, pairs, &m_max);
    Py_ssize_t m_min = 0;
    for (Py_ssize_t k = 0; k < z; k++)
        if (is_minimum[k]) {
            s->minimum_tol[m_min] = s->breakpoint_tol[k];
            s->minima[m_min++] = b[k];
        }
    qsort(pairs, (size_t)m_max, 2 * sizeof(double), compare_extrema);
    for (Py_ssize_t k = 0; k < m_max; k++)
        s->maxima[k] = pairs[2 * k], s->maximum_tol[k] = pairs[2 * k + 1];
    if (m_min != m_max || m_min == 0)
        return -1;
    return m_min;
}

/* symmetry.smallest_cyclic_shift of the steps' (width, offset of the fixed point), within
 * symmetry_tol plus both rows' tolerances. */
static Py_ssize_t smallest_shift(const Squeeze *s, const double *row_width,
                                 const double *row_offset, double symmetry_tol)
{
    Py_ssize_t count = s->count;
    for (Py_ssize_t t = 1; t < count; t++) {
        if (count % t)
            continue;
        int same = 1;
        for (Py_ssize_t i = 0; i < count && same; i++) {
            Py_ssize_t j = (i + t) % count;
            double wi = s->ends[i] - s->starts[i], wj = s->ends[j] - s->starts[j];
            double oi = s->fixed[i] - s->starts[i], oj = s->fixed[j] - s->starts[j];
            same = fabs(wi - wj) <= symmetry_tol + row_width[i] + row_width[j] &&
                   fabs(oi - oj) <= symmetry_tol + row_offset[i] + row_offset[j];
        }
        if (same)
            return t;
    }
    return count;
}

/* squeeze._periodic: step i + j * shift becomes step i turned by j * period, rows too; starts
 * pushed to 2 pi or beyond wrap to the front. ``scratch`` has room for 4 count doubles. */
static void make_periodic(Squeeze *s, Py_ssize_t shift, double *row_width, double *row_offset,
                          double *scratch)
{
    Py_ssize_t count = s->count, over = 0;
    double period = TWO_PI * (double)shift / (double)count;
    double *starts = scratch, *fixed = scratch + count;
    double *widths = scratch + 2 * count, *offsets = scratch + 3 * count;
    for (Py_ssize_t k = 0; k < count; k++) {
        double turned = (double)(k / shift) * period;
        starts[k] = s->starts[k % shift] + turned;
        fixed[k] = s->fixed[k % shift] + turned;
        widths[k] = row_width[k % shift], offsets[k] = row_offset[k % shift];
        over += starts[k] >= TWO_PI;
    }
    for (Py_ssize_t k = 0; k < count; k++) {
        Py_ssize_t from = (k + count - over) % count;
        s->starts[k] = k < over ? starts[from] - TWO_PI : starts[from];
        s->fixed[k] = k < over ? fixed[from] - TWO_PI : fixed[from];
        row_width[k] = widths[from], row_offset[k] = offsets[from];
    }
    for (Py_ssize_t i = 0; i < count; i++)
        s->ends[i] = i + 1 < count ? s->starts[i + 1] : s->starts[0] + TWO_PI;
}

/* squeeze.SqueezeFunction: the 2 m steps and the exact period. ``lows`` has room for 2 m + 1
 * doubles, ``scratch`` for 14 m. Returns 0, or -1. */
static int build_steps(Squeeze *s, Py_ssize_t m, double *lows, double *scratch,
                       double symmetry_tol)
{
    Py_ssize_t count = 2 * m;
    double *start_tol = scratch, *row_width = scratch + count, *row_offset = scratch + 2 * count;
    s->count = count;
    for (Py_ssize_t i = 0; i < m; i++) {
        s->starts[i] = s->maxima[i];
        s->starts[m + i] = s->maxima[i] + HALF_TURN;
        start_tol[i] = start_tol[m + i] = s->maximum_tol[i];
        lows[i] = s->minima[i];
        lows[m + i] = s->minima[i] + HALF_TURN;
    }
    lows[count] = s->minima[0] + TWO_PI;
    for (Py_ssize_t i = 0; i < count; i++) {
        s->ends[i] = i + 1 < count ? s->starts[i + 1] : s->starts[0] + TWO_PI;
        Py_ssize_t k = count_not_above(lows, count + 1, s->starts[i]);
        if (k > count)
            return -1;
        s->fixed[i] = lows[k];
        /* rows of the step features' tolerances: both ends' maxima; the start and the minimum */
        row_width[i] = s->length_tol > 0.0 ? start_tol[i] + start_tol[(i + 1) % count] : 0.0;
        row_offset[i] = s->length_tol > 0.0 ? start_tol[i] + s->minimum_tol[k % m] : 0.0;
    }
    /* steps periodic within count * ANGLE_TOL leave Algorithm A no first stage */
    double tol = fmax(symmetry_tol, (double)count * ANGLE_TOL);
    Py_ssize_t shift = smallest_shift(s, row_width, row_offset, tol);
    /* T < pi: the steps become copies of the first T, until the shift is the copies' own */
    while (2 * shift < count) {
        make_periodic(s, shift, row_width, row_offset, scratch + 3 * count);
        Py_ssize_t finer = smallest_shift(s, row_width, row_offset, tol);
        if (finer >= shift)
            break;
        shift = finer;
    }
    s->period = TWO_PI * (double)shift / (double)count;
    return 0;
}

/* d(phi) of one orientation: DiameterFunction.__call__. */
static double diameter_at(const Squeeze *s, double phi)
{
    phi = wrap(phi, HALF_TURN);
    Py_ssize_t k = count_not_above(s->breakpoints, s->z, phi) - 1;
    if (k < 0) {
        phi = phi + HALF_TURN;
        k = s->z - 1;
    }
    return s->wx[k] * sin(phi) + s->wy[k] * cos(phi);
}

/* ------------------------------------------------------------------------- Algorithm A, eq. 3.1 */

/* orient._algorithm_a: stages (i, j) into ``stage_i``, ``stage_j``; returns their number, or -1
 * when the tolerance blocks every plan (the reference then words the largest one that works). */
static Py_ssize_t algorithm_a(const Squeeze *s, double tol, double *fixed_ext, double *ends_ext,
                              double *run_width, Py_ssize_t *run_end, Py_ssize_t *stage_i,
                              Py_ssize_t *stage_j, Py_ssize_t max_stages)
{
    Py_ssize_t n = s->count;
    const double *b = s->starts, *a = s->fixed, *c = s->ends;
    for (Py_ssize_t i = 0; i < n; i++) {
        fixed_ext[i] = a[i], fixed_ext[n + i] = a[i] + TWO_PI;
        ends_ext[i] = c[i], ends_ext[n + i] = c[i] + TWO_PI;
    }
    double per = nearbyint((double)n * s->period / TWO_PI);   /* Python's round: half to even */
    Py_ssize_t per_period = per < 1.0 ? 1 : (Py_ssize_t)per;
    double need = fmax(2.0 * tol, ANGLE_TOL);
    double widest = -INFINITY;
    for (Py_ssize_t i = 0; i < n; i++)
        widest = fmax(widest, c[i] - b[i]);
    Py_ssize_t first = 0;                     /* orient._widest: ties within ANGLE_TOL, first */
    while (!(c[first] - b[first] >= widest - ANGLE_TOL))
        first++;
    Py_ssize_t stages = 0;
    stage_i[stages] = first, stage_j[stages] = first, stages++;
    double width = c[first] - b[first];
    while (width < s->period - ANGLE_TOL) {
        if (width < need || stages >= max_stages)
            return -1;
        /* end = searchsorted(fixed_ext, a[i] + reach, 'right') - 1: a[i] + reach does not
         * decrease with i, so one pointer sweeps fixed_ext once per stage */
        double reach = width - need, best_width = -INFINITY;
        Py_ssize_t count = 0;
        for (Py_ssize_t i = 0; i < n; i++) {
            double target = a[i] + reach;
            while (count < 2 * n && fixed_ext[count] <= target)
                count++;
            Py_ssize_t end = count - 1;
            if (end > i + per_period - 1)
                end = i + per_period - 1;
            if (end < 0)
                return -1;
            run_end[i] = end;
            run_width[i] = ends_ext[end] - b[i];
            best_width = fmax(best_width, run_width[i]);
        }
        Py_ssize_t best = 0;                  /* orient._widest: ties within ANGLE_TOL, first */
        while (!(run_width[best] >= best_width - ANGLE_TOL))
            best++;
        if (run_width[best] <= width + ANGLE_TOL)
            return -1;
        stage_i[stages] = best, stage_j[stages] = run_end[best], stages++;
        width = run_width[best];
    }
    return stages;
}

static PyObject *float_tuple(const double *values, Py_ssize_t n)
{
    PyObject *t = PyTuple_New(n);
    if (t == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *f = PyFloat_FromDouble(values[i]);
        if (f == NULL) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, i, f);
    }
    return t;
}

static PyObject *pair_tuple(const double *left, const double *right, Py_ssize_t n)
{
    PyObject *t = PyTuple_New(n);
    if (t == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *pair = Py_BuildValue("(dd)", left[i], right[i]);
        if (pair == NULL) {
            Py_DECREF(t);
            return NULL;
        }
        PyTuple_SET_ITEM(t, i, pair);
    }
    return t;
}

/* orient._recover_plan: the plan as a tuple the Python side turns into an OrientationPlan. */
static PyObject *recover_plan(const Squeeze *s, const double *fixed_ext, const double *ends_ext,
                              const Py_ssize_t *stage_i, const Py_ssize_t *stage_j,
                              Py_ssize_t stages, Py_ssize_t hull_vertices, double *scratch)
{
    double *phi_l = scratch, *phi_r = scratch + stages, *img_l = scratch + 2 * stages;
    double *img_r = scratch + 3 * stages, *betas = scratch + 4 * stages;
    double *margins = scratch + 5 * stages;
    for (Py_ssize_t k = 0; k < stages; k++) {
        phi_l[k] = s->starts[stage_i[k]], phi_r[k] = ends_ext[stage_j[k]];
        img_l[k] = s->fixed[stage_i[k]], img_r[k] = fixed_ext[stage_j[k]];
    }
    Py_ssize_t nb = 0;
    betas[nb++] = 0.0;                           /* beta_N, then beta_{N-1}, ..., beta_1 */
    margins[0] = INFINITY;
    for (Py_ssize_t k = stages - 2; k >= 0; k--) {
        double slack = 0.5 * ((phi_r[k] - phi_l[k]) - (img_r[k + 1] - img_l[k + 1]));
        betas[nb] = img_l[k + 1] - phi_l[k] - slack + betas[nb - 1];
        margins[nb] = slack;
        nb++;
    }
    for (Py_ssize_t k = 0; k < nb; k++)
        betas[k] = wrap(betas[k], TWO_PI);
    double period = s->period;
    Py_ssize_t copies = (Py_ssize_t)nearbyint(TWO_PI / period);
    double final_fixed = s->fixed[stage_i[0]];
    double *finals = PyMem_Malloc((size_t)(copies > 0 ? copies : 1) * sizeof(double));
    if (finals == NULL)
        return PyErr_NoMemory();
    for (Py_ssize_t k = 0; k < copies; k++)
        finals[k] = wrap(final_fixed + period * (double)k, TWO_PI);
    qsort(finals, (size_t)copies, sizeof(double), compare_doubles);
    PyObject *result = Py_BuildValue(
        "(nNNddNNN)", hull_vertices, float_tuple(betas, nb), float_tuple(finals, copies),
        period, diameter_at(s, final_fixed), float_tuple(margins, nb),
        pair_tuple(phi_l, phi_r, stages), pair_tuple(img_l, img_r, stages));
    PyMem_Free(finals);
    return result;
}

/* --------------------------------------------------------------------------- the Python entry */

/* The outline's points; ``magnitude`` gets the largest |x| or |y|. Returns 0, 1 for a
 * non-finite coordinate, -1 for a Python error. */
static int read_points(PyObject *xs, PyObject *ys, Point *pts, Py_ssize_t m, double *magnitude)
{
    double largest = 0.0;
    for (Py_ssize_t i = 0; i < m; i++) {
        double x = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(xs, i));
        double y = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(ys, i));
        if ((x == -1.0 || y == -1.0) && PyErr_Occurred())
            return -1;
        if (!isfinite(x) || !isfinite(y))
            return 1;
        pts[i].x = x, pts[i].y = y, pts[i].index = i;
        largest = fmax(largest, fmax(fabs(x), fabs(y)));
    }
    *magnitude = largest;
    return 0;
}

PyDoc_STRVAR(plan_doc,
"plan(xs, ys, symmetry_tol, angle_tolerance, max_vertices, length_tol=0.0, "
"coordinate_rtol=0.0, min_width=0.0)\n--\n\n"
"The shortest squeeze plan of the outline with coordinates xs, ys (sequences of floats, m),\n"
"as (hull_vertices, gripper_angles, final_orientations, period, final_width, margins,\n"
"intervals, images), the fields of planning.orient.OrientationPlan; or None when the\n"
"reference pipeline must decide (bad or degenerate input, infeasible tolerance).\n"
"length_tol (m) is raised to cover coordinates rounded with relative error coordinate_rtol\n"
"(tolerances.covering_length_tol). A hull whose minimum width is below min_width (m) is\n"
"left to the reference, which refuses it.");

static PyObject *plan(PyObject *self, PyObject *args)
{
    PyObject *xs_in, *ys_in, *result = NULL;
    double symmetry_tol, tol, length_tol = 0.0, coordinate_rtol = 0.0, min_width = 0.0;
    Py_ssize_t max_vertices;
    (void)self;
    if (!PyArg_ParseTuple(args, "OOddn|ddd", &xs_in, &ys_in, &symmetry_tol, &tol, &max_vertices,
                          &length_tol, &coordinate_rtol, &min_width))
        return NULL;
    PyObject *xs = PySequence_Fast(xs_in, "xs must be a sequence of floats");
    if (xs == NULL)
        return NULL;
    PyObject *ys = PySequence_Fast(ys_in, "ys must be a sequence of floats");
    if (ys == NULL) {
        Py_DECREF(xs);
        return NULL;
    }
    Py_ssize_t m = PySequence_Fast_GET_SIZE(xs);
    if (m != PySequence_Fast_GET_SIZE(ys) || m < 3 || !isfinite(tol) || tol < 0.0 ||
        !isfinite(length_tol) || length_tol < 0.0 || !isfinite(coordinate_rtol) ||
        coordinate_rtol < 0.0 || !(min_width >= 0.0)) {
        Py_DECREF(xs), Py_DECREF(ys);
        Py_RETURN_NONE;
    }
    /* Work space, sized by the m input points: a hull has h <= m vertices, d has z <= h
     * pieces and Gamma 2 m' <= 2 z steps; Algorithm A takes at most 2 h - 1 stages (N < 2 n:
     * Rao 1993, Sec. 3.1.1, after Chen and Ierardi), 2 m + 2 leave room (more and the reference
     * decides). */
    Py_ssize_t max_stages = 2 * m + 2;
    Point *pts = PyMem_Malloc((size_t)(4 * m + 3) * sizeof(Point));
    double *d = PyMem_Malloc((size_t)(47 * m + 1) * sizeof(double));
    Py_ssize_t *stage_i = PyMem_Malloc((size_t)(2 * max_stages + 3 * m) * sizeof(Py_ssize_t));
    char *drop = PyMem_Malloc((size_t)(2 * m + 2));
    Flush *flush = PyMem_Malloc((size_t)m * sizeof(Flush));
    if (pts == NULL || d == NULL || stage_i == NULL || drop == NULL || flush == NULL) {
        Py_DECREF(xs), Py_DECREF(ys);
        result = PyErr_NoMemory();
        goto done;
    }
    Point *hull = pts + m, *upper = hull + 2 * m + 2;       /* m, 2 m + 2, m + 1 points */
    Py_ssize_t *stage_j = stage_i + max_stages, *run_end = stage_j + max_stages;  /* 2 m */
    Py_ssize_t *run = run_end + 2 * m;                      /* m */
    double *work = d;                             /* 5 m: gamma, normal, spread, extrema */
    Squeeze s;
    s.breakpoints = d + 5 * m, s.breakpoint_tol = d + 6 * m, s.piece_ends = d + 7 * m;
    s.wx = d + 8 * m, s.wy = d + 9 * m, s.chord_tol = d + 10 * m;
    s.minima = d + 11 * m, s.minimum_tol = d + 12 * m;
    s.maxima = d + 13 * m, s.maximum_tol = d + 14 * m;
    s.starts = d + 15 * m, s.fixed = d + 17 * m, s.ends = d + 19 * m;       /* 2 m each */
    double *fixed_ext = d + 21 * m, *ends_ext = d + 25 * m;  /* 4 m each */
    double *run_width = d + 29 * m;                          /* 2 m */
    double *lows = d + 31 * m;                               /* 2 m + 1 */
    double *step_scratch = d + 33 * m + 1;                   /* 14 m */

    double magnitude = 0.0;
    int read = read_points(xs, ys, pts, m, &magnitude);
    Py_DECREF(xs), Py_DECREF(ys);
    if (read < 0)
        goto done;                            /* a Python error: not a float */
    /* tolerances.covering_length_tol */
    s.length_tol = fmax(length_tol, ROUNDING_LENGTH_FACTOR * coordinate_rtol * magnitude);
    Py_ssize_t h, half, stages;
    if (read > 0 || (h = convex_hull(pts, m, hull, upper, drop)) < 0 || h > max_vertices ||
        (min_width > 0.0 && !(minimum_width(hull, h) >= min_width)) ||
        (half = build_diameter(hull, h, &s, work, flush, run)) < 0 ||
        build_steps(&s, half, lows, step_scratch, symmetry_tol) < 0 ||
        (stages = algorithm_a(&s, tol, fixed_ext, ends_ext, run_width, run_end, stage_i, stage_j,
                              max_stages)) < 0) {
        result = Py_None;
        Py_INCREF(result);
        goto done;
    }
    {
        double *scratch = PyMem_Malloc((size_t)(6 * stages) * sizeof(double));
        if (scratch == NULL) {
            result = PyErr_NoMemory();
            goto done;
        }
        result = recover_plan(&s, fixed_ext, ends_ext, stage_i, stage_j, stages, h, scratch);
        PyMem_Free(scratch);
    }
done:
    PyMem_Free(flush);
    PyMem_Free(drop);
    PyMem_Free(stage_i);
    PyMem_Free(d);
    PyMem_Free(pts);
    return result;
}

static PyMethodDef methods[] = {
    {"plan", plan, METH_VARARGS, plan_doc},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_squeeze_kernel",
    "Compiled hot path of the sensorless squeeze planner (see planning/fast_plan.py).", -1,
    methods, NULL, NULL, NULL, NULL,
};

PyMODINIT_FUNC PyInit__squeeze_kernel(void)
{
    return PyModule_Create(&module);
}
