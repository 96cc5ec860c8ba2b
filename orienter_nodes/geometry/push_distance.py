"""How far a jaw must push a part to bring a stable edge flush on it (Rao 1993, Sec. 3.4, after
Peshkin 1986, cited there as [Pes86]).

A frictionless straight pusher touching the part where the jaw's normal passes at lever arm h
from the centre of mass turns the sliding part at a rate, per unit distance pushed, of

    d phi / d s >= |h| / (a^2 + h^2),

where a bounds the distance from the centre of mass of every point that carries the part's
weight: the quasi-static slowest case puts the whole support on the circle of radius a (the
smallest disc about the centre of mass that covers the part).  For a uniform plate on viscous
drag (``sim.part.table_drag``) the rate is |h| / (k^2 + h^2) with k the radius of gyration,
k <= a, so the same bound holds.  The lever arm is the slope of the radius function,
h = r'(phi) (the contact point's offset along the jaw), so the distance that turns the part from
phi_0 to phi_1 is at most

    s = integral from phi_0 to phi_1 of (a^2 + r'(phi)^2) / |r'(phi)| d phi

(for one vertex at distance rho from the centre of mass, Peshkin's closed form
(a^2 / rho) ln(tan(theta_1 / 2) / tan(theta_0 / 2)) + rho (cos theta_0 - cos theta_1)).
The integrand grows without bound where r' vanishes: at a maximum of r (a push along the line
from the contact through the centre of mass, Rao's unbounded case) and at a smooth minimum
(an arc, approached asymptotically).  So the bound is taken over starts at least
``clearance`` from every maximum, to within ``alignment`` of the minimum the push ends at; a
minimum where a segment lies flush is reached exactly.
"""

import math

import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import TWO_PI, wrap
from orienter_nodes.geometry.gp_diameter import radius_function, SinusoidPieces
from orienter_nodes.geometry.gp_hull import SupportPieces

CLEARANCE = math.radians(1.0)
"""rad: starts this close to a maximum of the radius function are not covered (the bound grows
without limit there); the cell gripper's angular accuracy, the clearance its plans are checked
from."""
ALIGNMENT = math.radians(0.1)
"""rad: how close to the minimum of the radius function the push brings the part (a minimum on
an arc is only approached); a tenth of the 1 deg the plans are checked to."""

QUADRATURE_POINTS = 400
"""Points of the quadrature over each monotone run of r (geometric in the distance from its
maximum, where the integrand is steepest)."""
QUADRATURE_SAFETY = 1.01
"""Factor on the quadrature's sum: the trapezoid rule on a convex, decreasing integrand
overestimates already; the factor covers the sampled ends of the runs."""


def hull_push_distance(hull: SupportPieces, centre_of_mass, clearance: float = CLEARANCE,
                       alignment: float = ALIGNMENT, length_tol: float = 0.0) -> float:
    """``push_distance_bound`` of the part with convex hull ``hull`` and that centre of mass."""
    return push_distance_bound(radius_function(hull, centre_of_mass, length_tol),
                               covering_radius(hull, centre_of_mass), clearance, alignment)


def covering_radius(hull: SupportPieces, centre_of_mass) -> float:
    """a (m): the largest distance from ``centre_of_mass`` to a point of the convex hull, exact:
    a vertex, or on an arc piece c + r e(alpha) over its normal angles the point whose normal
    is nearest the direction from m to c."""
    m = np.asarray(centre_of_mass, dtype=np.float64)
    offset = hull.centres - m
    starts = hull.starts
    widths = np.diff(np.append(starts, starts[0] + TWO_PI))
    away = np.arctan2(offset[:, 1], offset[:, 0])           # e(alpha) along c - m is farthest
    into = wrap(away - starts)
    alpha = np.where(into <= widths, away,                  # inside the piece's normals, or
                     np.where(wrap(starts - away) <= wrap(away - starts - widths),
                              starts, starts + widths))     # the nearer end of them
    points = offset + hull.radii[:, None] * np.stack((np.cos(alpha), np.sin(alpha)), axis=1)
    return float(np.max(np.hypot(points[:, 0], points[:, 1])))


def push_distance_bound(radius: SinusoidPieces, covering: float, clearance: float,
                        alignment: float) -> float:
    """The pushing distance (m, in contact) that brings the part from any start at least
    ``clearance`` (rad) from a maximum of the radius function ``radius`` to within
    ``alignment`` (rad) of the minimum it turns to; ``covering`` (m) is a, the covering radius
    about the centre of mass.  0 when r is constant (a disc about its centre of mass: nothing
    turns)."""
    for name, value in (('clearance', clearance), ('alignment', alignment)):
        if not (math.isfinite(value) and 0.0 < value < math.pi):
            raise InputError(f'the push {name} must be an angle in (0, pi) rad, got {value!r}')
    if not (math.isfinite(covering) and covering > 0.0):
        raise InputError(f'the covering radius must be positive and finite, got {covering!r}')
    worst = 0.0
    for run in radius.monotone_runs():
        width = run.end - run.start
        if run.slope == 0 or width <= clearance + alignment:
            continue                        # a ramp, or every start is within the clearance
        # Distances from the maximum end of the run, geometric from the clearance.
        t = np.geomspace(clearance, width - alignment, QUADRATURE_POINTS)
        phi = run.start + t if run.slope < 0 else run.end - t
        lever = np.abs(radius.derivative(phi))
        integrand = (covering ** 2 + lever ** 2) / np.maximum(lever, np.finfo(float).tiny)
        worst = max(worst, float(np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(t))))
    return QUADRATURE_SAFETY * worst
