"""The shared node glue: parameter descriptors, polygon conversion; the orientation service's
plan cache."""

import numpy as np
import pytest
from orienter_interfaces.srv import PlanOrientation

from orienter_nodes.errors import InputError
from orienter_nodes.geometry import shapes
from orienter_nodes.nodes import orientation_service
from orienter_nodes.nodes.common import Param, PART_LIMITS
from orienter_nodes.nodes.conversions import part_msg, polygon_msg, polygon_to_array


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


class _SilentNode:
    """Stands in for the rclpy node: the handler asks it for a logger, ``guarded`` for the name
    its ``/diagnostics`` counts go under."""

    def get_logger(self):
        return self

    def get_fully_qualified_name(self):
        return '/silent'

    def debug(self, message):
        pass

    warning = error = debug


def _orientation_handler(cache_size):
    params = {p.name: p.default for p in orientation_service.PARAMS + PART_LIMITS}
    params['plan_cache_size'] = cache_size
    return orientation_service._OrientationHandler(_SilentNode(), params)


def _plan_request(outline):
    return PlanOrientation.Request(part=part_msg('part', outline))


def test_plan_cache_answers_a_repeated_part_and_stores_no_refusal():
    handler = _orientation_handler(2)
    rect, tri = shapes.rectangle(0.04, 0.02), shapes.triangle_345(0.01)
    answers = [handler.handle(_plan_request(p), PlanOrientation.Response())
               for p in (rect, tri, rect)]
    assert [a.success for a in answers] == [True] * 3
    assert list(answers[2].gripper_angles) == list(answers[0].gripper_angles)
    info = handler.plan_cache.cache_info()
    assert (info.hits, info.misses, info.currsize) == (1, 2, 2)
    refused = handler.handle(_plan_request([(0, 0), (1, 1), (2, 2)]),
                             PlanOrientation.Response())
    assert not refused.success and 'one line' in refused.message
    assert handler.plan_cache.cache_info().currsize == 2       # the refusal is not stored


def test_plan_cache_of_size_zero_plans_every_time():
    handler = _orientation_handler(0)
    for _ in range(2):
        assert handler.handle(_plan_request(shapes.rectangle(0.04, 0.02)),
                              PlanOrientation.Response()).success
    info = handler.plan_cache.cache_info()
    assert (info.hits, info.misses, info.currsize) == (0, 2, 0)


def test_refusals_name_the_parameter_that_bounds_them():
    big = polygon_msg(shapes.regular_polygon(8, 0.02))
    with pytest.raises(InputError, match=r'at most 5 are accepted \(parameter recognition_max'):
        polygon_to_array(big, 'outline', 5, 'recognition_max_outline_points')
