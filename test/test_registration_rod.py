"""Rod registration mark by parabola envelopes (Rao 1993, Sec. 3.6.1, Lemmas 24-25, Thm 21)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from orienter_nodes.planning.registration import place_registration_mark
from orienter_nodes.planning.rod_mark import (
    Piece, lower_envelope, merge_envelopes, place_rod_mark, rod_parabolas)


def random_poses(rng, k):
    return np.column_stack([rng.normal(0, 1.0, (k, 2)), rng.uniform(0, 2 * math.pi, k)])


def brute_images(poses, x):
    """Direct min over pairs of |T_i X - T_j X|^2 at rod points x (from the pose definition)."""
    px = poses[:, 0:1] + np.cos(poses[:, 2:3]) * x
    py = poses[:, 1:2] + np.sin(poses[:, 2:3]) * x
    i, j = np.triu_indices(len(poses), 1)
    return ((px[i] - px[j]) ** 2 + (py[i] - py[j]) ** 2).min(axis=0)


@settings(max_examples=60)
@given(seed=st.integers(0, 2 ** 32 - 1), k=st.integers(2, 10), length=st.floats(0.1, 10))
def test_envelope_is_exact_and_small(seed, k, length):
    rng = np.random.default_rng(seed)
    poses = random_poses(rng, k)
    coeffs, _ = rod_parabolas(poses)
    pieces = lower_envelope(coeffs, length)
    n = len(coeffs)
    assert len(pieces) <= 2 * n - 1                                      # Lemma 24
    assert pieces[0].start == 0.0 and pieces[-1].end == pytest.approx(length)
    assert all(a.end == b.start for a, b in zip(pieces, pieces[1:]))
    x = np.linspace(0, length, 2001)
    brute = brute_images(poses, x)
    owner = np.array([next(p.index for p in pieces if p.start <= xx <= p.end) for xx in x])
    own = (coeffs[owner, 0] * x + coeffs[owner, 1]) * x + coeffs[owner, 2]
    assert own == pytest.approx(brute, rel=1e-9, abs=1e-9)
    result = place_rod_mark(length, poses)
    assert result.min_squared_separation >= brute.max() - 1e-9
    assert result.min_squared_separation == pytest.approx(
        brute_images(poses, np.array([result.point[0]]))[0], rel=1e-12, abs=1e-12)
    assert result.point[1] == 0.0 and 0.0 <= result.point[0] <= length


def test_merge_handles_two_crossings():
    """Two parabolas that cross twice: the envelope is g, f, g (Lemma 25's merge assumes one
    crossing)."""
    coeffs = np.array([[1.0, -4.0, 4.0], [0.2, -0.8, 1.8]])   # (x-2)^2 and 0.2 (x-2)^2 + 1
    pieces = merge_envelopes(coeffs, [Piece(0, 4, 0)], [Piece(0, 4, 1)], 1e-12)
    assert [p.index for p in pieces] == [1, 0, 1]
    r = math.sqrt(1.25)
    assert [pieces[0].end, pieces[1].end] == pytest.approx([2 - r, 2 + r])


def test_rotations_about_the_centre_put_the_mark_at_an_end():
    """Rao 1993, Fig. 3.27: poses rotating the rod about its centre."""
    length, poses = 4.0, []
    for t in (0.0, 1.0, 2.5):
        c, s = math.cos(t), math.sin(t)
        poses.append((-2 * c, -2 * s, t))            # end A at -2 (cos t, sin t): centre at 0
    result = place_rod_mark(length, np.array(poses))
    assert result.point[0] in (0.0, length)


def test_pure_translations_make_every_point_equal():
    poses = np.array([[0, 0, 0.3], [1, 1, 0.3], [3, 0, 0.3]])
    result = place_rod_mark(2.0, poses)
    assert result.min_squared_separation == pytest.approx(2.0)


def test_two_point_outline_is_solved_as_a_rod():
    rng = np.random.default_rng(3)
    poses = random_poses(rng, 5)
    a, b = np.array([0.5, -0.2]), np.array([2.0, 1.0])
    r = place_registration_mark([a, b], poses)
    # Same problem in the rod's own frame: end A at the origin along +x.
    theta = math.atan2(*(b - a)[::-1])
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    rod_poses = np.column_stack([poses[:, 0] + c * a[0] - s * a[1],
                                 poses[:, 1] + s * a[0] + c * a[1], poses[:, 2] + theta])
    direct = place_rod_mark(float(np.hypot(*(b - a))), rod_poses)
    assert r.min_squared_separation == pytest.approx(direct.min_squared_separation)
    along = np.dot(np.array(r.point) - a, (b - a) / np.hypot(*(b - a)))
    assert along == pytest.approx(direct.point[0])
