# Parameters of the cell controllers (orienter_nodes.nodes.cell_controller_node), one per mode:
#   cell_controller              POSE: unknown parts; sense the hull, plan on-line, pipeline the
#                                plan over the stations (Rao 1993, Sec. 3.1, Fig. 3.2);
#   /shape_pose/cell_controller  SHAPE+POSE: parts of a known catalogue; station 0's
#                                instrumented gripper recognizes the part (Rao 1993, Ch. 2), the
#                                other stations orient it, the last one grasps it with two axes
#                                and the camera over it reads the mark (Rao 1993, Sec. 3.6).
# angular_tolerance is the least a plan absorbs: the controller raises it to every station's
# angular_accuracy parameter (config/station.yaml), the gripper's real angle error.
# Both use the one belt, hull sensor, planner and stations; run one feed at a time.
cell_controller:
  ros__parameters:
    mode: pose
    stations: [/station_0, /station_1]
    parts_file: config/cell.yaml
    planner_service: /cell/plan_orientation
    next_part_service: /belt/next_part
    transfer_service: /belt/transfer
    hulls_topic: /hull_sensor/hulls
    angular_tolerance: 0.03     # rad each plan step absorbs (the stations' angle error: 1 deg)
    pose_tolerance: 0.001       # m, final outline vs predicted (6 sensor pixels)
    width_tolerance: 0.001      # m, last jaw width vs the plan's final width
    shape_quantum: 0.0005       # m, sensed edge lengths of one cached shape
    part_timeout: 120.0
    station_timeout: 60.0
    refeeds: 1                  # a part its station failed is fed into it again, whole plan
    call_timeout: 15.0           # s; a station killed mid-plan costs its part this long
    server_timeout: 5.0
    sense_timeout: 10.0
/shape_pose/cell_controller:
  ros__parameters:
    mode: shape_pose
    stations: [/station_0, /station_1]
    parts_file: config/cell.yaml
    catalogue: [rectangle_2to1, triangle_345, l_shape, isosceles_trapezoid, regular_triangle,
                square, regular_pentagon, regular_hexagon, random_12gon]   # the belt's mix
    sensor_tolerance: 0.0001    # m, jaw-width tolerance of the recognition plan
    recognition_planner: suboptimal
    planner_service: /cell/plan_orientation
    next_part_service: /belt/next_part
    transfer_service: /belt/transfer
    hulls_topic: /hull_sensor/hulls
    angular_tolerance: 0.03
    width_tolerance: 0.001
    # Verification (Rao 1993, Sec. 3.6): a two-axis grasp at station 1, then the camera over it
    # reads the part type's registration mark (placed once per type for that grasp).
    registration_service: /cell/plan_registration_mark
    camera_set_mark_service: /cell/camera/set_mark
    camera_capture_service: /cell/camera/capture
    axis_angle: 1.5707963267948966   # rad, second pair vs the first
    mark_radius: 0.0015              # m, config/cell_camera.yaml's mark_radius
    mark_sensor_accuracy: 0.001      # m, the camera's accuracy the mark is placed for
    orientation_tolerance: 0.01      # rad, camera's pose vs the plan's
    part_timeout: 120.0
    station_timeout: 60.0
    refeeds: 1
    call_timeout: 15.0
    server_timeout: 5.0
