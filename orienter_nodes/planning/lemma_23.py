"""Theorem 17 of Rao 1993 (Sec. 3.5.2) by the construction of Lemma 23: the frictionless GP-part
whose squeeze function is a given step-ramp function, such as a polygon's Gamma_f under the
deterministic friction model (``planning.friction.deterministic_function``).  Friction does
what curvature does: a ramp of Gamma_f is an arc of constant width."""

from __future__ import annotations

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.step_ramp import StepRampFunction

_MIN_COS = 0.05
"""Bounds the admissible ratios of a step wider than 90 deg on one side of its fixed point
(the formula's cosine would reach 0): the flush edge stays at least 5% of the way out."""

_CORNER = 1e-9
"""An arc of radius below this share of its step end's distance is built as a corner."""


def lemma_23_part(fn: StepRampFunction, radius: float = 1.0) -> GPPart:
    """A GP-part whose frictionless squeeze function is the step-ramp ``fn`` (Rao 1993, Lemma 23,
    the construction behind Theorem 17).

    The text's parallelogram fan puts one vertex per step end u, at angle pi/2 - u from the
    centre O (that vertex and its mirror give the width at relative orientation u, see
    docs/conventions.md), and lets the edge of a step [u, v) with value a lie flush at a.  That
    fixes the ratio of the distances of the step's end vertices, cos(a - u) / cos(v - a), and
    the fan closes only when these ratios multiply to 1 over half a turn: a gap in the proof,
    which claims every step function.  The construction here closes for every function that has
    a part at all.  It moves each step's ratio, within what a step admits,
    (cos(a - u), 1 / cos(v - a)), from the text's value just far enough that the ratios
    multiply to 1 (``_step_ratios``).  It keeps the flush edge at a at the larger of the two
    distances the step's ends allow, and turns from the farther end onto that edge along an arc
    about a point on the ray to that end.  The support function then falls strictly from each
    step end to a and rises strictly to the other end, so the squeeze function keeps exactly
    the steps, values and ends of ``fn``.  A ramp is an arc about O: constant width.  When the
    fan closes as printed the part is the text's.

    A fixed point at the start of its step (the deterministic model's wedged fixed point, see
    ``deterministic_function``) needs the width to rise across the step, one at its end to fall.
    When every step of a half turn needs it to rise (or fall), no part exists, and this raises
    ``InputError``; as it does for a function without steps, with a period that does not
    divide pi, or with a value outside its step.  The part is centrally symmetric about O, its
    outline clockwise.
    """
    if not fn.has_steps or round(math.pi / fn.period, 9) % 1 != 0:
        raise InputError('Lemma 23 builds a centrally symmetric part: the function needs steps '
                         'and a period that divides pi')
    half = fn.starts < fn.starts[0] + math.pi - ANGLE_TOL
    u, v, ramp, a = fn.starts[half], fn.ends[half], fn.ramp[half], fn.values[half]
    step = ~ramp
    if np.any((a[step] < u[step] - ANGLE_TOL) | (a[step] > v[step] + ANGLE_TOL)):
        raise InputError('Lemma 23 needs every step to hold its fixed point')
    a = np.where(step, np.clip(a, u, v), a)
    log_ratio = _step_ratios(u[step], v[step], a[step])
    levels = radius * np.exp(np.concatenate(([0.0], np.cumsum(_scatter(step, log_ratio)))))
    points, bulges = [], []
    for k in range(len(u)):
        pieces = _piece_outline(u[k], v[k], a[k], ramp[k], levels[k], levels[k + 1])
        for point, bulge in pieces:
            points.append(point)
            bulges.append(bulge)
    natural = np.array(points)
    vertices = natural[:, ::-1]             # angle theta -> pi/2 - theta: the outline turns
    bulges = -np.array(bulges)              # clockwise, as the text's fan does
    return GPPart.from_bulges(np.concatenate((vertices, -vertices)),
                              np.concatenate((bulges, bulges)))


def _scatter(mask: np.ndarray, values: np.ndarray) -> np.ndarray:
    out = np.zeros(len(mask))
    out[mask] = values
    return out


def _step_ratios(u: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Log of the distance ratio (end / start) of each step [u, v) with fixed point a, summing
    to 0 over half a turn.  A fixed point inside its step admits (cos(a - u), 1 / cos(v - a))
    and starts at the text's cos(a - u) / cos(v - a), where both sides of the step are straight
    and the width falls and rises as much as it can; one at the start of its step must rise,
    (0, -log cos(v - u)], one at its end must fall; these start half way.  The sum left over
    is taken up by every step in proportion to the room it has that way; ``InputError`` when
    all the room there is cannot take it (it is open: a ratio at its bound would flatten the
    step)."""
    left = np.log(np.maximum(np.cos(a - u), _MIN_COS))      # ratio >= cos(a - u)
    right = -np.log(np.maximum(np.cos(v - a), _MIN_COS))    # ratio <= 1 / cos(v - a)
    at_start, at_end = a - u <= ANGLE_TOL, v - a <= ANGLE_TOL
    lower, upper = np.where(at_start, 0.0, left), np.where(at_end, 0.0, right)
    x = np.where(at_start, 0.5 * upper, np.where(at_end, 0.5 * lower, left + right))
    excess = float(np.sum(x))
    room = x - lower if excess > 0 else upper - x       # how far each step can go the other way
    total = float(np.sum(room))
    if total <= abs(excess):
        rise = excess > 0
        raise InputError(f'no GP-part has this squeeze function: the fixed points lie at the '
                         f'{"start" if rise else "end"} of their steps, so the width must '
                         f'{"rise" if rise else "fall"} across the steps of half a turn and '
                         f'cannot return to where it began')
    return x - excess * room / total                    # a share < 1 of each step's room


def _piece_outline(u: float, v: float, a: float, is_ramp: bool, start: float,
                    end: float) -> list[tuple[np.ndarray, float]]:
    """The outline of one piece [u, v) as (vertex, bulge) pairs, counter-clockwise in the
    natural frame (a point at angle theta gives the width at orientation theta): its start
    vertex at distance ``start`` in direction u, the flush edge at a, the arcs onto it; the
    piece ends at distance ``end`` in direction v, the next piece's start vertex."""
    def ray(angle):
        return np.array([math.cos(angle), math.sin(angle)])

    p = start * ray(u)
    if is_ramp:
        return [(p, math.tan((v - u) / 4.0))]           # an arc about O
    near = [start * math.cos(a - u), end * math.cos(v - a), _MIN_COS * min(start, end)]
    m = start if a - u <= ANGLE_TOL else end if v - a <= ANGLE_TOL else max(near)
    out = []
    c = (1.0 - m / start) / (1.0 - math.cos(a - u)) if a - u > ANGLE_TOL else 1.0
    if c < 1.0 - _CORNER:                       # arc about c start u onto the flush edge
        out += [(p, math.tan((a - u) / 4.0)), (c * p + (1.0 - c) * start * ray(a), 0.0)]
    else:                                       # a corner at p, then the flush edge
        out.append((p, 0.0))
    c = (1.0 - m / end) / (1.0 - math.cos(v - a)) if v - a > ANGLE_TOL else 1.0
    if c < 1.0 - _CORNER:
        out.append((c * end * ray(v) + (1.0 - c) * end * ray(a), math.tan((v - a) / 4.0)))
    return out
