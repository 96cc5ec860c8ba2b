"""The catalogue check: ``CheckCatalogue`` parts in, verdicts and groups out."""

from __future__ import annotations

from typing import Sequence

from geometry_msgs.msg import Point
from orienter_interfaces.msg import CatalogueVerdict, IndistinguishableGroup

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.conversions.shapes import part_geometry
from orienter_nodes.planning.design.catalogue import CatalogueCheck, CataloguePart
from orienter_nodes.planning.recognition.twins import CONSTANT_REASON


def catalogue_parts_from_msgs(parts: Sequence, max_parts: int, max_points: int,
                              prefix: str = 'catalogue_') -> list[CataloguePart]:
    """``PartShape[]`` -> ``CataloguePart``s, bounding the count (``max_parts``) before any
    outline is converted and each outline (``max_points``)."""
    if not parts:
        raise InputError('the catalogue is empty: give at least one part')
    if len(parts) > max_parts:
        raise InputError(f'{len(parts)} parts in the catalogue; at most {max_parts} are '
                         f'accepted (parameter {prefix}max_parts)')
    out = []
    for p in parts:
        points, bulges = part_geometry(p, f"outline of part '{p.name}'", max_points,
                                       prefix + 'max_outline_points')
        out.append(CataloguePart(p.name, points, tuple(bulges)))
    return out


def catalogue_verdict_msgs(result: CatalogueCheck) -> list[CatalogueVerdict]:
    """One ``CatalogueVerdict`` per part, in order."""
    out = []
    for check, verdict in zip(result.parts, result.verdicts):
        x, y = check.mark.position
        out.append(CatalogueVerdict(
            part=check.name, feedable=bool(verdict.feedable), reason=verdict.reason,
            stable_orientations=int(check.stable_orientations),
            grasp_quality=float(check.grasp_quality),
            squeeze_plan_length=int(check.squeeze.length),
            squeeze_max_angle_error=float(check.squeeze.max_angle_error),
            push_grasp_plan_length=int(check.push_grasp.length),
            push_grasp_max_angle_error=float(check.push_grasp.max_angle_error),
            mark_position=Point(x=float(x), y=float(y), z=0.0),
            mark_separation=float(check.mark.separation)))
    return out


def catalogue_group_msgs(result: CatalogueCheck) -> list[IndistinguishableGroup]:
    """The Theorem 4 groups and those of one constant width each (exact), then the groups not
    separated at the tolerance."""
    exact = [IndistinguishableGroup(parts=list(g), exact=True,
                                    reason='identical diameter functions (Theorem 4)')
             for g in result.twins]
    return exact + [IndistinguishableGroup(parts=list(g), reason=reason,
                                           exact=reason == CONSTANT_REASON)
                    for g, reason in result.unseparated]
