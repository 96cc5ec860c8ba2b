"""Push-grasp actions and their plans (Rao 1993, Sec. 3.4, after Brost 1988).

A push-grasp at gripper angle beta: the gripper turns to beta and moves along its +y axis, so
its lower jaw pushes the part (far enough to bring a stable edge flush before the other jaw
touches); then the jaws close, and open again.  Pushing minimises the radius function, the
distance from the centre of mass to the pushing jaw (Fact 2), so the push maps psi to
beta + p(psi - beta) with p the step-ramp function of the radius (steps between maxima of r,
values at its minima, ramps where r is constant).  The squeeze that follows minimises the
diameter (Fact 3): the push-grasp function is Gamma o p.  The radius has period 2 pi unless the
part is rotationally symmetric, convex and homogeneous, so a push-grasp plan by Algorithm A'
(which needs no fixed points inside the steps) leaves one orientation over 2 pi where a squeeze
plan leaves two 180 deg apart.

The push must be long enough to bring a stable edge flush on the pushing jaw before the jaws
close (Rao 1993, Sec. 3.4, the assumption that replaces the pure squeeze); ``push_distance``
bounds it from the disc about the centre of mass that covers the part (after Peshkin 1986,
``geometry.push_distance``).
"""

from dataclasses import replace

from orienter_nodes.geometry.angles import TWO_PI
from orienter_nodes.geometry.gp_diameter import radius_function
from orienter_nodes.geometry.gp_hull import gp_convex_hull
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.push_distance import ALIGNMENT, CLEARANCE, hull_push_distance
from orienter_nodes.geometry.tolerances import ANGLE_TOL
from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp
from orienter_nodes.planning.orient import OrientationPlan
from orienter_nodes.planning.step_ramp import compose, squeeze_function, StepRampFunction


def push_function(part: GPPart, centre_of_mass=None, length_tol: float = 0.0,
                  symmetry_tol: float = ANGLE_TOL) -> StepRampFunction:
    """p of ``part`` pushed by the lower jaw (Fact 2); the centre of mass defaults to that of
    the uniform part (``GPPart.centre_of_mass``); the tolerances as for ``squeeze_function``."""
    com = part.centre_of_mass() if centre_of_mass is None else centre_of_mass
    radius = radius_function(gp_convex_hull(part), com, length_tol)
    return StepRampFunction.from_runs(radius.monotone_runs(), TWO_PI, symmetry_tol)


def push_grasp_function(part: GPPart, centre_of_mass=None, length_tol: float = 0.0,
                        symmetry_tol: float = ANGLE_TOL) -> StepRampFunction:
    """Gamma o p (Fact 3): a push-grasp at beta maps psi to beta + (Gamma o p)(psi - beta)."""
    return _push_grasp(part, centre_of_mass, length_tol, symmetry_tol)[0]


def plan_push_grasp(part: GPPart, centre_of_mass=None, *, method: str = 'auto',
                    angle_tolerance: float = 0.0, length_tol: float = 0.0,
                    symmetry_tol: float = ANGLE_TOL) -> OrientationPlan:
    """The shortest push-grasp plan (Algorithm A' on Gamma o p): push angles in execution order,
    final orientation(s) relative to the last one, period of Gamma o p (2 pi for an asymmetric
    part), final jaw width, and the ``push_distance`` each push needs."""
    fn, diameter = _push_grasp(part, centre_of_mass, length_tol, symmetry_tol)
    plan = plan_step_ramp(fn, diameter=diameter, method=method,
                          angle_tolerance=angle_tolerance)
    return replace(plan, push_distance=push_distance(part, centre_of_mass,
                                                     length_tol=length_tol))


def push_distance(part: GPPart, centre_of_mass=None, *, clearance: float = CLEARANCE,
                  alignment: float = ALIGNMENT, length_tol: float = 0.0) -> float:
    """The pushing distance (m, jaw in contact with the part) after which ``part`` lies within
    ``alignment`` of a stable orientation of the push (a minimum of its radius function), from
    any start at least ``clearance`` from a maximum (Rao 1993, Sec. 3.4, after Peshkin 1986)."""
    com = part.centre_of_mass() if centre_of_mass is None else centre_of_mass
    return hull_push_distance(gp_convex_hull(part), com, clearance, alignment, length_tol)


def _push_grasp(part, centre_of_mass, length_tol, symmetry_tol):
    """(Gamma o p, d) of ``part``."""
    squeeze, diameter = squeeze_function(part, length_tol, symmetry_tol)
    push = push_function(part, centre_of_mass, length_tol, symmetry_tol)
    return compose(squeeze, push, symmetry_tol), diameter
