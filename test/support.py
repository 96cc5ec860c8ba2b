"""Test data shared by several test modules (importable: pytest puts test/ on sys.path)."""

import math

import numpy as np

from orienter_nodes.swarm.admissibility import C10, C11, definition3_violation
from orienter_nodes.swarm.lattice import N, NE, S, SE, neighbour


def star_polygon(rng, n, r_min=0.3):
    """Random simple star-shaped (usually non-convex) polygon around the origin, radius <= 1."""
    t = (np.arange(n) + rng.uniform(0.05, 0.95, n)) * 2 * math.pi / n
    r = rng.uniform(r_min, 1.0, n)
    return np.stack([r * np.cos(t), r * np.sin(t)], axis=1)


def random_poses(rng, k):
    """k random rigid poses (x, y, theta): positions ~ N(0, 1), angles uniform."""
    return np.column_stack([rng.normal(0, 1.0, (k, 2)), rng.uniform(0, 2 * math.pi, k)])


def fig_2_7_parts(d1, d2):
    """Rao 1993, Fig. 2.7: equilateral triangle of altitude d1, a house of widths d1 / d2, a
    square of side d2."""
    side = 2 * d1 / math.sqrt(3)
    return {
        'triangle': [(0, 0), (side, 0), (side / 2, d1)],
        'house': [(0, 0), (d2, 0), (d2, 0.7 * d1), (d2 / 2, d1), (0, 0.7 * d1)],
        'square': [(0, 0), (d2, 0), (d2, d2), (0, d2)],
    }


def zoom_grid_search(envelope, poly, feasible, grid, zoom_rounds):
    """Best value of ``envelope`` over a dense grid on ``poly``'s bounding box restricted to
    ``feasible(points)``, then ``zoom_rounds`` finer grids around the best point so far.

    Returns (value, point), point None when no grid point is feasible.  An oracle for exact
    maximisers: independent of how they find their candidates.
    """
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    best_val, best_pt = -math.inf, None
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    for _ in range(zoom_rounds + 1):
        xs = np.linspace(centre[0] - half[0], centre[0] + half[0], grid)
        ys = np.linspace(centre[1] - half[1], centre[1] + half[1], grid)
        pts = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
        pts = pts[feasible(pts)]
        if len(pts):
            vals = envelope(pts)
            k = int(np.argmax(vals))
            if vals[k] > best_val:
                best_val, best_pt = float(vals[k]), pts[k]
        if best_pt is None:
            return best_val, None
        centre, half = best_pt, half * 4.0 / grid
    return best_val, best_pt


def admissible_random_goals(rng, count, sizes=(6, 24)):
    """``count`` random goals (``swarm.goals.random_goal``) that pass the admissibility check."""
    from orienter_nodes.swarm.admissibility import check_admissible
    from orienter_nodes.swarm.goals import random_goal
    found = 0
    while found < count:
        goal = random_goal(rng.randint(*sizes), rng)
        if check_admissible(goal).admissible:
            found += 1
            yield goal


def brute_force_admissible(goal, n):
    """Walter-Welch-Amato Def. 4 by search: is there a simple N/S/NE/SE path c10, c11, ... to the
    last column that Definition 3 admits (canonical frame)?"""
    m = max(x for x, _ in goal)
    stack = [[C10, C11]]
    while stack:
        path = stack.pop()
        if path[-1][0] == m:
            if definition3_violation(path, goal, n) is None:
                return True
            continue
        for k in (N, S, NE, SE):
            nxt = neighbour(path[-1], k)
            if nxt in goal and nxt not in path:
                stack.append(path + [nxt])
    return False
