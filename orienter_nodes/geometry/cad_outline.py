"""A part's outline from a CAD drawing (DXF): one closed contour of segments and circular arcs.

The drawing's modelspace may hold the contour as a closed LWPOLYLINE (bulges on its vertices),
as a chain of LINE and ARC entities meeting end to end (in any order and direction), or as one
CIRCLE.  The result is what ``GPPart.from_bulges`` and ``PartShape`` take: vertices in metres
and one bulge per vertex, bulge = tan(included angle / 4), positive counter-clockwise (the DXF
convention itself, so LWPOLYLINE bulges pass through unchanged).  Lengths are converted to metres
from the header's ``$INSUNITS``; a drawing without units needs ``units`` from the caller.

Refused with a reason (``InputError``): a file that is not DXF, no contour, several contours,
an open contour (an end that meets nothing), a branching chain, a self-intersecting outline,
entities in 3-D (an extrusion other than +-z), and unknown units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import ezdxf
from ezdxf import units as dxf_units
import numpy as np

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.geometry.shapes import self_intersects

JOIN_RTOL = 1e-6
"""Two ends closer than this times the drawing's extent are one point (CAD snap precision)."""

UNIT_NAMES = {'m': dxf_units.M, 'cm': dxf_units.CM, 'mm': dxf_units.MM, 'in': dxf_units.IN,
              'ft': dxf_units.FT}
"""Units a caller may name for a drawing whose header gives none."""

_SAMPLES_PER_TURN = 256


@dataclass(frozen=True)
class _Edge:
    """One edge of the contour: from ``start`` to ``end`` (drawing units), with its bulge."""

    start: tuple[float, float]
    end: tuple[float, float]
    bulge: float

    def reversed(self) -> '_Edge':
        return _Edge(self.end, self.start, -self.bulge)


def read_dxf_outline(path, units: str | None = None) -> tuple[np.ndarray, np.ndarray, str]:
    """(vertices (n, 2) in metres, bulges (n,), what was read) of the one closed contour in the
    DXF file ``path``, counter-clockwise; ``units`` ('m', 'cm', 'mm', 'in', 'ft') only for a drawing whose header
    says none (``$INSUNITS`` 0)."""
    try:
        doc = ezdxf.readfile(str(path))
    except OSError as exc:
        raise InputError(f'cannot read {path}: {exc.strerror or exc}') from None
    except ezdxf.DXFError as exc:
        raise InputError(f'{path} is not a valid DXF file: {exc}') from None
    scale = _metres_per_unit(doc.header.get('$INSUNITS', 0), units)
    loops, edges, kinds = [], [], set()
    for entity in doc.modelspace():
        kind = entity.dxftype()
        if kind not in ('LWPOLYLINE', 'LINE', 'ARC', 'CIRCLE'):
            continue
        kinds.add(kind)
        _check_planar(entity)
        if kind == 'CIRCLE':
            loops.append(_circle(entity))
        elif kind == 'LWPOLYLINE':
            pieces = _polyline_edges(entity)
            (loops.append(pieces) if entity.closed else edges.extend(pieces))
        elif kind == 'LINE':
            edges.append(_Edge(_xy(entity.dxf.start), _xy(entity.dxf.end), 0.0))
        else:
            edges.append(_arc(entity))
    loops += _chains(edges, loops)
    if not loops:
        raise InputError(f'{path} holds no closed contour (LWPOLYLINE, LINE/ARC chain or CIRCLE '
                         'in the modelspace)')
    if len(loops) > 1:
        raise InputError(f'{path} holds {len(loops)} closed contours; a part is one outline '
                         '(holes and several parts are not supported): keep one in the drawing')
    loop = loops[0]
    points = np.array([e.start for e in loop], dtype=np.float64) * scale
    bulges = np.array([e.bulge for e in loop], dtype=np.float64)
    part = GPPart.from_bulges(points, bulges)
    if self_intersects(part.sample(_SAMPLES_PER_TURN)):
        raise InputError(f'the contour in {path} crosses itself; a part outline must be a '
                         'simple closed curve')
    what = ', '.join(sorted(kinds))
    return (part.vertices, part.bulges + 0.0,
            f'{len(loop)} edges ({what}), {scale:g} m per drawing unit')


def _metres_per_unit(code, units: str | None) -> float:
    """Metres per drawing unit from ``$INSUNITS`` ``code``, or from ``units`` when it is 0."""
    if units is not None and units not in UNIT_NAMES:
        raise InputError(f"unknown units {units!r}; use one of {', '.join(UNIT_NAMES)}")
    if code == 0:
        if units is None:
            raise InputError('the drawing does not say its units ($INSUNITS is 0, unitless); '
                             f"give them (--units {'|'.join(UNIT_NAMES)})")
        return dxf_units.conversion_factor(UNIT_NAMES[units], dxf_units.M)
    try:
        name = dxf_units.unit_name(code)
        factor = dxf_units.conversion_factor(code, dxf_units.M)
    except (KeyError, IndexError, ValueError, TypeError):
        name, factor = None, None
    if not name or factor is None or not math.isfinite(factor) or factor <= 0.0:
        raise InputError(f'the drawing\'s units ($INSUNITS = {code}) are unknown or not a '
                         'length; save it in millimetres or metres')
    return float(factor)


def _check_planar(entity) -> None:
    extrusion = entity.dxf.get('extrusion', (0.0, 0.0, 1.0))
    if abs(extrusion[0]) > 1e-9 or abs(extrusion[1]) > 1e-9:
        raise InputError(f'a {entity.dxftype()} lies outside the xy plane (extrusion '
                         f'{tuple(extrusion)}); the part must be drawn in plan view')


def _mirror(entity) -> float:
    """-1 for an entity drawn with extrusion -z (its OCS x axis is mirrored), else 1."""
    return -1.0 if entity.dxf.get('extrusion', (0.0, 0.0, 1.0))[2] < 0 else 1.0


def _xy(point, mirror: float = 1.0) -> tuple[float, float]:
    return (mirror * float(point[0]), float(point[1]))


def _circle(entity) -> list[_Edge]:
    m = _mirror(entity)
    cx, cy = _xy(entity.dxf.center, m)
    r = float(entity.dxf.radius)
    return [_Edge((cx - r, cy), (cx + r, cy), 1.0), _Edge((cx + r, cy), (cx - r, cy), 1.0)]


def _arc(entity) -> _Edge:
    m = _mirror(entity)
    c, r = entity.dxf.center, float(entity.dxf.radius)
    a0, a1 = math.radians(entity.dxf.start_angle), math.radians(entity.dxf.end_angle)
    sweep = (a1 - a0) % (2 * math.pi) or 2 * math.pi
    start = _xy((c[0] + r * math.cos(a0), c[1] + r * math.sin(a0)), m)
    end = _xy((c[0] + r * math.cos(a1), c[1] + r * math.sin(a1)), m)
    return _Edge(start, end, m * math.tan(sweep / 4.0))


def _polyline_edges(entity) -> list[_Edge]:
    m = _mirror(entity)
    pts = [(_xy(p, m), m * float(b)) for *p, b in entity.get_points('xyb')]
    if entity.closed and len(pts) > 1 and pts[0][0] == pts[-1][0]:
        pts = pts[:-1]                              # a closing vertex repeated by the exporter
    n = len(pts) if entity.closed else len(pts) - 1
    return [_Edge(pts[i][0], pts[(i + 1) % len(pts)][0], pts[i][1]) for i in range(n)]


def _chains(edges: list[_Edge], loops: list) -> list[list[_Edge]]:
    """Join ``edges`` end to end into closed chains; InputError for an open or branching one."""
    if not edges:
        return []
    ends = np.array([e.start for e in edges] + [e.end for e in edges]
                    + [e.start for loop in loops for e in loop])
    tol = JOIN_RTOL * max(float(np.max(np.ptp(ends, axis=0))), 1e-300)
    free = ends[:2 * len(edges)]
    meeting = np.sum(np.hypot(*(free[:, None, :] - free[None, :, :]).transpose(2, 0, 1)) <= tol,
                     axis=1)
    if np.any(meeting > 2):
        x, y = free[int(np.argmax(meeting))]
        raise InputError(f'{int(np.max(meeting))} lines or arcs meet at ({x:.6g}, {y:.6g}) '
                         '(drawing units); a contour has exactly two at each corner')
    left = list(edges)
    chains = []
    while left:
        chain = [left.pop()]
        while not _near(chain[-1].end, chain[0].start, tol):
            nxt = _take_next(chain[-1].end, left, tol)
            if nxt is None:
                x, y = chain[-1].end
                raise InputError(f'the contour is open: the end at ({x:.6g}, {y:.6g}) (drawing '
                                 'units) meets no other line or arc; close it in the drawing')
            chain.append(nxt)
        chains.append(chain)
    return chains


def _take_next(point, left: list[_Edge], tol: float) -> _Edge | None:
    """Remove and return the edge of ``left`` that starts (or, reversed, ends) at ``point``;
    None if none does (no branches: ``_chains`` refused them)."""
    found = [i for i, e in enumerate(left) if _near(e.start, point, tol) or _near(e.end, point, tol)]
    if not found:
        return None
    edge = left.pop(found[0])
    return edge if _near(edge.start, point, tol) else edge.reversed()


def _near(a, b, tol: float) -> bool:
    return math.hypot(a[0] - b[0], a[1] - b[1]) <= tol
