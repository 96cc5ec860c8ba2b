# The cell that `orienter_cell` (make demo) runs.
#
# nodes:     the node processes to start, each with its ROS parameter file
#            (node_name: ros__parameters: ...) and what must be visible before the cell is ready;
#            optionally restart: {limit, delay, backoff, max_delay}: a node that dies is started
#            again up to limit times (-1: always), after delay s growing by backoff up to
#            max_delay s (launch's respawn); without it a node that dies stops the cell.
# scenarios: what to run, in order (orienter_cell --list-scenarios).
# parts:     the default part set, outlines in metres in the part frame: an explicit polygon,
#            a regular polygon, or a seeded random convex polygon.
# curved_parts: parts with circular arcs, planned (squeeze and push-grasp) by the orientation and
#            gripper scenarios: a pie slice, a filleted rectangle, an outline with per-vertex
#            bulges (DXF convention) or the contour of a DXF file (dxf: path, relative to here).
cell:
  seed: 2026
  ready_timeout: 60.0    # s to wait for every node's interfaces (13 processes on 2 cores)
  output_dir: out        # plots; logs/<date>_<time>/ per run, out/latest points at the newest
  domain_id: 42          # ROS_DOMAIN_ID unless $ROS_DOMAIN_ID or --domain-id says otherwise

nodes:
  - name: planner
    module: orienter_nodes.nodes.planner_node
    params_file: config/planner.yaml
    ready_services: [/plan_orientation, /plan_registration_mark, /check_catalogue]
  - name: camera
    module: orienter_nodes.nodes.camera_node
    params_file: config/camera.yaml
    ready_services: [/camera/set_mark, /camera/capture]
  - name: gripper
    module: orienter_nodes.nodes.gripper_node
    params_file: config/gripper.yaml
    ros_args: ['-p', 'real_time:=false']   # the demo runs the physics as fast as possible
    ready_services: [/gripper/place_part, /gripper/grasp_two_axis]
    ready_actions: [/gripper/execute_plan]
  - name: recognizer
    module: orienter_nodes.nodes.recognizer_node
    params_file: config/recognizer.yaml
    ready_actions: [/recognize_part]
  # The feeding cell (scenario cell; Rao 1993, Fig. 3.2): its own planner for sensed hulls,
  # two gripper stations (the gripper node under /station_<k>), station 0's recognizer, the
  # belt, the hull sensor and one controller per mode (POSE: /cell/feed, SHAPE+POSE:
  # /shape_pose/cell/feed).
  - name: cell_planner
    module: orienter_nodes.nodes.planner_node
    params_file: config/cell_planner.yaml
    ros_args: ['-r', '__ns:=/cell']
    ready_services: [/cell/plan_orientation]
    restart: &cell_restart {limit: 3, delay: 0.5, backoff: 2.0, max_delay: 5.0}
  - name: station_0
    module: orienter_nodes.nodes.gripper_node
    params_file: config/station.yaml
    ros_args: ['-r', '__ns:=/station_0', '-p', 'centre_x:=0.2']   # belt.yaml's station_pitch
    ready_services: [/station_0/gripper/place_part]
    ready_actions: [/station_0/gripper/execute_plan]
    restart: *cell_restart
  - name: station_1
    module: orienter_nodes.nodes.gripper_node
    params_file: config/station.yaml
    ros_args: ['-r', '__ns:=/station_1', '-p', 'centre_x:=0.4']
    ready_services: [/station_1/gripper/place_part]
    ready_actions: [/station_1/gripper/execute_plan]
    restart: *cell_restart
  - name: station_0_recognizer
    module: orienter_nodes.nodes.recognizer_node
    ros_args: ['-r', '__ns:=/station_0']
    ready_actions: [/station_0/recognize_part]
    restart: *cell_restart
  - name: cell_camera      # verifies catalogue parts at station_1 (SHAPE+POSE mode)
    module: orienter_nodes.nodes.camera_node
    params_file: config/cell_camera.yaml
    ros_args: ['-r', '__ns:=/cell', '-r', '/gripper/part_shape:=/station_1/gripper/part_shape',
               '-r', '/gripper/part_pose:=/station_1/gripper/part_pose']
    ready_services: [/cell/camera/set_mark, /cell/camera/capture]
    restart: *cell_restart
  - name: belt
    module: orienter_nodes.nodes.belt_node
    params_file: config/belt.yaml
    ready_services: [/belt/next_part, /belt/transfer]
    restart: *cell_restart
  - name: hull_sensor
    module: orienter_nodes.nodes.hull_sensor_node
    params_file: config/hull_sensor.yaml
    ready_topics: [/hull_sensor/hulls]
    restart: *cell_restart
  - name: cell_controller
    module: orienter_nodes.nodes.cell_controller_node
    params_file: config/cell_controller.yaml
    ready_actions: [/cell/feed]
    restart: *cell_restart
  - name: cell_controller_shape_pose
    module: orienter_nodes.nodes.cell_controller_node
    params_file: config/cell_controller.yaml
    ros_args: ['-r', '__ns:=/shape_pose']
    ready_actions: [/shape_pose/cell/feed]
    restart: *cell_restart
  # The scene for RViz and Foxglove: /cell/markers (MarkerArray, frame cell), /cell/transforms;
  # orienter_cell --foxglove [PORT] makes it serve a Foxglove WebSocket too.
  - name: cell_view
    module: orienter_nodes.nodes.cell_view_node
    params_file: config/cell_view.yaml
    ready_topics: [/cell/markers]
  - name: hex_world        # the swarm's world; module hosts are started by scenario swarm
    module: orienter_nodes.nodes.hex_world_node
    params_file: config/hex_world.yaml
    ready_services: [/hex/check_admissible]
    ready_actions: [/hex/reconfigure]

scenarios: [cell, orientation, catalogue, gripper, friction, registration, recognition, swarm]

# Scenario cell: one FeedParts goal per mode; it passes when every part got one report and the
# delivered rate reaches min_delivered_rate (bench/cell.py measures it over more parts).
cell_feed:
  modes:
    - {name: pose, action: /cell/feed, parts: 20, min_delivered_rate: 0.95}
    - {name: shape_pose, action: /shape_pose/cell/feed, parts: 10, min_delivered_rate: 0.9}

# Scenario orientation: every part (and curved part) gets a squeeze plan; those listed here a
# push-grasp plan too.
orientation:
  push_grasp: [pie, plate, triangle_345]

# Scenario catalogue: /check_catalogue on the parts below plus the twin pairs E4 (a triangle and
# the hexagon BDECGF with parameter e4_x, Rao 1993, Thm 5) and E5 (Thm 6, Fig. 2.5); the smallest
# chamfer that separates each pair, verified by the recognition planner. Report in
# out/catalogue/report.md.
catalogue:
  sensor_tolerance: 0.0001           # m, eps of the recognition plan
  e4_x: 0.4                          # the hexagon's parameter x in (0, 1)
  timeout: 120.0                     # s, for the check

# Scenario gripper: each default part is placed (centroid at the gripper centre) at a random
# orientation and the gripper executes its /plan_orientation plan through /gripper/execute_plan.
# The plans are asked with angular_tolerance = max(the gripper node's angular_accuracy parameter,
# angular_tolerance below), so every step margin covers the gripper's real angle error, and with
# friction_coefficient = its contact_friction (Rao 1993, Sec. 3.5).
gripper:
  push_grasp: [pie, triangle_345]    # parts that also get a push-grasp plan (Rao 1993, Sec. 3.4)
  orientation_tolerance: 0.017453292519943295   # rad (1 deg), final vs predicted, mod period
  width_rtol: 0.005                  # measured final width vs the plan's final_width
  timeout: 120.0                     # s, per plan
  gripper_node: /gripper             # whose angular_accuracy and contact_friction the plans cover
  angular_tolerance: 0.0             # rad, least tolerance planned with (0: the gripper's)

# Scenario friction: one part planned at mu = 0 and at the gripper's contact_friction (Rao 1993,
# Sec. 3.5), both plans run in a simulated gripper at that friction; out/friction_<part>.png.
friction:
  part: rectangle_2to1               # one of parts: above
  gripper_node: /gripper             # whose contact_friction the plan is for
  demo_friction: 0.24                # mu shown when that gripper is frictionless (Fig. 3.26)
  trials: 20                         # simulated executions of each plan
  params_file: config/gripper.yaml   # the simulated gripper's other parameters

# Scenario registration: one two-axis grasp (needs the gripper's /gripper/grasp_two_axis), then
# the camera reads the mark. Angles in rad, lengths in m.
registration:
  part: l_shape
  gripper_angle: 0.3
  axis_angle: 1.5707963267948966
  gripper_centre: [0.0, 0.0]
  sensor_accuracy: 0.001
  place_service: /gripper/place_part   # '' = the gripper chooses the random start itself

# Scenario recognition: a part drawn at random from the default set is placed at a random
# orientation through place_service; /recognize_part identifies it from the jaw widths.
recognition:
  trials: 5                          # parts drawn (with replacement), one recognition each
  sensor_tolerance: 0.0001           # m, eps of the plan (readings may err by eps / 2)
  planner: suboptimal                # or optimal
  orientation_tolerance: 0.01        # rad, recognised vs true orientation (mod the period)
  place_service: /gripper/place_part
  timeout: 120.0                     # s, per recognition

parts:
  rectangle_2to1:      {polygon: [[0.0, 0.0], [0.04, 0.0], [0.04, 0.02], [0.0, 0.02]]}
  triangle_345:        {polygon: [[0.0, 0.0], [0.04, 0.0], [0.0, 0.03]]}
  l_shape:             {polygon: [[0.0, 0.0], [0.04, 0.0], [0.04, 0.01], [0.01, 0.01],
                                  [0.01, 0.03], [0.0, 0.03]]}
  isosceles_trapezoid: {polygon: [[0.0, 0.0], [0.04, 0.0], [0.03, 0.02], [0.01, 0.02]]}
  regular_triangle:    {regular_polygon: {sides: 3, circumradius: 0.02}}
  square:              {regular_polygon: {sides: 4, circumradius: 0.02}}
  regular_pentagon:    {regular_polygon: {sides: 5, circumradius: 0.02}}
  regular_hexagon:     {regular_polygon: {sides: 6, circumradius: 0.02}}
  random_12gon:        {random_convex: {vertices: 12, radius: 0.025, seed: 12}}

curved_parts:
  pie:   {pie: {radius: 0.04, half_angle: 0.3490658503988659}}   # 40 deg slice (Rao 1993, Fig. 3.6)
  plate: {filleted_rectangle: {width: 0.05, height: 0.03, radius: 0.005}}

# Scenario swarm: settings in config/swarm.yaml (goal, n, processes, heuristic); keys here override.
swarm:
  config: config/swarm.yaml
