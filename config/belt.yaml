# Parameters of the cell's belt (orienter_nodes.nodes.belt_node; Rao 1993, Fig. 3.2, belt B).
belt:
  ros__parameters:
    parts_file: config/cell.yaml      # the parts: map the mix names come from
    mix: [rectangle_2to1, triangle_345, l_shape, isosceles_trapezoid, regular_triangle, square,
          regular_pentagon, regular_hexagon, random_12gon]
    mix_weights: [1.0]                # one value: every part of the mix equally often
    arrival_rate: 1.0                 # arrivals per second of simulated time (Poisson)
    position_spread: 0.003            # m, largest offset from the sensing spot in x and y
    stations: [/station_0, /station_1]   # station namespaces, in belt order
    station_pitch: 0.2                # m: station k is centred at (0.2 (k + 1), 0)
    place_timeout: 10.0               # s for a station to take a part
    seed: 0
