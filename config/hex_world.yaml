# Parameters of the hex_world node (orienter_nodes/nodes/hex_world_node.py). Times in s.
hex_world:
  ros__parameters:
    max_modules: 1000
    round_timeout: 2.0          # then a silent module whose process has gone is declared lost
    alive_grace: 20.0           # further wait for a late module whose process is alive
    assignment_timeout: 30.0    # module processes may still be starting
    stall_rounds: 8
    default_heuristic: prefer_se
    feedback_every: 1
    log_every: 50
    max_logged_violations: 20
