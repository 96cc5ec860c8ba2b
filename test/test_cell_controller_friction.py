"""The cell controller says, when a SHAPE+POSE feed starts on jaws with friction, that its
recognition and verification assume frictionless jaws (Rao 1993, Ch. 2 and Sec. 3.6), while
its plans are made for the friction; a POSE feed, frictionless jaws and unreachable stations
stay silent."""

import pytest

from orienter_nodes.cell.feeder import POSE, SHAPE_POSE, StageFailure
from orienter_nodes.cell.flow import Reason
from orienter_nodes.nodes.cell_controller_node import CellControllerNode


class _Controller:
    """What ``_warn_of_friction`` uses of the node: its parameters, ports and logger."""

    def __init__(self, mode, friction):
        self.params, self.warnings = {'mode': mode}, []
        self._friction = friction

    @property
    def ports(self):
        return self

    def friction(self):
        if isinstance(self._friction, Exception):
            raise self._friction
        return self._friction

    def get_logger(self):
        return self

    def warning(self, message):
        self.warnings.append(message)


@pytest.mark.parametrize('mode,friction,warned', [
    (SHAPE_POSE, 0.1, True), (SHAPE_POSE, 0.0, False), (POSE, 0.1, False),
    (SHAPE_POSE, StageFailure(Reason.STATION_FAILURE, 'station 0 is not up'), False)])
def test_a_shape_pose_feed_on_jaws_with_friction_warns_what_to_expect(mode, friction, warned):
    controller = _Controller(mode, friction)
    CellControllerNode._warn_of_friction(controller)
    assert bool(controller.warnings) == warned
    if warned:
        text = controller.warnings[0]
        assert 'contact_friction up to 0.1' in text and 'unrecognized' in text
