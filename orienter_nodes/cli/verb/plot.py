"""``orienter plot PART.yaml|PART.dxf``: the orienting plan of your own part, as the cell's plots
show it.

The file holds one part in the ``PartShape`` syntax that ``orienter service call`` takes for
``/plan_orientation`` (``{name: bracket, outline: {points: [{x: 0.0, y: 0.0}, ...]}}``, metres,
part frame; the whole request ``{part: {...}}`` is read too), or is a DXF drawing with one closed
contour, read as ``orienter part import`` reads it (``--units`` for a drawing without units; the
part is named after the file).  The plan is made in this process
with the planner's defaults (Algorithm A, Rao 1993, Sec. 3.1.1; the length tolerance of
``config/planner.yaml``), no ROS graph needed, and drawn by ``viz.orientation_plots``: d and
Gamma with the plan's squeezes, the outline at the final orientation between the jaws.  A part
with arcs (``bulges``) gets the curved parts' figure instead (``viz.curved_plots``: d, Gamma and
the push-grasp function with their ramps shaded, both plans by Algorithm A', Rao 1993, Secs.
3.2-3.4).
"""

from __future__ import annotations

import math
from pathlib import Path
import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.message_yaml import FieldError, set_message_fields, values_from_yaml
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.cad_outline import read_dxf_outline, UNIT_NAMES
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL
from orienter_nodes.geometry.gp_part import GPPart
from orienter_nodes.nodes.conversions import part_geometry
from orienter_nodes.planning.algorithm_a_prime import plan_step_ramp
from orienter_nodes.planning.orient import plan_orientation
from orienter_nodes.planning.push_grasp import plan_push_grasp, push_grasp_function
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.step_ramp import squeeze_function

HELP = 'plot the orienting plan of your own part (a PartShape YAML file or a DXF drawing)'
DESCRIPTION = __doc__.split('\n\n')[1]

#: The planner's ``symmetry_tolerance`` (rad, ``config/planner.yaml``).
SYMMETRY_TOL = 1e-5
#: Most outline points a part file may hold.
MAX_POINTS = 100_000


def add_arguments(parser) -> None:
    parser.add_argument('part_file', help="YAML file with one PartShape ('-': standard input), "
                        'or a DXF drawing (.dxf) with one closed contour')
    parser.add_argument('--units', choices=sorted(UNIT_NAMES), default=None,
                        help='units of a DXF drawing whose header gives none ($INSUNITS 0)')
    parser.add_argument('-o', '--output', default=None,
                        help='PNG to write (default out/orientation_<name>.png)')
    parser.add_argument('--length-tolerance', type=float, default=DEFAULT_LENGTH_TOL,
                        help='m: how exactly the outline is known; points and widths closer '
                        f'are one (default {DEFAULT_LENGTH_TOL:g}, the planner\'s)')
    parser.add_argument('--angular-tolerance', type=float, default=0.0,
                        help='rad: gripper-angle error each squeeze must absorb (default 0)')


def read_part(text: str):
    """The ``PartShape`` message of a part file's text (``FieldError`` when it does not fit)."""
    from orienter_interfaces.msg import PartShape
    values = values_from_yaml(text)
    if isinstance(values, dict) and set(values) == {'part'}:
        values = values['part']                     # a whole PlanOrientation request
    if not isinstance(values, dict):
        raise FieldError('a part file holds one PartShape mapping: {name: ..., outline: '
                         '{points: [{x: ..., y: ...}, ...]}}')
    part = PartShape()
    set_message_fields(part, values)
    return part


def read_geometry(args) -> tuple[str, object, object] | None:
    """(name, outline, bulges) of the part file (a DXF drawing or a PartShape YAML); None when
    the file cannot be read (the reason is on stderr); InputError for a bad part."""
    if Path(args.part_file).suffix.lower() == '.dxf':
        outline, bulges, _ = read_dxf_outline(args.part_file, args.units)
        return Path(args.part_file).stem, outline, bulges
    text = sys.stdin.read() if args.part_file == '-' else _read(args.part_file)
    if text is None:
        return None
    part = read_part(text)
    name = part.name or ('part' if args.part_file == '-' else Path(args.part_file).stem)
    return (name, *part_geometry(part, f"outline of part '{name}'", MAX_POINTS))


def main(args) -> int:
    try:
        read = read_geometry(args)
        if read is None:
            return EXIT_BAD_INPUT
        name, outline, bulges = read
        path = args.output or Path('out') / f'orientation_{name}.png'
        if any(b != 0.0 for b in bulges):
            return _plot_curved(GPPart.from_bulges(outline, bulges), name, path, args)
        squeeze = SqueezeFunction(convex_hull(outline), symmetry_tol=SYMMETRY_TOL,
                                  length_tol=args.length_tolerance)
        plan = plan_orientation(squeeze, angle_tolerance=args.angular_tolerance)
    except InputError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    from orienter_nodes.viz.orientation_plots import plot_diameter_and_squeeze
    path = plot_diameter_and_squeeze(squeeze, path, plan, name=name, outline=outline)
    angles = ', '.join(f'{math.degrees(b):.1f}' for b in plan.gripper_angles)
    print(f"part '{name}': {len(squeeze.hull)}-vertex hull, {plan.length} squeeze(s) at "
          f'{angles} deg, final width {plan.final_width * 1000:.3f} mm, period '
          f'{math.degrees(plan.period):.1f} deg')
    print(f'figure: {path}')
    return 0


def _plot_curved(part: GPPart, name: str, path: Path, args) -> int:
    """The curved parts' figure of ``part`` (squeeze and push-grasp plans) at ``path``."""
    fn, diameter = squeeze_function(part, args.length_tolerance, SYMMETRY_TOL)
    push = push_grasp_function(part, length_tol=args.length_tolerance, symmetry_tol=SYMMETRY_TOL)
    plans = [plan_step_ramp(fn, diameter=diameter, angle_tolerance=args.angular_tolerance),
             plan_push_grasp(part, angle_tolerance=args.angular_tolerance,
                             length_tol=args.length_tolerance, symmetry_tol=SYMMETRY_TOL)]
    from orienter_nodes.viz.curved_plots import plot_curved_plans
    path = plot_curved_plans(path, name, diameter, fn, plans[0], push, plans[1],
                             outline=part.sample())
    for action, plan in zip(('squeeze', 'push-grasp'), plans):
        angles = ', '.join(f'{math.degrees(b):.1f}' for b in plan.gripper_angles) or 'none'
        print(f"part '{name}': {len(plan.gripper_angles)} {action}(s) at {angles} deg, period "
              f'{math.degrees(plan.period):.1f} deg')
    print(f'figure: {path}')
    return 0


def _read(path: str) -> str | None:
    try:
        return Path(path).read_text()
    except OSError as exc:
        print(f'error: cannot read the part file: {exc}', file=sys.stderr)
        return None
