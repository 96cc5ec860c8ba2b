# What one module wants to do in one round (topic hex/intent, module -> world only).
#
# A move rotates the module about the substrate module in `pivot` into its neighbour in
# `direction` (movement rules, Walter-Welch-Amato Sec. IV-B). Round 0 is the acknowledgement of
# the run's assignment (always stay). Cells and directions are in the swarm's canonical frame
# (Sec. V-A), the frame of the assignment and the sensing; the world maps them to the user's
# placement in its results.

# Direction indices (counter-clockwise from north-east, axial coordinates of HexCell).
uint8 NE=0
uint8 N=1
uint8 NW=2
uint8 SW=3
uint8 S=4
uint8 SE=5

# Run identifier (from the assignment) and round number the intent is for.
uint32 run
uint32 round
# The module's id (its index in the chain: module i starts in cell (0, i)).
uint32 module_id
# true = move, false = stay this round (direction and pivot are then ignored).
bool move
# Direction of the cell the module enters, 0..5 (constants above).
uint8 direction
# Cell of the immobile substrate module it rotates about.
HexCell pivot
# true once the module has stopped in its goal cell for good (it never moves again).
bool done
