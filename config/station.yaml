# Parameters of each gripper station of the cell (orienter_nodes.nodes.gripper_node started once
# per station under its namespace, /station_<k>/gripper). The station's centre (centre_x) is
# given on its command line in cell.yaml; everything else is the same for every station.
/**/gripper:
  ros__parameters:
    real_time: false                # as fast as possible (true: watch at physical speed)
    publish_rate: 20.0              # Hz (wall clock): jaw_width, joint_states, part_pose
    time_step: 0.002
    modified_grasp_delta: 0.0017453292519943296   # rad, Rao 1993, App. A.1 (config/gripper.yaml)
    # The noise a real cell has (bench/cell.py tabulates the delivered rate as each grows; the
    # hull sensor's pixel noise is in hull_sensor.yaml):
    sensor_noise: 0.00001           # m (sigma), jaw-width reading noise: 10 um
    angle_error: 0.017453292519943295   # rad, real angle error, uniform in +-1 deg
    angular_accuracy: 0.017453292519943295   # rad, the stated error: the controllers plan
                                    # with an angular_tolerance at least this (Rao 1993, Sec. 3.1)
    contact_friction: 0.0           # Coulomb coefficient jaw/part; the plans assume 0
    max_part_size: 0.08
