"""Named numerical tolerances of the core geometry (docs/conventions.md, 'Tolerances').

Lengths and areas are relative to the outline's scale (the diagonal of its bounding box), so the
core is scale-free: the same part in metres or millimetres gets the same hull and plan.

A caller whose outline is only known to some precision (CAD rounding, float32 messages) gives a
*length tolerance* in metres instead: points that close are the same point.  The angular
tolerances then follow from the lengths they are measured on (``direction_tolerances``): the
direction of an edge of length L whose ends may each move by the length tolerance is known to
about length_tol / L, because turning it by delta moves its far end by delta * L.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError

ANGLE_TOL = 1e-9
"""Angles (rad) closer than this are equal: breakpoints, slopes of d, step widths, symmetry."""

LENGTH_RTOL = 1e-9
"""Relative length tolerance: points closer than LENGTH_RTOL * scale are the same point, and two
edge lengths are equal when they differ by less than LENGTH_RTOL * perimeter."""

COLLINEAR_RTOL = 1e-13
"""A hull vertex whose turn |cross(a - b, c - b)| is at most COLLINEAR_RTOL * scale**2 is
collinear with its neighbours and removed (float64 round-off of the cross product is ~1e-15)."""

AREA_RTOL = 1e-9
"""An outline whose hull area is at most AREA_RTOL * scale**2 has zero area (a segment)."""

DEFAULT_LENGTH_TOL = 1e-6
"""Default length tolerance (m) of the planner's ``length_tolerance``: 1 um, the precision CAD
exports of machined parts carry; it covers float32 rounding (``covering_length_tol``) out to 4 m
from the origin (docs/conventions.md, 'Tolerances')."""

FLOAT32_RTOL = 2.0 ** -24
"""Unit round-off of float32: a geometry_msgs/Point32 coordinate x is off by at most
|x| * FLOAT32_RTOL."""

ROUNDING_LENGTH_FACTOR = 4.0
"""A length tolerance covers coordinate rounding of at most e per coordinate when it is at least
ROUNDING_LENGTH_FACTOR * e: the direction of an edge of length L errs by at most
2 sqrt(2) e / L (both ends, both coordinates), and 4 > 2 sqrt(2) leaves room for round-off."""


def covering_length_tol(length_tol: float, magnitude: float, coordinate_rtol: float) -> float:
    """The length tolerance (m) actually used: ``length_tol``, raised to cover the rounding of
    coordinates up to ``magnitude`` (m, the largest |x| or |y|) with relative error
    ``coordinate_rtol`` (``FLOAT32_RTOL`` for float32 messages, 0 for exact coordinates).

    Rounding errs in proportion to the distance from the origin, not to the part's size: a part
    far from the origin needs the larger tolerance.
    """
    return max(length_tol, ROUNDING_LENGTH_FACTOR * coordinate_rtol * magnitude)


def check_length_tol(length_tol) -> float:
    """``length_tol`` (m) as a float if it is a finite length >= 0, else InputError."""
    try:
        value = float(length_tol)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and value >= 0.0):
        raise InputError(f'the length tolerance must be a finite length >= 0 (m), got '
                         f'{length_tol!r}')
    return value


def outline_length_tol(points, length_tol: float, coordinate_rtol: float) -> float:
    """``covering_length_tol`` for the outline ``points`` ((n, 2), m): ``length_tol`` (checked,
    ``check_length_tol``) raised to cover the rounding of its largest coordinate; ``length_tol``
    itself when the coordinates are exact (``coordinate_rtol`` 0)."""
    length_tol = check_length_tol(length_tol)
    if coordinate_rtol <= 0.0:
        return length_tol
    return covering_length_tol(length_tol,
                               float(np.abs(np.asarray(points, dtype=np.float64)).max()),
                               float(coordinate_rtol))


DIRECTION_TOL_MAX = 1e-3
"""Largest angular tolerance (rad) a direction gets from the length tolerance.  A segment shorter
than length_tol / DIRECTION_TOL_MAX has no well-defined direction at that tolerance, but it only
ever moves d by about its length, which the slopes' zero band of ``DiameterFunction`` (an
opposite contact within length_tol of an edge's end) absorbs; letting its tolerance grow would
merge flush orientations of well-defined edges far apart.  The cap still covers float32 rounding
of edges longer than 0.2 mm 1 m from the origin (ROUNDING_LENGTH_FACTOR)."""


def direction_tolerances(length_tol: float, lengths: np.ndarray) -> np.ndarray:
    """Angular tolerance (rad) of each direction measured along a segment of the given length
    (m): length_tol / length, at most ``DIRECTION_TOL_MAX``; 0 where length_tol is 0 (exact
    outlines)."""
    if length_tol <= 0.0:
        return np.zeros(np.shape(lengths))
    with np.errstate(divide='ignore'):
        return np.minimum(length_tol / np.asarray(lengths, dtype=np.float64), DIRECTION_TOL_MAX)
