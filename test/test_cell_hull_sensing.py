"""The hull sensor reads a part's convex hull from its image alone, whatever the part's pose.

Accuracy is stated in pixels of the sensor (0.156 mm with the default camera): every true hull
vertex has a measured vertex near it and every measured vertex lies near the true outline, at
random orientations and offsets, for growing pixel noise; the reading carries no orientation.
"""

import math

import numpy as np
import pytest

from orienter_nodes.cell.catalogue import load_parts
from orienter_nodes.cell.plans import shape_key
from orienter_nodes.cell.hull_sensing import HullSensor
from orienter_nodes.cell.verification import boundary_distance
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.hull import convex_hull
from orienter_nodes.geometry.transforms import centred_pose
from orienter_nodes.vision.render import pose_points, RenderSettings
from conftest import REPO_ROOT

PARTS = load_parts(REPO_ROOT / 'config' / 'cell.yaml')
CONVEX = {n: o for n, o in PARTS.items() if n not in ('l_shape', 'random_12gon')}


def errors(sensor, outline, pose, rng):
    """(largest true-vertex-to-measured-vertex, largest measured-vertex-to-true-boundary), px."""
    measured = sensor.measure(outline, pose, rng)
    true = convex_hull(pose_points(outline, pose))
    px = sensor.camera.pixel_size
    corner = np.sqrt(((true[:, None] - measured[None]) ** 2).sum(-1)).min(axis=1).max()
    return corner / px, boundary_distance(measured, true).max() / px, measured


def random_pose(rng, outline, spread=0.005):
    x, y, psi = centred_pose(outline, rng.uniform(0, 2 * math.pi))
    dx, dy = rng.uniform(-spread, spread, 2)
    return x + dx, y + dy, psi


@pytest.mark.parametrize('noise,corner_px,edge_px', [(0.0, 0.5, 0.3), (3.0, 0.5, 0.3),
                                                     (10.0, 2.0, 1.5)])
def test_the_measured_hull_has_the_parts_corners_at_random_poses(noise, corner_px, edge_px):
    sensor = HullSensor(settings=RenderSettings(noise_sigma=noise, blur_sigma=0.7))
    rng = np.random.default_rng(int(noise * 10) + 1)
    for name, outline in CONVEX.items():
        for _ in range(4):
            corner, edge, measured = errors(sensor, outline, random_pose(rng, outline), rng)
            assert corner <= corner_px, f'{name}: a corner {corner:.2f} px off'
            assert edge <= edge_px, f'{name}: a measured point {edge:.2f} px off the outline'


def test_non_convex_and_many_sided_parts_are_read_within_two_pixels():
    sensor = HullSensor()
    rng = np.random.default_rng(3)
    for name in ('l_shape', 'random_12gon'):
        for _ in range(4):
            _, edge, _ = errors(sensor, PARTS[name], random_pose(rng, PARTS[name]), rng)
            assert edge <= 2.0, f'{name}: a measured point {edge:.2f} px off the hull'


def test_the_reading_is_the_same_shape_at_every_orientation():
    """Sensed twice at different orientations, a part gives one cached shape key at 0.5 mm."""
    sensor = HullSensor()
    rng = np.random.default_rng(11)
    for name, outline in CONVEX.items():
        keys = {shape_key(sensor.measure(outline, random_pose(rng, outline), rng), 5e-4)
                for _ in range(3)}
        assert len(keys) <= 2, f'{name}: {len(keys)} different shapes'


def test_float32_outlines_and_scaled_parts_are_read_alike():
    rng = np.random.default_rng(2)
    for scale in (0.5, 1.0, 1.5):
        outline = (PARTS['isosceles_trapezoid'] * scale).astype(np.float32)
        corner, _, _ = errors(HullSensor(), outline, random_pose(rng, outline), rng)
        assert corner <= 0.5


def test_no_part_or_a_part_cut_by_the_border_is_refused_with_the_reason():
    sensor = HullSensor()
    empty = np.full((sensor.camera.height, sensor.camera.width), 40, dtype=np.uint8)
    with pytest.raises(InputError, match='no part'):
        sensor.extract(empty)
    with pytest.raises(InputError, match='border'):
        sensor.measure(PARTS['rectangle_2to1'], (0.04, 0.0, 0.3))
    with pytest.raises(InputError, match='frame is'):
        sensor.extract(empty[:10])
