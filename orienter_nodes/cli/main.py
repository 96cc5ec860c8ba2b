"""``orienter``: call the cell's services, watch its topics and plot a part's plan from a shell.

The ROS 2 command line (ros2cli) is not installable here, so this client reproduces the two verbs
cell software scripts most, with the same YAML request syntax and the same printout:

    orienter service call /plan_orientation orienter_interfaces/srv/PlanOrientation \\
        "{part: {name: square, outline: {points: [{x: 0.0, y: 0.0}, {x: 0.02, y: 0.0}, \\
          {x: 0.02, y: 0.02}, {x: 0.0, y: 0.02}]}}}"
    orienter topic echo /jaw_width --once
    orienter service list / orienter topic list
    orienter plot my_part.yaml          (the orienting plan of a part file, as a PNG)
    orienter bag record -a -o run1 / orienter bag info run1 / orienter bag play run1 --rate 2
    orienter diagnostics [--once]
    orienter part import plate.dxf      (the PartShape of a DXF drawing's outline)

Unlike ``ros2 service call`` it never waits forever: ``--timeout`` bounds discovery and the call,
and a timeout exits with status 2.
"""

from __future__ import annotations

import argparse
import sys

from orienter_nodes.cli import EXIT_BAD_INPUT
from orienter_nodes.cli.message_yaml import FieldError
from orienter_nodes.cli.verb import (bag_info, bag_play, bag_record, diagnostics, part_import,
                                    plot, service_call, service_list, topic_echo, topic_list)

COMMANDS = {
    'service': ('call or list services', {'call': service_call, 'list': service_list}),
    'topic': ('echo or list topics', {'echo': topic_echo, 'list': topic_list}),
    'plot': ('plot the orienting plan of a part file', plot),
    'part': ('import a part outline from CAD', {'import': part_import}),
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


if __name__ == '__main__':
    sys.exit(main())
