# What one module senses at the start of a round (topic hex/module_<id>/sensing; each module
# receives only its own). Canonical frame of the run (Walter-Welch-Amato Sec. V-A).

# Run identifier (from the assignment) and the round this sensing is for (1, 2, ...).
uint32 run
uint32 round
# The module's own cell.
HexCell cell
# Six contact sensors as a bit mask: bit k set = the neighbour in direction k (0 NE, 1 N, 2 NW,
# 3 SW, 4 S, 5 SE) is occupied (a module knows which of its neighbouring cells are occupied,
# Sec. IV-B).
uint8 contacts
