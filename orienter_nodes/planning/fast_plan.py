"""The service's hot path: an outline's squeeze plan in one compiled call, else the reference.

``plan_outline`` gives the same ``OrientationPlan`` as the reference pipeline
(``convex_hull`` -> ``SqueezeFunction`` -> ``plan_orientation``: Rao 1993, Secs. 1.4, 1.4.1 and
3.1.1) for an outline given as coordinate sequences, the form in which a ``geometry_msgs/Polygon``
arrives.  Outlines of at most ``KERNEL_MAX_POINTS`` points go to ``_squeeze_kernel`` (C, the same
steps and tolerances, see its header), which answers in a few microseconds where the Python
pipeline takes a few hundred: most of a service call for a small part.  The kernel takes only the
happy path; whenever it declines (bad or degenerate input, a tolerance no plan absorbs) the
reference pipeline runs and raises its worded ``InputError``.  The kernel's floats agree with the
reference's to round-off (libm's atan2, sin and cos instead of numpy's); test/test_fast_plan.py
checks the two against each other.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull, MAX_POINTS, MAX_VERTICES
from orienter_nodes.geometry.tolerances import ANGLE_TOL, check_length_tol, outline_length_tol
from orienter_nodes.planning import _squeeze_kernel
from orienter_nodes.planning.orient import OrientationPlan, plan_orientation
from orienter_nodes.planning.squeeze import SqueezeFunction

KERNEL_MAX_POINTS = 1024
"""Outlines with more points take the reference pipeline: its Akl-Toussaint prefilter and
vectorised hull win there (measured crossover about 2000 points; the kernel sorts every point)."""


def plan_outline(xs: Sequence[float], ys: Sequence[float], *, angle_tolerance: float = 0.0,
                 symmetry_tol: float = ANGLE_TOL, length_tol: float = 0.0,
                 coordinate_rtol: float = 0.0, max_points: int = MAX_POINTS,
                 max_vertices: int = MAX_VERTICES, min_width: float = 0.0
                 ) -> tuple[OrientationPlan, int]:
    """(the shortest squeeze plan, the number of hull vertices) of the outline (xs[i], ys[i]).

    Same contract as ``plan_orientation(SqueezeFunction(convex_hull(points, max_points=...,
    max_vertices=..., min_width=...), symmetry_tol=..., length_tol=...), angle_tolerance=...)``,
    including every ``InputError``; the length tolerance (m) is first raised to cover the
    rounding of the coordinates (relative error ``coordinate_rtol``, ``tolerances.FLOAT32_RTOL``
    for a ``geometry_msgs/Polygon``; ``tolerances.covering_length_tol``).
    """
    if len(xs) != len(ys):
        raise InputError(f'the outline has {len(xs)} x but {len(ys)} y coordinates')
    if len(xs) > max_points:
        raise InputError(f'the outline has {len(xs)} points; at most {max_points} are allowed')
    if 3 <= len(xs) <= KERNEL_MAX_POINTS and isinstance(angle_tolerance, (int, float)):
        try:
            fields = _squeeze_kernel.plan(xs, ys, float(symmetry_tol), float(angle_tolerance),
                                          max_vertices, float(length_tol),
                                          float(coordinate_rtol), float(min_width))
        except TypeError:                 # a coordinate that is not a number: worded below
            fields = None
        if fields is not None:
            hull_vertices, betas, finals, period, width, margins, intervals, images = fields
            return OrientationPlan(gripper_angles=betas, final_orientations=finals,
                                   period=period, final_width=width, margins=margins,
                                   intervals=intervals, images=images,
                                   angle_tolerance=float(angle_tolerance)), hull_vertices
    try:
        points = np.array((xs, ys), dtype=np.float64).T
    except (TypeError, ValueError):
        points = list(zip(xs, ys))                      # not numbers: the reference words it
    return reference_plan(points, angle_tolerance=angle_tolerance,
                          symmetry_tol=symmetry_tol, length_tol=length_tol,
                          coordinate_rtol=coordinate_rtol, max_points=max_points,
                          max_vertices=max_vertices, min_width=min_width)


def reference_plan(points, *, angle_tolerance: float = 0.0, symmetry_tol: float = ANGLE_TOL,
                   length_tol: float = 0.0, coordinate_rtol: float = 0.0,
                   max_points: int = MAX_POINTS, max_vertices: int = MAX_VERTICES,
                   min_width: float = 0.0) -> tuple[OrientationPlan, int]:
    """``plan_outline`` by the Python pipeline alone, for any outline ``convex_hull`` reads."""
    squeeze, vertices = reference_squeeze(points, symmetry_tol=symmetry_tol,
                                          length_tol=length_tol,
                                          coordinate_rtol=coordinate_rtol,
                                          max_points=max_points, max_vertices=max_vertices,
                                          min_width=min_width)
    return plan_orientation(squeeze, angle_tolerance=angle_tolerance), vertices


def reference_squeeze(points, *, symmetry_tol: float = ANGLE_TOL, length_tol: float = 0.0,
                      coordinate_rtol: float = 0.0, max_points: int = MAX_POINTS,
                      max_vertices: int = MAX_VERTICES, min_width: float = 0.0
                      ) -> tuple[SqueezeFunction, int]:
    """(the squeeze function, the number of hull vertices) of any outline ``convex_hull`` reads,
    with the checks and tolerances of ``plan_outline``: what a plan other than Algorithm A's
    (under friction, say) starts from."""
    check_length_tol(length_tol)
    hull = convex_hull(points, max_points=max_points, max_vertices=max_vertices,
                       min_width=min_width)
    squeeze = SqueezeFunction(hull, symmetry_tol=symmetry_tol,
                              length_tol=outline_length_tol(points, length_tol, coordinate_rtol))
    return squeeze, len(hull)
