"""The dissertation's pairs of different parts with one diameter function, sized as cell parts.

* **E4** (Rao 1993, Thm 5, Figs. 2.2-2.3): a triangle ABC and the hexagon BDECGF built from it
  with parameter x (``consistent_parts.triangle_to_hexagon``);
* **E5** (Thm 6, Fig. 2.5, our reading of its two unlabelled vertices): two minimal hexagons P
  and Q, Q being P with the zero-sum edges (1, -1), (3, 2), (-4, -1) reversed.

Both pairs are true twins (Theorem 4): no grasp sequence tells them apart.
"""

from __future__ import annotations

import numpy as np

from orienter_nodes.planning.design.catalogue import CataloguePart
from orienter_nodes.planning.design.consistent_parts import triangle_to_hexagon

E4_TRIANGLE = np.array([[0.0, 0.0], [0.036, 0.0], [0.012, 0.028]])
"""m: a scalene triangle of cell size (none of the default parts)."""
E5_P = np.array([(-4, 9), (-1, 1), (0, 0), (3, 2), (7, 7), (0, 10)], dtype=float)
E5_Q = np.array([(-3, 8), (0, 0), (4, 1), (8, 6), (7, 7), (0, 10)], dtype=float)
"""Fig. 2.5's hexagons in the figure's units."""
E5_UNIT = 2e-3
"""m per unit of Fig. 2.5: P and Q become about 22 mm parts."""


def e4_pair(x: float = 0.4, triangle=E4_TRIANGLE) -> tuple[CataloguePart, CataloguePart]:
    """(triangle ABC, hexagon BDECGF with parameter ``x``), named e4_triangle and e4_hexagon."""
    return (CataloguePart('e4_triangle', np.asarray(triangle, dtype=float)),
            CataloguePart('e4_hexagon', triangle_to_hexagon(triangle, x)))


def e5_pair(unit: float = E5_UNIT) -> tuple[CataloguePart, CataloguePart]:
    """(P, Q) of Fig. 2.5 scaled by ``unit`` (m), named e5_p and e5_q."""
    return CataloguePart('e5_p', E5_P * unit), CataloguePart('e5_q', E5_Q * unit)
