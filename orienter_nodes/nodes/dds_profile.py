"""The Fast DDS participant profile of every orienter process: endpoints match without type lookup.

Fast DDS 3 (the middleware of ROS 2 Kilted's ``rmw_fastrtps_cpp``) sends each endpoint's XTypes
type information in discovery and, by default, does not report a remote endpoint whose types
it does not know until it has fetched them from that endpoint's participant over the
TypeLookup service.  If that participant dies or stalls before it answers, the request is not
retired: every later endpoint of the same type, from any process, stays undiscovered (here for
as long as watched, and in a CI run for the rest of the run).  In a cell this is ordinary (a node that exits on a bad
parameter, a node the supervisor kills and restarts): a long-lived client then never again
sees ``/plan_recognition`` of a healthy planner.  ``test/test_dds_profile.py`` reproduces it
with a publisher that freezes right after creating its endpoint.

ROS 2 does not need the type objects: it matches on the type name and checks the type hash it
puts in each endpoint's USER_DATA.  The profile (``fastdds_profile.xml``, next to this module)
sets the participant property ``fastdds.type_propagation`` to ``disabled``; everything else
keeps rmw_fastrtps's defaults.  Participants of other programs, with the default, still match
these (they fall back to the type name when no type information is sent) but keep their own
exposure to the stall; the README's "DDS" section says how to give them the profile too.

``use_project_profile`` is called by every entry point before rclpy starts (node executables,
the orchestrator, the CLI, the tests, the benchmarks); child processes inherit it.  A profile
file the user has already chosen (``FASTDDS_DEFAULT_PROFILES_FILE``) is left alone.
"""

from __future__ import annotations

import os
import pathlib
from typing import MutableMapping

PROFILE_FILE = pathlib.Path(__file__).with_name('fastdds_profile.xml')
"""The project's Fast DDS XML profile (installed with the package)."""

PROFILE_VARIABLES = ('FASTDDS_DEFAULT_PROFILES_FILE', 'FASTRTPS_DEFAULT_PROFILES_FILE')
"""The environment variables Fast DDS reads its default profile file from (the second is the
deprecated spelling, still honoured)."""


def use_project_profile(environ: MutableMapping[str, str] = os.environ) -> str:
    """Point Fast DDS at ``PROFILE_FILE`` unless a profile file is already chosen in
    ``environ``; returns the profile file that applies.  Call before the first participant
    (``rclpy.init``) of the process."""
    for name in PROFILE_VARIABLES:
        if environ.get(name):
            return environ[name]
    environ[PROFILE_VARIABLES[0]] = str(PROFILE_FILE)
    return str(PROFILE_FILE)
