"""The verbs of ``orienter``, one module each (``<command>_<verb>.py``), as in ros2cli.

Every verb module has ``HELP`` (its line in the command's help), ``DESCRIPTION`` (the top of its
own ``--help``, or None), ``add_arguments(parser)`` and ``main(args) -> int`` (the exit status).
"""
