"""Named numerical tolerances of the core geometry (docs/conventions.md, 'Tolerances').

Lengths and areas are relative to the outline's scale (the diagonal of its bounding box), so the
core is scale-free: the same part in metres or millimetres gets the same hull and plan.
"""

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
