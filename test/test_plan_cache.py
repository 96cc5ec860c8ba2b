"""The orientation service's plan cache: bounded in bytes and entries, keyed by a digest.

The users' report: 256 distinct legal 10^5-point outlines took the planner from 158 MB to
2.14 GB, because the cache kept every outline as its key.
"""

import math
import tracemalloc

import numpy as np

from orienter_nodes.geometry.tolerances import DEFAULT_LENGTH_TOL
from orienter_nodes.nodes import orientation_service
from orienter_nodes.nodes.common import PART_LIMITS
from orienter_nodes.nodes.plan_cache import deep_size, digest, PlanCache
from orienter_nodes.planning.fast_plan import plan_outline


class _SilentNode:
    def get_logger(self):
        return self

    def debug(self, message):
        pass


def handler(**params):
    values = {p.name: p.default for p in orientation_service.PARAMS + PART_LIMITS}
    values.update(params)
    return orientation_service._OrientationHandler(_SilentNode(), values)


def big_outline(seed, n=100_000):
    """A legal outline of ``n`` points: a jittered disc of 2 cm, as float32 (Point32)."""
    rng = np.random.default_rng(seed)
    t = rng.uniform(0, 2 * math.pi, n)
    r = 0.02 * np.sqrt(rng.uniform(0, 1, n))
    return np.stack([r * np.cos(t), r * np.sin(t)]).astype(np.float32).astype(np.float64)


def test_many_large_outlines_stay_within_the_byte_bound_and_a_hit_is_the_same_plan():
    bound = 40_000
    planner = handler(plan_cache_size=100_000, plan_cache_bytes=bound)
    for seed in range(32):
        coordinates = big_outline(seed)
        xs, ys = coordinates.tolist()
        plan = planner._plan(xs, ys, [], 'squeeze', coordinates, 0.0)
        info = planner.plan_cache.cache_info()
        assert info.nbytes <= bound, info
        assert info.currsize >= 1 and info.misses == seed + 1
    assert planner.plan_cache.cache_info().currsize < 32       # the bound dropped some
    again = planner._plan(xs, ys, [], 'squeeze', coordinates, 0.0)
    assert again is plan and planner.plan_cache.cache_info().hits == 1
    assert (again[0].plan, again[1]) == plan_outline(xs, ys, length_tol=DEFAULT_LENGTH_TOL,
                                                     symmetry_tol=1e-5,
                                                     coordinate_rtol=2.0 ** -24)


def test_a_cached_plan_keeps_no_outline_alive():
    planner = handler()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        for seed in range(3):
            coordinates = big_outline(seed)
            xs, ys = coordinates.tolist()
            planner._plan(xs, ys, [], 'squeeze', coordinates, 0.0)
            del coordinates, xs, ys
        kept = tracemalloc.get_traced_memory()[0] - before
    finally:
        tracemalloc.stop()
    assert planner.plan_cache.cache_info().currsize == 3
    assert kept < 200_000, f'{kept} bytes kept for three plans of 10^5-point outlines'


def test_the_key_is_the_float32_outline_and_the_tolerance():
    points = big_outline(1, 100)
    assert digest(points, 0.1) == digest(points.astype(np.float32), 0.1)
    assert digest(points, 0.1) != digest(points, 0.2)
    assert digest(points, 0.1) != digest(points[:, ::-1], 0.1)
    assert digest(points, 0.1) != digest(points.T, 0.1)          # the shape is part of it
    assert len(digest(points, 0.1)) == 16


def test_least_recently_used_goes_first_within_both_bounds():
    cache = PlanCache(max_entries=2, max_bytes=10_000)
    for key in 'abc':
        cache.put(key, (key, 1.0))
        cache.get('a')
    assert len(cache) == 2 and cache.get('a') is not None and cache.get('b') is None
    size = cache.nbytes
    assert size == sum(deep_size(k) + deep_size((k, 1.0)) for k in 'ac') + 2 * 120
    small = PlanCache(max_entries=100, max_bytes=size // 2 + 1)
    for key in 'abc':
        small.put(key, (key, 1.0))
    assert len(small) == 1 and small.get('c') is not None and small.nbytes <= size // 2 + 1


def test_a_value_larger_than_the_bound_or_a_zero_bound_stores_nothing():
    for cache in (PlanCache(10, 100), PlanCache(0, 10_000), PlanCache(10, 0)):
        cache.put('k', tuple(range(1000)))
        assert len(cache) == 0 and cache.nbytes == 0 and cache.get('k') is None
