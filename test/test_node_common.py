"""The shared node glue: LRU plan cache, parameter descriptors, polygon conversion."""

import numpy as np
import pytest

from orienter_nodes.errors import InputError
from orienter_nodes.nodes.common import LruCache, Param, polygon_msg, polygon_to_array


def test_lru_cache_computes_once_and_evicts_the_least_recent():
    calls = []
    cache = LruCache(2)

    def get(key):
        return cache.get_or_compute(key, lambda: calls.append(key) or key * 10)

    assert [get(1), get(2), get(1)] == [10, 20, 10]
    assert calls == [1, 2]
    get(3)                        # evicts 2, the least recently used
    assert get(1) == 10 and calls == [1, 2, 3]
    get(2)
    assert calls == [1, 2, 3, 2]
    assert (cache.hits, cache.misses) == (2, 4)


def test_lru_cache_of_size_zero_always_computes_and_errors_are_not_stored():
    cache = LruCache(0)
    assert [cache.get_or_compute('k', lambda: object()) is not None for _ in range(2)] == [True] * 2
    failing = LruCache(4)

    def boom():
        raise InputError('bad part')

    for _ in range(2):
        with pytest.raises(InputError):
            failing.get_or_compute('k', boom)
    assert failing.misses == 2 and failing.hits == 0


def test_polygon_round_trip_and_size_bound():
    pts = np.array([[0.0, 0.0], [0.5, 0.0], [0.25, 0.75]])
    back = polygon_to_array(polygon_msg(pts))
    assert back.shape == (3, 2) and np.allclose(back, pts)
    assert polygon_to_array(polygon_msg(np.zeros((0, 2)))).shape == (0, 2)
    with pytest.raises(InputError, match='at most 2'):
        polygon_to_array(polygon_msg(pts), max_points=2)


def test_parameter_descriptors_carry_ranges():
    d = Param('rate', 50.0, 'Hz', 1.0, 1000.0).descriptor()
    assert d.floating_point_range[0].from_value == 1.0
    assert d.floating_point_range[0].to_value == 1000.0
    i = Param('n', 3, 'count', 1, 9).descriptor()
    assert (i.integer_range[0].from_value, i.integer_range[0].to_value) == (1, 9)
    assert not Param('flag', True, 'b', 0, 1).descriptor().integer_range
