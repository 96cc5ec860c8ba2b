# The cell that `orienter_cell` (make demo) runs.
#
# nodes:     the node processes to start, each with its ROS parameter file
#            (node_name: ros__parameters: ...) and what must be visible before the cell is ready.
# scenarios: what to run, in order (orienter_cell --list-scenarios).
# parts:     the default part set, outlines in metres in the part frame: an explicit polygon,
#            a regular polygon, or a seeded random convex polygon.
cell:
  seed: 2026
  ready_timeout: 30.0    # s to wait for every node's interfaces
  output_dir: out        # logs/ and plots

nodes:
  - name: planner
    module: orienter_nodes.nodes.planner_node
    params_file: config/planner.yaml
    ready_services: [/plan_orientation]

scenarios: [orientation]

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
