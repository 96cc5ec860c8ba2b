# Parameters of the recognizer node (orienter_nodes.nodes.recognizer_node).
recognizer:
  ros__parameters:
    gripper_action: gripper/execute_plan   # ExecutePlan action of the gripper (relative name)
    jaw_width_topic: jaw_width             # std_msgs/Float64, m (relative name)
    initial_gripper_angle: 0.0             # rad, gripper angle assumed before the first grasp
    grasp_timeout: 30.0                    # s, per grasp (goal accepted + result)
    server_timeout: 10.0                   # s, wait for the gripper action server
    cancel_timeout: 1.0                    # s, wait for the gripper to end a canceled grasp
    jaw_width_settle_time: 0.05            # s, keep collecting jaw_width after a grasp result
    width_match_tolerance: 0.00001         # m, a jaw_width sample this close confirms a grasp
    require_width_match: false             # fail a grasp that no jaw_width sample confirms
    max_grasps: 64                         # most grasps in one recognition
    # A part outside the catalogue: a reading farther than max(width_reading_error,
    # sensor_tolerance / 2) from the identified part's predicted width reports it as unknown.
    width_reading_error: 0.00002           # m, the gripper's reading error (physics ~2 um)
    angular_accuracy: 0.017453292519943295 # rad (1 deg), the gripper's angular_accuracy
    # planning limits (same meaning as the planner's plan_recognition, config/planner.yaml)
    min_part_width: 0.001
    max_coordinate: 100.0
    length_tolerance: 0.000001             # m; outline precision: parallel/equal within it are one
    recognition_max_parts: 50
    recognition_max_faces: 64
    recognition_max_outline_points: 10000
    recognition_max_sensor_tolerance: 0.01
    recognition_symmetry_tolerance: 0.00001
    recognition_optimal_max_clique: 12
    recognition_optimal_max_states: 20000
