# Parameters of the simulated gripper node (orienter_nodes.nodes.gripper_node).
# Every field of orienter_nodes.sim.GripperConfig is a parameter of the same name (defaults from
# GripperConfig; orienter_nodes/sim/config.py says what each means); the most used are set here.
gripper:
  ros__parameters:
    publish_rate: 50.0          # Hz (wall clock): jaw_width, gripper/joint_states, part_pose
    real_time: true             # true: paced to the wall clock; false: as fast as possible
    max_plan_length: 100        # gripper angles one ExecutePlan goal may hold
    centre_x: 0.0               # m, world position of the gripper centre
    centre_y: 0.0
    # physics (GripperConfig)
    time_step: 0.002            # s, fixed physics step
    seed: 0                     # seeds the sensor noise: a fixed seed and step give one run
    contact_friction: 0.0       # Coulomb coefficient jaw/part (0 = frictionless)
    # Rao's modified grasp (Rao 1993, App. A.1): each squeeze at beta is three, at beta, beta -
    # delta, beta, so a part stopped at a zero-torque, unilaterally unstable orientation (Rao
    # 1993, Sec. 1.4.4; triangle_345 with a leg flush) moves on as Gamma says.  0.1 deg: resolves
    # triangle_345 from 200/200 random starts and keeps the fidelity test at 99.2% (>= 99%;
    # 0.2 deg gives 98.8%); far below the default parts' smallest stable-unstable gap, 4.46 deg.
    modified_grasp_delta: 0.0017453292519943296   # rad (0.1 deg; 0 = single squeezes)
    sensor_noise: 0.0           # m, standard deviation of the jaw-width reading
    # The gripper's real angle error, which a plan's step margins must cover (planning clients
    # read it through the parameter service): a squeeze that starts 1 deg from an unstable
    # equilibrium still ends as Gamma says (99% at 0.5 deg, 98% at 0.2 deg; bench/gripper_sim.py).
    angular_accuracy: 0.017453292519943295   # rad (1 deg)
    squeeze_force: 0.01         # N, jaw force (closing and opening)
    squeeze_force_per_mass: 2.0 # N/kg: heavier parts are squeezed with this times their mass
                                # (large parts turn slowly: torque ~ size, inertia ~ size^4)
    closing_speed: 0.05         # m/s, free closing speed of the jaws
    max_squeeze_time: 20.0      # s simulated before an unsettled squeeze gives up
    max_part_size: 0.08         # m, largest part diameter accepted
    max_vertices: 512           # largest part outline (points) accepted
