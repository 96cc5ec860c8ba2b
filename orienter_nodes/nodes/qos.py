"""QoS of every topic of the cell, in one place: publishers and subscribers must agree.

All topics are RELIABLE (a reliable publisher also serves best-effort subscribers, so cell
software may subscribe either way); latched data is TRANSIENT_LOCAL so that a late subscriber
still gets the last value.
"""

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy


def reliable(depth: int, latched: bool = False) -> QoSProfile:
    """RELIABLE, KEEP_LAST(depth), TRANSIENT_LOCAL when ``latched`` else VOLATILE."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


JAW_WIDTH = reliable(10)
"""``/jaw_width`` (std_msgs/Float64) and ``/gripper/joint_states``."""

PART_POSE = reliable(1)
"""``/gripper/part_pose``: ground-truth pose; only the newest matters."""

PART_SHAPE = reliable(1, latched=True)
"""``/gripper/part_shape``: the placed part, for subscribers that come later."""

CAMERA_OUTPUT = reliable(5)
"""``camera/image``, ``camera/mark``, ``camera/pose_estimate``."""

SWARM_ASSIGNMENT = reliable(1, latched=True)
"""``hex/assignment``: n, goal and heuristic of the current run."""

SWARM_SENSING = reliable(2)
"""``hex/module_<id>/sensing``: one module's cell and contacts for a round."""

SWARM_TICK = reliable(10)
"""``hex/round``: the round tick."""


def swarm_intent(depth: int = 2) -> QoSProfile:
    """``hex/intent``: latched so an early acknowledgement is not lost; the world subscribes
    with depth = max_modules, each module publishes with depth 2."""
    return reliable(depth, latched=True)
