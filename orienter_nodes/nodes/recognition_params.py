"""The ``recognition_*`` parameters: limits of every recognition plan made for a request.

The planner's ``plan_recognition`` service and the ``recognizer`` node declare the same set, so
both plan with the same limits (config/planner.yaml, config/recognizer.yaml): size bounds, the
time budget, and the part limits every plan service shares (``common.PART_LIMITS``).
"""

from __future__ import annotations

from orienter_nodes.nodes.common import Param, PART_LIMITS
from orienter_nodes.planning.recognition.optimal import OPTIMAL_MAX_CLIQUE, OPTIMAL_MAX_STATES
from orienter_nodes.planning.recognition.validate import MAX_FACES, MAX_PARTS, MAX_TOTAL_FACES

PREFIX = 'recognition_'
RECOGNITION_PARAMS = (
    Param(PREFIX + 'max_parts', MAX_PARTS,
          'Largest number of candidate parts accepted in one recognition request.', 1, 10_000),
    Param(PREFIX + 'max_faces', MAX_FACES,
          'Largest convex hull (edges) of one candidate part.', 3, 100_000),
    Param(PREFIX + 'max_outline_points', 10_000,
          'Largest number of outline points of one candidate part.', 3, 10_000_000),
    Param(PREFIX + 'max_sensor_tolerance', 0.01,
          'Largest sensor_tolerance (m) a request may ask for.', 0.0, 1.0),
    Param(PREFIX + 'symmetry_tolerance', 1e-5,
          'Angles (rad) within which two squeeze steps count as equal when a part\'s symmetry '
          'period is detected; outlines arrive as float32, so keep it above about 1e-6.',
          1e-12, 1e-2),
    Param(PREFIX + 'optimal_max_clique', OPTIMAL_MAX_CLIQUE,
          "Optimal planner size limit: largest set of stable orientations with equal widths "
          "(the planner is exponential in it); larger sets are refused with 'use suboptimal'.",
          1, 64),
    Param(PREFIX + 'optimal_max_states', OPTIMAL_MAX_STATES,
          'Optimal planner size limit: most candidate sets it may solve (memo size).',
          1, 10_000_000),
    Param(PREFIX + 'max_total_faces', MAX_TOTAL_FACES,
          'Largest number of convex-hull edges of all candidate parts together (parts x '
          'faces): the planning work and memory grow with it (bench/results/recognition.md).',
          3, 1_000_000),
    Param(PREFIX + 'budget', 5.0,
          'Seconds one recognition plan may take; a plan not finished by then is refused with '
          'the reason (and the planning process stopped).', 0.01, 3600.0),
)
"""The ``recognition_*`` parameters."""

PARAMS = RECOGNITION_PARAMS + PART_LIMITS
"""Everything a recognition plan for a request is bounded by: the ``recognition_*`` parameters
and the part limits every plan service shares (``min_part_width``, ``max_coordinate``)."""
