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


def random_catalogue(n_parts: int, rng: np.random.Generator) -> list[CataloguePart]:
    """A catalogue of ``n_parts`` cell-sized parts: random convex polygons of 3 to 12 vertices
    and 10 to 30 mm (Valtr), one pie slice (arcs) in every 25 and one E4 or E5 pair in every
    50, so that every kind of finding occurs."""
    from orienter_nodes.geometry import gp_shapes, shapes
    parts: list[CataloguePart] = []
    while len(parts) < n_parts:
        k = len(parts)
        if k % 50 == 49 and len(parts) + 2 <= n_parts:
            pair = e4_pair(float(rng.uniform(0.1, 0.9))) if k % 100 == 49 else e5_pair()
            parts += [CataloguePart(f'{p.name}_{k + i}', p.points) for i, p in enumerate(pair)]
        elif k % 25 == 24:
            pie = gp_shapes.pie(float(rng.uniform(0.02, 0.04)), float(rng.uniform(0.2, 0.5)))
            parts.append(CataloguePart(f'pie_{k}', pie.vertices, tuple(pie.bulges)))
        else:
            radius = float(rng.uniform(0.01, 0.03))
            outline = shapes.random_convex_polygon(int(rng.integers(3, 13)), rng, radius)
            parts.append(CataloguePart(f'part_{k}', outline))
    return parts
