"""The parameters of the ``hex_world`` node (config/hex_world.yaml): sizes, the round protocol's
timeouts (``swarm.gathering``), the stopping rule, the default heuristic and the logging."""

from __future__ import annotations

from orienter_nodes.nodes.common import Param
from orienter_nodes.swarm.heuristics import DEFAULT_HEURISTIC, heuristic_names
from orienter_nodes.swarm.world import STALL_ROUNDS

PARAMS = (
    Param('max_modules', 1000, 'Largest swarm (goal cells, chain cells) a request may use.',
          2, 100_000),
    Param('round_timeout', 2.0,
          'Seconds the world waits for every module\'s intent in a round; if a module that has '
          'not answered by then has lost its process (exited, or left the ROS graph), the run is '
          'aborted and that process\'s modules are named. This bounds how long a killed module '
          'process goes unnoticed.', 0.05, 600.0),
    Param('alive_grace', 20.0,
          'Further seconds, beyond round_timeout, that a late module whose process is still '
          'alive may take before it is declared unresponsive (a loaded machine delays live '
          'modules too).', 0.0, 3600.0),
    Param('assignment_timeout', 30.0,
          'Seconds to wait, before round 1, until every module has acknowledged the assignment '
          'and subscribed to its sensing topic (module processes may still be starting).',
          0.1, 3600.0),
    Param('stall_rounds', STALL_ROUNDS,
          'Consecutive rounds without an accepted move (while incomplete) that end a run as '
          'stalled.', 1, 10_000),
    Param('default_heuristic', DEFAULT_HEURISTIC,
          f'Substrate-path heuristic when a request leaves it empty ({heuristic_names()}).'),
    Param('feedback_every', 1, 'Rounds between two action feedback messages.', 1, 100_000),
    Param('log_every', 50, 'Rounds between two progress lines in the log (0 = none).',
          0, 1_000_000),
    Param('max_logged_violations', 20, 'Violations logged with their reason per run.',
          0, 100_000),
)
