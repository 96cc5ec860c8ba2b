"""Orientation plans under friction -> the friction fields of a ``PlanOrientation`` response."""

from __future__ import annotations


def fill_friction(response, case: str, alpha: float, bounds) -> None:
    """Set ``friction_case``, ``friction_angle`` (rad, atan mu) and Theorem 19's
    ``friction_c1`` / ``friction_c2`` (rad; ``friction.FrictionBounds``, 0 when not computed,
    inf for a part of constant width) of ``response``."""
    response.friction_case = case
    response.friction_angle = float(alpha)
    response.friction_c1 = float(bounds.c1)
    response.friction_c2 = float(bounds.c2)
