# The cell's verifying camera (orienter_nodes.nodes.camera_node in namespace /cell, so
# /cell/camera/set_mark and /cell/camera/capture), over the last station (station_1 at
# x = 0.4 m, belt.yaml's station_pitch). It reads the registration mark of a catalogue part
# after the station's two-axis grasp (Rao 1993, Sec. 3.6); cell.yaml remaps its
# /gripper/part_shape and /gripper/part_pose inputs to that station's.
/cell/camera:
  ros__parameters:
    width: 640
    height: 480
    field_of_view: 0.1          # m across: 0.156 mm pixels
    centre_x: 0.4
    centre_y: 0.0
    pixel_noise: 3.0            # grey levels (sigma)
    blur: 1.0
    mark_radius: 0.0015         # m; the controllers' mark_radius
    max_residual: 0.001         # m: the grasp's 1 deg angle error moves a mark 2 cm out 0.35 mm
    rate: 0.0                   # frames only on capture
    publish_image: false
    seed: 0
