# Parameters of the cell's hull sensor (orienter_nodes.nodes.hull_sensor_node): an overhead
# camera over the belt's sensing spot (Rao 1993, Fig. 3.2, sensor S).
hull_sensor:
  ros__parameters:
    width: 640                  # pixels
    height: 480
    field_of_view: 0.1          # m across: 0.156 mm pixels
    centre_x: 0.0               # m, the sensing spot
    centre_y: 0.0
    pixel_noise: 3.0            # grey levels (sigma); contrast part/background is 100
    blur: 0.7                   # pixels (sigma)
    supersampling: 4
    simplify_tolerance: 0.6     # pixels: a vertex this close to its neighbours' chord goes
    corner_length: 6.0          # pixels: shorter hull edges are a corner rounded by the blur
    max_vertices: 64
    max_outline_points: 1000
    seed: 0
