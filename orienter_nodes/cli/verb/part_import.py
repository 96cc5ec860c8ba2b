"""``orienter part import FILE.dxf``: a part's outline from a CAD drawing, as a PartShape.

Reads the one closed contour of the drawing's modelspace (a closed LWPOLYLINE with bulges, a
chain of LINE and ARC entities, or a CIRCLE; ``geometry.cad_outline``), converts it to metres
from the header's ``$INSUNITS`` and prints the ``PartShape`` YAML that ``orienter service
call`` takes (``--request`` wraps it as ``{part: ...}``, the request of /plan_orientation and
/gripper/place_part).  Arcs keep their DXF bulges (tan(included angle / 4), positive
counter-clockwise).  A drawing the cell cannot use exits with status 3 and the reason.
"""

from __future__ import annotations

from pathlib import Path
import sys

import yaml

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.cad_outline import read_dxf_outline, UNIT_NAMES

HELP = 'print the PartShape YAML of the closed outline in a DXF drawing'
DESCRIPTION = __doc__.split('\n\n')[1]


def add_arguments(parser) -> None:
    parser.add_argument('dxf_file', help='DXF drawing holding one closed contour')
    parser.add_argument('--name', default=None, help='part name (default: the file name)')
    parser.add_argument('--units', choices=sorted(UNIT_NAMES), default=None,
                        help='drawing units, only for a drawing whose header gives none '
                             '($INSUNITS 0)')
    parser.add_argument('--request', action='store_true',
                        help='print {part: ...}, the request of /plan_orientation')


def part_yaml(points, bulges, name: str, request: bool = False) -> str:
    """The ``PartShape`` (as a request ``{part: ...}`` when ``request``) as YAML text."""
    shape = {'name': name,
             'outline': {'points': [{'x': float(x), 'y': float(y), 'z': 0.0}
                                    for x, y in points]},
             'bulges': [float(b) for b in bulges]}
    return yaml.safe_dump({'part': shape} if request else shape, default_flow_style=None,
                          sort_keys=False)


def main(args) -> int:
    try:
        points, bulges, what = read_dxf_outline(args.dxf_file, args.units)
    except InputError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    name = args.name or Path(args.dxf_file).stem
    print(f'# {args.dxf_file}: {what}', file=sys.stderr)
    sys.stdout.write(part_yaml(points, bulges, name, args.request))
    return 0
