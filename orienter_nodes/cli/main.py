"""``orienter``: drive the cell from a shell with ros2cli's verbs, and plot a part's plan.

The ROS 2 command line (ros2cli) is not installable here, so this client reproduces the verbs
integrators use, with ros2cli's argument order, YAML syntax and printout:

    orienter service call /plan_orientation orienter_interfaces/srv/PlanOrientation \\
        "{part: {name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0}, \\
          {x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}}"
    orienter action send_goal /gripper/execute_plan orienter_interfaces/action/ExecutePlan \\
        "{gripper_angles: [0.0]}" --feedback
    orienter topic echo /jaw_width --once          orienter topic hz /jaw_width
    orienter param get /planner max_part_size      orienter node info /gripper
    orienter interface show orienter_interfaces/srv/PlacePart
    orienter plot my_part.yaml          (the orienting plan of a part file, as a PNG)
    orienter bag record -a -o run1 / orienter bag info run1 / orienter bag play run1 --rate 2
    orienter diagnostics [--once]
    orienter part import plate.dxf      (the PartShape of a DXF drawing's outline)
    orienter catalogue check parts.yaml (report.md and figures in out/catalogue)
    orienter catalogue suggest parts.yaml (the smallest chamfer that separates twins)

Unlike ros2cli it never waits forever for the graph: ``--timeout`` bounds discovery and each
answer (exit status 2, with the ROS_DOMAIN_ID searched), a wrong type or YAML is exit status 3.
"""

from __future__ import annotations

import argparse
import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.message_yaml import FieldError
from orienter_nodes.cli.verb import (
    action_info, action_list, action_send_goal, bag_info, bag_play, bag_record,
    catalogue_check, catalogue_suggest, diagnostics,
    interface_list, interface_show, node_info, node_list, param_describe, param_dump, param_get,
    param_list, param_load, param_set, part_import, plot, service_call, service_find,
    service_list, service_type, topic_echo, topic_hz, topic_info, topic_list, topic_pub,
    topic_type)

COMMANDS = {
    'action': ('list actions, show one, send a goal', {
        'info': action_info, 'list': action_list, 'send_goal': action_send_goal}),
    'interface': ('list or show message, service and action definitions', {
        'list': interface_list, 'show': interface_show}),
    'node': ('list nodes or show one', {'info': node_info, 'list': node_list}),
    'param': ("read and change nodes' parameters", {
        'describe': param_describe, 'dump': param_dump, 'get': param_get, 'list': param_list,
        'load': param_load, 'set': param_set}),
    'service': ('call, find or list services', {
        'call': service_call, 'find': service_find, 'list': service_list,
        'type': service_type}),
    'topic': ('echo, publish, measure or list topics', {
        'echo': topic_echo, 'hz': topic_hz, 'info': topic_info, 'list': topic_list,
        'pub': topic_pub, 'type': topic_type}),
    'plot': ('plot the orienting plan of a part file', plot),
    'part': ('import a part outline from CAD', {'import': part_import}),
    'catalogue': ("check a catalogue of parts, suggest changes for the sensor's twins",
                  {'check': catalogue_check, 'suggest': catalogue_suggest}),
    'bag': ('record, describe or replay rosbag2 bags (MCAP)',
            {'record': bag_record, 'info': bag_info, 'play': bag_play}),
    'diagnostics': ("show the nodes' /diagnostics live", diagnostics),
}
"""command -> (its help line, {verb: verb module}, or the module of a command without verbs);
a new verb is a module and one entry here."""


def _choices(names) -> str:
    return '{' + ','.join(names) + '}'


def build_parser() -> argparse.ArgumentParser:
    """``orienter <command> <verb>``: each verb parser filled by its module's add_arguments."""
    parser = argparse.ArgumentParser(
        prog='orienter', description=__doc__.split('\n\n')[0],
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split('\n\n', 1)[1])
    commands = parser.add_subparsers(dest='command', required=True, metavar=_choices(COMMANDS))
    for command, (command_help, verbs) in COMMANDS.items():
        if not isinstance(verbs, dict):             # a command without verbs
            command_parser = commands.add_parser(command, help=verbs.HELP,
                                                 description=verbs.DESCRIPTION)
            verbs.add_arguments(command_parser)
            command_parser.set_defaults(func=verbs.main)
            continue
        command_parser = commands.add_parser(command, help=command_help)
        verb_parsers = command_parser.add_subparsers(dest='verb', required=True,
                                                     metavar=_choices(verbs))
        for verb, module in verbs.items():
            verb_parser = verb_parsers.add_parser(verb, help=module.HELP,
                                                  description=module.DESCRIPTION)
            module.add_arguments(verb_parser)
            verb_parser.set_defaults(func=module.main)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``orienter`` executable; returns the verb's exit status."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except FieldError as exc:
        print(f'error: {exc}', file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:                         # output piped into head & co.
        sys.stdout = None
        return 0


if __name__ == '__main__':
    sys.exit(main())
