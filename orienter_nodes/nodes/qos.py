"""QoS of every topic and service of the cell, in one place: both ends must agree.

All topics are RELIABLE (a reliable publisher also serves best-effort subscribers, so cell
software may subscribe either way); latched data is TRANSIENT_LOCAL so that a late subscriber
still gets the last value.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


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

DIAGNOSTICS = reliable(10)
"""``/diagnostics``: every node's status once a second (all nodes publish on the one topic)."""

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


# --- services ---
# QoS of the cell's services, for servers (``create_service``) and clients (``create_client``).
#
# With rmw's default for services (RELIABLE, KEEP_LAST, depth 10) calls to a busy service are
# lost, never answered whatever the timeout, in two places:
#
# * **The client's response reader.** DDS has no addressed samples: the service's one response
#   writer sends every response to every client's reader, and rmw_fastrtps takes each one and drops
#   it when its related sample identity names another client. So while a client waits, the other
#   clients' responses pile up in its history too. A client that falls 10 responses behind (its
#   process not scheduled for a few tens of ms on a busy machine while the other clients keep
#   being answered) has its own response evicted before it takes it. This is why one client alone
#   never loses a call, why the losses hit several clients at the same moment (one stall of the
#   machine), and why a longer timeout does not help. Measured with ``bench/service_load.py``, 8
#   clients for 60 s on 2 cores: about 30 calls lost with rmw's default, none with this profile
#   (``bench/results/service_load.md``).
# * **The server's request reader.** It holds the requests its executor has not taken yet; with
#   more concurrent callers than the depth (16 clients in a call loop against a single-threaded
#   node) the oldest waiting requests are evicted and never reach the callback.
#
# A deep KEEP_LAST rather than KEEP_ALL: the history stays bounded. A client that stops taking (a
# program that created a client and does not spin) holds at most ``SERVICE_DEPTH`` responses of
# other clients; with KEEP_ALL it would keep every response the service ever sends until its
# reader's resource limits, and then stop acknowledging and hold back the server's writer.
# ``SERVICE_DEPTH`` responses are several seconds of the planner at full load; a client
# must not take anything for that long before it can lose a call. The same depth on the server
# keeps that many requests waiting and that many sent responses for the reliable protocol to
# repair.

SERVICE_DEPTH = 1000

SERVICE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=SERVICE_DEPTH,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.VOLATILE)
"""Service QoS: RELIABLE, VOLATILE, KEEP_LAST(``SERVICE_DEPTH``) on both ends of a service."""

ACTION_QOS = {'goal_service_qos_profile': SERVICE_QOS,
              'result_service_qos_profile': SERVICE_QOS,
              'cancel_service_qos_profile': SERVICE_QOS}
"""Keyword arguments of every ``ActionServer`` and ``ActionClient`` of the cell: an action's three
services (send goal, get result, cancel) lose calls under load exactly as plain services do, so
they get ``SERVICE_QOS`` too; its feedback and status topics keep rclpy's defaults."""

BELT_EVENTS = reliable(100)
"""``belt/arrivals`` and ``belt/handovers``: every event must reach the hull sensor and loggers
(deep enough for a burst of arrivals while a subscriber is busy rendering)."""

SENSED_HULLS = reliable(100)
"""``hull_sensor/hulls``: one reading per arrival, each awaited by the controller."""

PART_REPORTS = reliable(100, latched=True)
"""``cell/part_reports``: one report per part; no report may be dropped.  Latched: a recorder or
monitor that matches the controller late (discovery on a busy machine can take seconds after
the first parts are fed) still gets the last 100 reports."""

SCENE = reliable(1, latched=True)
"""``cell/markers`` (visualization_msgs/MarkerArray): the whole scene each time, so the latest
is all a viewer needs, and one that subscribes late gets it at once."""

SCENE_TRANSFORMS = reliable(50)
"""``cell/transforms`` (geometry_msgs/TransformStamped): one message per frame per scene."""
