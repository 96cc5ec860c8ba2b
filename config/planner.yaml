# Parameters of the planner node (orienter_nodes.nodes.planner_node).
planner:
  ros__parameters:
    # part limits of every plan service (orienter_nodes.nodes.common.PART_LIMITS)
    min_part_width: 0.001          # m, thinnest part planned (as the gripper's min_part_width)
    max_coordinate: 100.0          # m, largest |x| or |y| of an outline point, pose or centre
    length_tolerance: 0.000001     # m; outline precision: parallel/equal within it are one
                                   # (plan_orientation and plan_recognition)
    max_outline_points: 100000     # points accepted in one request's outline
    max_hull_vertices: 1024        # convex-hull vertices the orienting planner accepts
    max_angular_tolerance: 0.5     # rad, largest angular_tolerance a request may ask for
    symmetry_tolerance: 0.00001    # rad; extra slack when symmetric steps are compared
    plan_cache_size: 256           # plans kept for parts asked for again; 0 disables
    plan_cache_bytes: 4000000      # bytes the kept plans may take (digest keys); 0 disables
    log_summary_every: 100         # one info line per this many plans (each plan: debug)
    # plan_registration_mark (orienter_nodes.nodes.registration_service)
    registration_max_poses: 16               # poses k a mark is placed for (O(k^6) candidates)
    registration_max_vertices: 200           # outline vertices accepted
    registration_region_resolution: 128      # raster cells across the part for the region area
    registration_max_sensor_accuracy: 1.0    # m, largest sensor_accuracy a request may give
    registration_max_mark_radius: 1.0        # m, largest printed-mark radius (inset) accepted
    # plan_recognition (orienter_nodes.nodes.recognition_params); the recognizer node plans
    # with the same limits (config/recognizer.yaml)
    recognition_max_parts: 50                # candidate parts in one request
    recognition_max_faces: 64                # convex-hull edges of one part
    recognition_max_outline_points: 10000    # outline points of one part
    recognition_max_sensor_tolerance: 0.01   # m, largest sensor_tolerance a request may ask for
    recognition_symmetry_tolerance: 0.00001  # rad; outlines arrive as float32: keep > ~1e-6
    recognition_optimal_max_clique: 12       # optimal planner: largest equal-width set (2^q)
    recognition_optimal_max_states: 20000    # optimal planner: candidate sets it may solve
    recognition_max_total_faces: 640         # hull edges of all parts together (work, memory)
    recognition_budget: 5.0                  # s a plan may take, then refused with the reason
    # check_catalogue (orienter_nodes.nodes.catalogue_service)
    catalogue_max_parts: 1000                # parts in one catalogue
    catalogue_max_outline_points: 1000       # outline points of one part
    catalogue_sensor_tolerance: 0.0001       # m, eps of the recognition plan when a request gives 0
    catalogue_max_sensor_tolerance: 0.01     # m, largest sensor_tolerance a request may give
    catalogue_max_angular_tolerance: 0.5     # rad, largest angular_tolerance a request may give
    catalogue_recognition_budget: 30.0       # s the catalogue's recognition plan may take
    catalogue_mark_radius: 0.002             # m, printed mark kept inside the part (camera.yaml)
    catalogue_workers: 2                     # worker processes for a large catalogue
