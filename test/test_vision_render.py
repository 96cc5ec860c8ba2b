"""Synthetic mono8 rendering: exact coverage, camera geometry, blur and noise."""

import math

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import polygon_area
from orienter_nodes.geometry.shapes import l_shape, random_convex_polygon
from orienter_nodes.vision.render import (
    CameraModel, RenderSettings, blur, disc_coverage, polygon_coverage, render_part)


def _coverage_case(case):
    """A random convex polygon (seed ``case``), or the non-convex L-shape."""
    if case == 'l_shape':
        return l_shape(120.0, 90.0, 30.0) + [300, 200]
    rng = np.random.default_rng(case)
    return random_convex_polygon(int(rng.integers(3, 15)), rng, radius=60.0) + [320, 240]


@pytest.mark.parametrize('case', [*range(5), 'l_shape'])
def test_polygon_coverage_sums_to_the_area(case):
    poly = _coverage_case(case)
    _, _, cov = polygon_coverage(poly, 640, 480, 8)
    assert np.all((cov >= -1e-12) & (cov <= 1 + 1e-12))
    # Exact along x; along y the midpoint rule over 8 lines per row errs at slanted edges only.
    assert cov.sum() == pytest.approx(abs(polygon_area(poly)), rel=2e-4)


def test_axis_aligned_rectangle_is_exact():
    rect = np.array([(10.25, 20.5), (30.75, 20.5), (30.75, 40.0), (10.25, 40.0)])
    r0, c0, cov = polygon_coverage(rect, 64, 64, 4)
    assert cov.sum() == pytest.approx(20.5 * 19.5, abs=1e-9)
    assert (r0, c0) == (20, 10) and cov[0, 0] == pytest.approx(0.75 * 0.5)


def test_disc_coverage_and_clipping():
    _, _, cov = disc_coverage(np.array([50.3, 40.7]), 6.0, 100, 100, 16)
    assert cov.sum() == pytest.approx(math.pi * 36, rel=1e-3)
    r0, c0, half = disc_coverage(np.array([0.0, 40.0]), 6.0, 100, 100, 16)
    assert c0 == 0 and half.sum() == pytest.approx(math.pi * 18, rel=1e-3)


def test_camera_round_trip_and_orientation():
    cam = CameraModel(640, 480, 0.32, (0.1, -0.05))
    world = np.random.default_rng(1).uniform(-0.1, 0.1, (20, 2))
    assert cam.image_to_world(cam.world_to_image(world)) == pytest.approx(world)
    assert cam.world_to_image([cam.centre])[0] == pytest.approx([320, 240])
    up = cam.world_to_image([(0.1, 0.0)])[0]
    assert up[1] < 240                                         # world y up = image row down


def test_rendered_image_levels_and_mark():
    cam, st = CameraModel(), RenderSettings(noise_sigma=0.0, blur_sigma=0.0)
    part = np.array([(-0.02, -0.01), (0.02, -0.01), (0.02, 0.01), (-0.02, 0.01)])
    img = render_part(part, (0.0, 0.0, 0.0), (0.01, 0.0), camera=cam, settings=st)
    assert img.dtype == np.uint8 and img.shape == (480, 640)
    assert img[0, 0] == 40 and img[240, 300] == 140
    u, v = cam.world_to_image([(0.01, 0.0)])[0]
    assert img[int(v), int(u)] == 250


def test_blur_preserves_mass_and_noise_has_its_sigma():
    img = np.zeros((60, 60), dtype=np.float32)
    img[30, 30] = 1000.0
    out = blur(img, 1.5)
    assert out.sum() == pytest.approx(1000.0, rel=1e-5)
    assert out[30, 30] < 1000.0 / (2 * math.pi * 1.5 ** 2) * 1.01
    st = RenderSettings(noise_sigma=5.0, blur_sigma=0.0, background=100.0)
    img = render_part([(5, 5), (6, 5), (6, 6)], (0, 0, 0), camera=CameraModel(200, 200),
                      settings=st, rng=np.random.default_rng(0)).astype(float)
    assert img.mean() == pytest.approx(100.0, abs=0.1)
    assert img.std() == pytest.approx(5.0, rel=0.05)


@pytest.mark.parametrize('kwargs, match', [
    ({'noise_sigma': -1.0}, 'noise'), ({'blur_sigma': 50.0}, 'blur'),
    ({'supersampling': 0}, 'supersampling'), ({'mark_level': 300.0}, 'mark level'),
    ({'mark_radius': 0.0}, 'mark radius')])
def test_bad_render_settings(kwargs, match):
    with pytest.raises(InputError, match=match):
        RenderSettings(**kwargs)


def test_bad_camera_and_inputs():
    with pytest.raises(InputError, match='image size'):
        CameraModel(0, 480)
    with pytest.raises(InputError, match='field of view'):
        CameraModel(field_of_view=-1.0)
    with pytest.raises(InputError, match='outline'):
        render_part([(0, 0), (1, 1)], (0, 0, 0))
    with pytest.raises(InputError, match='pose'):
        render_part([(0, 0), (1, 0), (0, 1)], (0, 0))


def test_a_part_or_mark_beyond_the_image_arithmetic_is_refused():
    triangle = [(0, 0), (0.02, 0), (0, 0.02)]
    with pytest.raises(InputError, match='the mark .* too far'):
        render_part(triangle, (0.0, 0.0, 0.0), (1e305, 0.0))
    with pytest.raises(InputError, match='the part outline .* too far'):
        render_part(triangle, (1e306, 0.0, 0.0), (0.0, 0.0))
    image = render_part(triangle, (1e300, 0.0, 0.0), (0.0, 0.0))     # far but finite: no part
    assert image.max() < RenderSettings().part_level - 20


def test_the_field_is_the_imaged_rectangle():
    camera = CameraModel(640, 480, 0.32, (0.1, -0.2))
    (x0, x1), (y0, y1) = camera.field()
    assert (x0, x1, y0, y1) == pytest.approx((-0.06, 0.26, -0.32, -0.08))
    corners = camera.image_to_world([[0, 0], [640, 480]])
    assert camera.in_view(corners).all()
    assert not camera.in_view([[0.27, -0.2], [0.1, -0.07]]).any()
