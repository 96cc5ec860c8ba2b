"""Message conversions between the ROS interfaces and the core's plain types, one module per kind.

Every message <-> core conversion of the nodes and the orchestrator lives in this package, once:
``shapes`` (outlines, parts, poses), ``sensors`` (the gripper's joint states, the camera's
image and estimate), ``recognition`` (recognition requests, trees, results), ``catalogue`` (the
catalogue check's parts, verdicts and groups), ``hex`` (the swarm), ``cell`` (the feeding cell's
belt events, part reports and feed results), ``scene`` (the viewer's markers and transforms) and
``plans`` (the friction fields of an orientation plan).  Import from the package; the submodules
are its layout.
"""

from orienter_nodes.nodes.conversions.catalogue import (  # noqa: F401
    catalogue_group_msgs, catalogue_parts_from_msgs, catalogue_verdict_msgs)
from orienter_nodes.nodes.conversions.cell import (  # noqa: F401
    arrival_from_msg, belt_event_msg, feed_result, part_report_msg, pose_tuple)
from orienter_nodes.nodes.conversions.hex import (  # noqa: F401
    cells_from_msg, cells_to_msg, check_failure, check_response, intent_to_msg,
    module_node_name, move_from_intent, reconfigure_feedback, reconfigure_result, sensing_msg)
from orienter_nodes.nodes.conversions.plans import fill_friction  # noqa: F401
from orienter_nodes.nodes.conversions.recognition import (  # noqa: F401
    fill_recognition_result, FLOAT32_WIDTH_RTOL, groups_to_msgs, outline_width_resolution, parts_from_msgs,
    recognition_arguments, recognition_plan_from_msgs, recognition_plan_summary, tree_to_msgs)
from orienter_nodes.nodes.conversions.scene import (  # noqa: F401
    gripper_joints, lattice_centre, marker_array, marker_msg, quaternion_yaw, transform_msgs,
    yaw_quaternion)
from orienter_nodes.nodes.conversions.sensors import (  # noqa: F401
    image_msg, joint_state_msg, JOINT_NAMES, pose2d_msg, pose_estimate_msg)
from orienter_nodes.nodes.conversions.shapes import (  # noqa: F401
    drawn_outline, part_bulges, part_geometry, part_msg, polygon_coordinates, polygon_msg,
    polygon_to_array, pose_msgs, poses_from_msgs, refuse_arcs)
