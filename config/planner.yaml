# Parameters of the planner node (orienter_nodes.nodes.planner_node).
planner:
  ros__parameters:
    max_outline_points: 100000     # points accepted in one request's outline
    max_hull_vertices: 1024        # convex-hull vertices the orienting planner accepts
    max_angular_tolerance: 0.5     # rad, largest angular_tolerance a request may ask for
