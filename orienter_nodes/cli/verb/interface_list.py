"""``orienter interface list``: every message, service and action type known here, as
``ros2 interface list`` (installed definitions and the project's ``msg_schemas/``)."""

from orienter_nodes.cli.interfaces import interface_files

HELP = 'list the message, service and action types'
DESCRIPTION = None
HEADINGS = {'msg': 'Messages:', 'srv': 'Services:', 'action': 'Actions:'}


def add_arguments(parser) -> None:
    group = parser.add_mutually_exclusive_group()
    group.add_argument('-m', '--only-msgs', dest='only', action='store_const', const='msg',
                       help='only print messages')
    group.add_argument('-s', '--only-srvs', dest='only', action='store_const', const='srv',
                       help='only print services')
    group.add_argument('-a', '--only-actions', dest='only', action='store_const',
                       const='action', help='only print actions')


def main(args) -> int:
    names = sorted(interface_files())
    for kind, heading in HEADINGS.items():
        if args.only in (None, kind):
            print(heading)
            for name in names:
                if name.split('/')[1] == kind:
                    print(f'    {name}')
    return 0
