"""Glue shared by every node: parameter declaration, guarded callbacks, request checks, goal ends.

Nodes stay thin: they declare parameters (with descriptors), convert messages to core types
(``conversions``), call the ROS-free core and convert back. The pieces every node needs live here
once; the executables' ``main()`` is in ``executable``.
"""

from __future__ import annotations

import functools
import math
import threading
import traceback
from typing import Any, Callable

import numpy as np
from rclpy.node import Node

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.angles import wrap_float
from orienter_nodes.geometry.hull import exceeds_size
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL
from orienter_nodes.nodes.diagnostics import health_of, interface_name, record_goal
from orienter_nodes.nodes.parameters import (  # noqa: F401 - the glue every node imports here
    declare_parameters, LiveParameters, Param, unknown_parameters)


def guarded(fill_failure: Callable[[Any, str], Any]):
    """Wrap a service callback so that no request can crash the node.

    ``InputError`` (a request the core cannot act on) becomes ``success: false`` with its
    message; any other exception is logged with its traceback and reported as an internal error,
    and the node keeps serving.  Every outcome is counted in the node's ``/diagnostics``
    (``diagnostics.Health``): served, refused with its reason, or an internal error.
    """
    def wrap(callback):
        @functools.wraps(callback)
        def inner(self, request, response):
            node = getattr(self, 'node', self)          # a ServiceHandler or the node itself
            health, name = health_of(node), interface_name(node, inner)
            try:
                answer = callback(self, request, response)
            except InputError as exc:
                self.get_logger().warning(f'refused request: {exc}')
                health.record(name, False, str(exc))
                return fill_failure(response, str(exc))
            except Exception as exc:  # noqa: B902 - a node must never die on one request
                self.get_logger().error(
                    f'internal error on request: {exc}\n{traceback.format_exc()}')
                health.record(name, False, f'internal error: {type(exc).__name__}: {exc}', True)
                return fill_failure(response, f'internal error: {type(exc).__name__}: {exc}')
            done = answer if answer is not None else response
            ok = getattr(done, 'success', True)
            health.record(name, ok, '' if ok else getattr(done, 'message', ''))
            return answer
        return inner
    return wrap


def settle_goal(goal_handle, succeeded: bool, node=None, action: str = '',
                message: str = '') -> None:
    """Report an action goal's end: succeeded; else canceled if one was asked; else aborted.

    With ``node`` the goal is also counted in its ``/diagnostics`` under ``action`` (served, or
    refused with ``message``).
    """
    if node is not None:
        record_goal(node, action, succeeded, message)
    if succeeded:
        goal_handle.succeed()
    elif goal_handle.is_cancel_requested:
        goal_handle.canceled()
    else:
        goal_handle.abort()


def fail(response, message: str):
    """Fill the common ``success`` / ``message`` fields of a refused response."""
    response.success = False
    response.message = message
    return response


def wait_future(future, timeout: float, what: str, error: type = InputError,
                hint: str = ''):
    """Block this (worker) thread until ``future`` is done and return its result; never spins.

    Raises ``error`` ('<what> did not complete within <timeout> s<hint>') when it is not done in
    time; the executor's other threads complete the future.
    """
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(timeout):
        raise error(f'{what} did not complete within {timeout:g} s{hint}')
    return future.result()


def check_finite(value: float, name: str, low: float = -math.inf, high: float = math.inf) -> float:
    """Raise InputError unless ``low <= value <= high`` and finite."""
    if not math.isfinite(value):
        raise InputError(f'{name} must be a finite number, got {value}')
    if not low <= value <= high:
        raise InputError(f'{name} must lie in [{low:g}, {high:g}], got {value:g}')
    return value


MAX_ANGLE = 1e6
"""Largest |angle| (rad) a request may give.  An angle is used modulo 2 pi, and a float64 near
1e6 is spaced 1.2e-10 rad apart, about the core's ANGLE_TOL (1e-9 rad); far beyond, the angle
has no meaningful value modulo 2 pi (1e30 rad is spaced 1.4e14 rad apart)."""


def check_angle(value: float, name: str) -> float:
    """An angle (rad) of a request, within ``MAX_ANGLE`` and wrapped into [0, 2 pi)."""
    return wrap_float(check_finite(value, f'{name} (rad)', -MAX_ANGLE, MAX_ANGLE))


PART_LIMITS = (
    Param('min_part_width', 1e-3,
          'Thinnest part (m) a plan is made for: the minimum width of its convex hull (the '
          'minimum of its diameter function), what parallel jaws can still hold. The same '
          "default as the gripper's min_part_width (config/gripper.yaml).", 0.0, 0.1,
          dynamic=True),
    Param('max_part_size', 0.5,
          'Largest part (m) a plan is made for: the largest distance between two points of its '
          'outline, what a parallel-jaw gripper can hold. A part beyond it is refused with a '
          'hint when its size suggests coordinates in millimetres (the interface takes metres).',
          1e-3, 100.0, dynamic=True),
    Param('max_coordinate', 100.0,
          'Largest |x| or |y| (m) of an outline point, pose or gripper centre in a plan '
          "request: the workspace, far beyond any cell's reach; there float32 outlines "
          '(geometry_msgs/Point32) still resolve 8 um.', 1e-3, 1e6, dynamic=True),
    Param('length_tolerance', DEFAULT_LENGTH_TOL,
          'How far (m) the outline\'s points may be from the part\'s drawing (CAD precision); '
          'edges parallel, extrema and symmetric features equal within it are planned as one, '
          'so a part gets the same plan at any pose. Raised per request to cover the float32 '
          'rounding of its coordinates (geometry_msgs/Point32).', 0.0, 1e-3, dynamic=True),
)
"""Bounds every plan service applies to the parts and poses it is given, and the precision
``length_tolerance`` it plans them with (docs/conventions.md, 'Tolerances'); planner_node
declares them once for all its services, and the recognition parameters include them."""


def check_part_outline(points: np.ndarray, what: str, params) -> None:
    """The part limits (``PART_LIMITS``) every plan service applies to an outline before
    planning: coordinates within ``max_coordinate``, size within ``max_part_size``."""
    check_coordinates(points, what, params['max_coordinate'])
    check_part_size(points, what, params['max_part_size'])


def check_part_size(points: np.ndarray, what: str, max_size: float) -> None:
    """InputError when the part ``points`` ((n, 2), m) is larger than ``max_size`` (the
    ``max_part_size`` parameter), saying how large it is and, when the size in metres reads like
    a size in millimetres (1000 times too large), that the interface takes metres."""
    size = exceeds_size(points, max_size)
    if size is None:
        return
    hint = ''
    if 1e-3 <= size / 1000.0 <= max_size:
        hint = (f'; were its coordinates given in millimetres? The interface takes metres: '
                f'{size / 1000.0:.4g} m would be {size:.4g} mm')
    raise InputError(f'the {what} is {size:.4g} m across, larger than the largest part '
                     f'{max_size:g} m (parameter max_part_size) a parallel-jaw gripper holds{hint}')


def check_coordinates(points: np.ndarray, what: str, bound: float) -> None:
    """InputError naming the first finite coordinate of ``points`` ((n, 2), m) beyond
    ``bound`` (the ``max_coordinate`` parameter); non-finite values are left to the core."""
    if np.abs(points).max(initial=0.0) <= bound:      # the usual case, and cheap; NaN fails it
        return
    with np.errstate(invalid='ignore'):
        beyond = np.flatnonzero(np.any(np.abs(points) > bound, axis=1)
                                & np.all(np.isfinite(points), axis=1))
    if len(beyond):
        i = int(beyond[0])
        raise InputError(f'point {i} of the {what}, ({points[i, 0]:.6g}, {points[i, 1]:.6g}) m, '
                         f'lies outside the workspace: every coordinate must be within '
                         f'{bound:g} m of the origin (parameter max_coordinate)')
