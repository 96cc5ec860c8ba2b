# The cell's own orienting planner (orienter_nodes.nodes.planner_node in namespace /cell, so
# /cell/plan_orientation). A sensed hull is known to about a pixel (0.16 mm), not to the 1 um
# of a CAD outline: its parallel edges and equal steps agree only that well, so the planner
# treats lengths within 0.2 mm as equal and symmetric steps within 0.01 rad as copies
# (docs/conventions.md, "The length tolerance"). With the CAD planner's 1 um, a sensed square is
# no longer symmetric and a plan for it must tell apart steps that differ by noise alone.
/cell/planner:
  ros__parameters:
    length_tolerance: 0.0002    # m
    symmetry_tolerance: 0.01    # rad
    min_part_width: 0.001
    plan_cache_size: 256
