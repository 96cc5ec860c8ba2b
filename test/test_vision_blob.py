"""Sub-pixel mark centroid on synthetic images."""

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.vision.blob import MarkNotFound, find_mark
from orienter_nodes.vision.render import CameraModel, RenderSettings, pose_points, render_part

CAM = CameraModel()
PART = np.array([(-0.03, -0.02), (0.03, -0.02), (0.035, 0.015), (-0.02, 0.025)])


def centroid_errors(settings, trials, seed):
    rng = np.random.default_rng(seed)
    errors = []
    for _ in range(trials):
        pose = (*rng.uniform(-0.05, 0.05, 2), rng.uniform(0, 2 * np.pi))
        mark = rng.uniform(-0.012, 0.012, 2)
        img = render_part(PART, pose, mark, camera=CAM, settings=settings, rng=rng)
        blob = find_mark(img, settings.mark_threshold)
        true = CAM.world_to_image(pose_points([mark], pose))[0]
        errors.append(np.hypot(blob.u - true[0], blob.v - true[1]))
    return np.array(errors)


def test_noiseless_centroid_is_sub_pixel():
    err = centroid_errors(RenderSettings(noise_sigma=0.0), 30, 1)
    assert err.max() < 0.1 and err.mean() < 0.03


def test_default_noise_centroid_error():
    err = centroid_errors(RenderSettings(), 50, 2)
    assert err.max() < 0.25 and err.mean() < 0.1


def boundary_mark_errors(noise, trials, seed):
    """Marks centred on the part's vertices and edges: half the disc over the table."""
    rng = np.random.default_rng(seed)
    settings = RenderSettings(noise_sigma=noise)
    errors = []
    for t in range(trials):
        pose = (*rng.uniform(-0.05, 0.05, 2), rng.uniform(0, 2 * np.pi))
        i = t % len(PART)
        a, b = PART[i], PART[(i + 1) % len(PART)]
        s = 0.0 if t % 2 == 0 else rng.uniform(0.1, 0.9)       # a vertex, then an edge point
        mark = a + s * (b - a) + rng.uniform(-0.0005, 0.0005, 2)
        img = render_part(PART, pose, mark, camera=CAM, settings=settings, rng=rng)
        blob = find_mark(img, settings.mark_threshold, blur_sigma=settings.blur_sigma)
        true = CAM.world_to_image(pose_points([mark], pose))[0]
        errors.append(np.hypot(blob.u - true[0], blob.v - true[1]))
    return np.array(errors)


@pytest.mark.parametrize('noise', [0.0, 3.0])
def test_marks_on_edges_and_vertices_are_not_pulled_toward_the_part(noise):
    err = boundary_mark_errors(noise, 40, 5)
    assert err.max() < 0.25 and err.mean() < 0.1


def test_no_mark_is_refused():
    img = render_part(PART, (0, 0, 0), None, camera=CAM, rng=np.random.default_rng(0))
    with pytest.raises(MarkNotFound, match='no mark'):
        find_mark(img, RenderSettings().mark_threshold)
    with pytest.raises(InputError, match='2-D'):
        find_mark(np.zeros((3, 4, 3), dtype=np.uint8), 100.0)
    with pytest.raises(InputError, match='blur'):
        find_mark(img, 100.0, blur_sigma=-1.0)
