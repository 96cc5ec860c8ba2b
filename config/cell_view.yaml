# Parameters of the cell_view node (orienter_nodes.nodes.cell_view_node): the cell's scene on
# cell/markers (visualization_msgs/MarkerArray, frame `cell`) and cell/transforms. The geometry
# below repeats what the drawn nodes are configured with (test/test_scene_config.py checks it
# against config/cell.yaml, gripper.yaml, camera.yaml, cell_camera.yaml and belt.yaml).
cell_view:
  ros__parameters:
    publish_rate: 5.0               # Hz
    grippers: [/gripper, /station_0/gripper, /station_1/gripper]
    gripper_centres_x: [0.0, 0.2, 0.4]   # m, each gripper node's centre_x (cell.yaml ros_args)
    gripper_centres_y: [0.0, 0.0, 0.0]
    jaw_length: 0.2                 # m, the grippers' jaw_length
    jaw_thickness: 0.005            # m
    cameras: [/camera, /cell/camera]   # the staged camera and the cell's verifying one
    camera_centres_x: [0.0, 0.4]    # m, camera.yaml and cell_camera.yaml centre_x
    camera_centres_y: [0.0, 0.0]
    camera_fields_of_view: [0.32, 0.1]   # m, their field_of_view
    camera_aspects: [0.75, 0.75]    # their height / width (480 / 640)
    belt_stations: [/station_0, /station_1]   # belt.yaml stations
    station_pitch: 0.2              # m, belt.yaml station_pitch
    lattice_origin_x: 0.0           # m, where the swarm's lattice is drawn in the cell frame
    lattice_origin_y: -0.3
    hex_radius: 0.01                # m, circumradius of a drawn lattice cell
    max_modules: 256
    max_outline_points: 1000
    foxglove_port: 0                # orienter_cell --foxglove [PORT] sets it (0: no server)
    foxglove_host: 127.0.0.1
