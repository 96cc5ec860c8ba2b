# The hex-module swarm scenario (orienter_cell --scenario swarm) and its module host processes.
#
# goal:      'default' = the core's default_goal() (12 modules, with north and south lists),
#            'band' = a seeded admissible band_goal of n modules, or an explicit list of
#            [x, y] cells (any placement; see CheckAdmissible).
# n:         module count (must match an explicit goal; 12 for 'default').
# processes: module host processes; the n module nodes are spread evenly over them.
swarm:
  goal: default
  n: 12
  seed: 6
  processes: 2
  heuristic: prefer_se
  log_every: 10          # progress line every k rounds
  ascii_rounds: 4        # rounds rendered as ASCII in the report (first ones and the last)
  action_timeout: 300.0  # s for the whole reconfiguration
