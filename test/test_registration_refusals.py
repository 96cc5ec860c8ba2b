"""Bad requests are refused with a reason; the admissible region {M > d_s} (Rao 1993,
Sec. 3.6.4)."""

import itertools
import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import l_shape
from orienter_nodes.planning.registration import place_registration_mark
from orienter_nodes.planning.rod_mark import place_rod_mark

SQUARE = [(0, 0), (1, 0), (1, 1), (0, 1)]
POSES = [(0, 0, 0), (1, 0, 1), (0, 2, 2.5)]


@pytest.mark.parametrize('outline, match', [
    ([(0, 0), (1, 1), (1, 0), (0, 1)], 'crosses itself'),
    ([(0, 0), (1, 1), (2, 2)], 'collinear'),
    ([(0, 0), (1, 0), (float('nan'), 1)], 'NaN'),
    ([(0, 0, 0), (1, 0, 0), (0, 1, 0)], r'\(x, y\)'),
    ([(0, 0), (0, 0), (0, 0)], 'distinct points'),
    ('square', 'points'),
])
def test_bad_outlines(outline, match):
    with pytest.raises(InputError, match=match):
        place_registration_mark(outline, POSES)


def test_too_many_vertices_and_poses():
    t = np.linspace(0, 2 * math.pi, 30, endpoint=False)
    with pytest.raises(InputError, match='at most 10'):
        place_registration_mark(np.c_[np.cos(t), np.sin(t)], POSES, max_vertices=10)
    poses = [(i, 0, 0.1 * i) for i in range(5)]
    with pytest.raises(InputError, match='at most 4'):
        place_registration_mark(SQUARE, poses, max_poses=4)


@pytest.mark.parametrize('poses, match', [
    ([(0, 0, 0)], 'at least 2'),
    ([(0, 0, 0), (1, 1, 1), (0, 0, 2 * math.pi)], 'poses 0 and 2 are the same'),
    ([(0, 0, 0), (1, float('inf'), 1)], 'NaN or infinite'),
    ([(0, 0), (1, 1)], r'\(x, y, psi\)'),
])
def test_bad_poses(poses, match):
    with pytest.raises(InputError, match=match):
        place_registration_mark(SQUARE, poses)


@pytest.mark.parametrize('accuracy', [-1.0, float('nan'), 'x'])
def test_bad_sensor_accuracy(accuracy):
    with pytest.raises(InputError, match='sensor accuracy'):
        place_registration_mark(SQUARE, POSES, sensor_accuracy=accuracy)


def test_bad_rods():
    with pytest.raises(InputError, match='length'):
        place_rod_mark(0.0, POSES)
    with pytest.raises(InputError, match='coincide'):
        place_registration_mark([(1, 1), (1, 1)], POSES)


def brute_envelope(points, poses):
    """min over pose pairs of |T_i p - T_j p|^2, straight from T p = R(psi) p + (x, y)."""
    px, py = points[:, 0], points[:, 1]
    images = [np.column_stack([x + math.cos(psi) * px - math.sin(psi) * py,
                               y + math.sin(psi) * px + math.cos(psi) * py])
              for x, y, psi in poses]
    return np.min([((a - b) ** 2).sum(axis=1) for a, b in itertools.combinations(images, 2)],
                  axis=0)


def test_admissible_region_predicate_and_area():
    thickness = 0.4
    part = l_shape(1.0, 1.0, thickness)                 # non-convex part
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.6, 0.6, (4000, 2))
    # Inside the L, by hand: its bounding box minus the square beyond the inner corner.
    lo, hi = part.min(axis=0), part.max(axis=0)
    corner = lo + thickness
    inside = np.all((pts > lo) & (pts < hi), axis=1) & ~np.all(pts > corner, axis=1)
    values = brute_envelope(pts, POSES)
    best = place_registration_mark(part, POSES).min_separation
    areas = []
    for accuracy in (0.0, 0.5 * best, 0.9 * best, 1.01 * best):
        r = place_registration_mark(part, POSES, sensor_accuracy=accuracy, region_resolution=200)
        expected = inside & (values > accuracy ** 2)
        clear = np.abs(values - accuracy ** 2) > 1e-9   # round-off cannot flip these points
        assert np.count_nonzero(~clear) <= 2
        assert np.array_equal(r.region.contains(pts)[clear], expected[clear])
        assert r.admissible == (accuracy < best)
        areas.append(r.region.area)
        # Monte Carlo estimate of the same area agrees within the raster's stated error.
        box = 1.2 * 1.2
        mc = box * np.count_nonzero(expected) / len(pts)
        assert abs(r.region.area - mc) < 0.05
    assert areas[0] == pytest.approx(1.0 - 0.6 * 0.6, abs=4 * 4 * r.region.cell_size)
    assert areas == sorted(areas, reverse=True) and areas[-1] == 0.0
