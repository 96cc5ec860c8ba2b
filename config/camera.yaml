# Parameters of the camera node (orienter_nodes.nodes.camera_node): a synthetic overhead camera.
camera:
  ros__parameters:
    width: 640                 # pixels
    height: 480                # pixels
    field_of_view: 0.32        # m, width of the imaged strip (0.5 mm pixels)
    centre_x: 0.0              # m, world point at the image centre (the gripper centre)
    centre_y: 0.0
    pixel_noise: 3.0           # grey levels, Gaussian sigma
    blur: 1.0                  # pixels, Gaussian sigma
    supersampling: 4           # sample lines per pixel row
    mark_radius: 0.002         # m
    background_level: 40.0     # grey levels
    part_level: 140.0
    mark_level: 250.0
    rate: 5.0                  # Hz while a part is present; 0 = only on camera/capture.
                               # A frame is 300 kB to every subscriber: 5 Hz is enough to
                               # watch and keeps a recorded demo at about 40 MB (180 at 30 Hz)
    seed: 0                    # pixel-noise generator seed
    max_residual: 0.0005       # m, farthest an observed mark may be from an expected image
                               # (1 px: 4x the centroid's 0.25 px bound, test_vision_blob)
    max_poses: 64              # known poses camera/set_mark accepts
    max_outline_points: 1000   # part outline points accepted
    publish_image: true        # publish every frame on camera/image
    frame_id: world
