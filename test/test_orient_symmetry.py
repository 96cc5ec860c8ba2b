"""Exact symmetry and the period of Gamma (T_r = 2 pi / (r (1 + r mod 2)): Rao 1993, Ch. 3)."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.planning.squeeze import SqueezeFunction
from orienter_nodes.planning.symmetry import (rotational_symmetry_order, smallest_cyclic_shift,
                                              squeeze_period)


def polygon_from_edges(lengths, directions):
    e = np.asarray(lengths)[:, None] * np.stack([np.cos(directions), np.sin(directions)], axis=1)
    return np.cumsum(e, axis=0)


def alternating(r, long=1.3, short=0.7):
    """Convex 2r-gon with edges long, short, ... at turns of pi / r: exactly r-fold symmetric."""
    return polygon_from_edges([long, short] * r, np.arange(2 * r) * math.pi / r)


@pytest.mark.parametrize('r, period', [(1, math.pi), (2, math.pi), (3, math.pi / 3),
                                       (4, math.pi / 2), (5, math.pi / 5), (6, math.pi / 3)])
def test_ch3_squeeze_period(r, period):
    assert squeeze_period(r) == pytest.approx(period)


@pytest.mark.parametrize('k', range(3, 13))
def test_regular_polygons_are_k_fold(k):
    hull = convex_hull(shapes.regular_polygon(k, 0.3, phase=0.1 * k))
    assert rotational_symmetry_order(hull) == k
    assert SqueezeFunction(hull).period == pytest.approx(squeeze_period(k), abs=1e-12)


@pytest.mark.parametrize('r', [2, 3, 4, 5])
def test_non_regular_r_fold_polygons(r):
    squeeze = SqueezeFunction.from_outline(alternating(r))
    assert squeeze.symmetry_order == r
    assert squeeze.period == pytest.approx(squeeze_period(r), abs=1e-12)
    phi = np.random.default_rng(r).uniform(0, 2 * math.pi, 500)
    shifted = squeeze(phi + squeeze.period) - squeeze(phi) - squeeze.period
    assert np.abs(np.angle(np.exp(1j * shifted))).max() < 1e-9, 'Rao 1993, Eq. 1.1'


@pytest.mark.parametrize('name', ['rectangle_2to1', 'triangle_345', 'l_shape',
                                  'isosceles_trapezoid', 'random_12gon'])
def test_default_asymmetric_parts(name):
    squeeze = SqueezeFunction.from_outline(shapes.default_part_set()[name])
    expected = 2 if name == 'rectangle_2to1' else 1
    assert squeeze.symmetry_order == expected
    assert squeeze.period == pytest.approx(math.pi, abs=1e-12)


def test_slightly_perturbed_square_is_not_symmetric():
    square = shapes.regular_polygon(4)
    square[0, 0] += 1e-6
    assert rotational_symmetry_order(convex_hull(square)) == 1


def test_d_with_more_symmetry_than_the_part():
    """A 12-gon with r = 1 whose d is that of a regular 12-gon (Rao 1993, Sec. 2.1.2, Thm 4).

    Edge directions every 30 deg with L_j + L_{j+6} = 2: same ANGLES and PARTIALS as the regular
    12-gon, so the same d (the construction of Sec. 2.1.3, Thm 5: move length between parallel
    edges); the differences delta_j = L_j - L_{j+6} close the polygon.
    """
    directions = np.arange(12) * math.pi / 6
    e = np.stack([np.cos(directions[:6]), np.sin(directions[:6])])
    free = np.array([0.4, -0.3, 0.1])
    delta = np.concatenate([free, np.linalg.solve(e[:, 3:5], -e[:, :3] @ free), [0.0]])
    assert np.allclose(e @ delta, 0)
    lengths = np.concatenate([1 + delta / 2, 1 - delta / 2])
    squeeze = SqueezeFunction.from_outline(polygon_from_edges(lengths, directions))
    assert squeeze.symmetry_order == 1
    assert squeeze.symmetry_period == pytest.approx(math.pi)
    assert squeeze.period == pytest.approx(math.pi / 6, abs=1e-12)


def test_smallest_cyclic_shift():
    assert smallest_cyclic_shift([1, 2, 1, 2, 1, 2], 0.0) == 2
    assert smallest_cyclic_shift([1, 2, 3, 1, 2, 3.1], 0.0) == 6
    assert smallest_cyclic_shift([1, 2, 3, 1, 2, 3.1], 0.2) == 3
    assert smallest_cyclic_shift([[1, 5], [1, 6]], [0.0, 0.0]) == 2


@pytest.mark.parametrize('r', [0, -1, 1.5])
def test_bad_symmetry_order_is_refused(r):
    with pytest.raises(InputError, match='integer >= 1'):
        squeeze_period(r)
