"""The belt: arrivals from the mix at the rate, random poses, hand-overs that keep orientation."""

import math

import numpy as np
import pytest

from orienter_nodes.cell.belt import Belt, BeltLayout, handover, in_line, SENSING_SPOT
from orienter_nodes.cell.catalogue import part_outline, select
from orienter_nodes.errors import InputError
from orienter_nodes.geometry.shapes import rectangle, regular_polygon

MIX = {'rect': rectangle(0.04, 0.02), 'square': regular_polygon(4, 0.02),
       'hexagon': regular_polygon(6, 0.02)}


def test_arrivals_follow_the_weights_and_the_rate():
    belt = Belt(MIX, [1.0, 2.0, 5.0], arrival_rate=4.0, seed=9)
    arrivals = [belt.draw() for _ in range(4000)]
    assert [a.part_id for a in arrivals] == list(range(4000))
    times = np.array([a.time for a in arrivals])
    assert np.all(np.diff(times) > 0)
    assert np.mean(np.diff(times)) == pytest.approx(0.25, rel=0.06)
    share = {n: sum(a.name == n for a in arrivals) / 4000 for n in MIX}
    for name, expected in zip(MIX, (1 / 8, 2 / 8, 5 / 8)):
        assert share[name] == pytest.approx(expected, abs=0.03)


def test_every_arrival_is_centred_near_the_sensing_spot_at_a_random_orientation():
    spot = (0.3, -0.1)
    belt = Belt(MIX, arrival_rate=1.0, position_spread=0.004,
                layout=BeltLayout(spot, ((1.0, 0.0),)), seed=1)
    psis = []
    for _ in range(500):
        a = belt.draw()
        c, s = math.cos(a.pose[2]), math.sin(a.pose[2])
        centroid = np.mean(a.outline, axis=0) @ np.array([[c, s], [-s, c]]) + a.pose[:2]
        assert np.all(np.abs(centroid - spot) <= 0.004 + 1e-12)
        psis.append(a.pose[2])
    counts, _ = np.histogram(psis, bins=8, range=(0, 2 * math.pi))
    assert counts.min() > 30          # uniform: 62.5 expected per bin


def test_a_handover_keeps_the_orientation_and_the_offset_from_the_station_centre():
    layout = in_line(3, 0.25)
    rng = np.random.default_rng(4)
    for _ in range(50):
        pose = (rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(0, 2 * math.pi))
        at_1 = handover(pose, SENSING_SPOT, 1, layout)
        at_2 = handover(at_1, 1, 2, layout)
        assert at_1[2] == pose[2] == at_2[2]
        assert at_1[:2] == pytest.approx((pose[0] + 0.5, pose[1]))
        assert at_2[:2] == pytest.approx((pose[0] + 0.75, pose[1]))
        assert handover(at_2, 2, SENSING_SPOT, layout) == pytest.approx(pose)


def test_bad_mixes_stations_and_poses_are_refused_with_the_reason():
    for kwargs in ({'weights': [1.0]}, {'weights': [0, 0, 0]}, {'weights': [1, -1, 1]},
                   {'arrival_rate': 0.0}, {'position_spread': math.inf}):
        with pytest.raises(InputError):
            Belt(MIX, **kwargs)
    with pytest.raises(InputError):
        Belt({})
    with pytest.raises(InputError, match='no station 3'):
        handover((0, 0, 0), 0, 3, in_line(3))
    with pytest.raises(InputError, match='finite'):
        handover((0, math.nan, 0), 0, 1, in_line(3))


def test_catalogue_entries_are_checked():
    assert part_outline('sq', {'regular_polygon': {'sides': 4, 'circumradius': 0.02}}).shape == \
        (4, 2)
    for bad in ({'polygon': [[0, 0], [1, 0]], 'regular_polygon': {}}, {'circle': 1},
                {'regular_polygon': {'sides': 4}}):
        with pytest.raises(InputError):
            part_outline('bad', bad)
    with pytest.raises(InputError, match='unknown part'):
        select(MIX, ['rect', 'disc'])
    assert list(select(MIX, [])) == list(MIX)
