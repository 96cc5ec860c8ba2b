# What every module of a run is told once, at its start (topic hex/assignment, latched:
# reliable + transient local, so a module host that starts late still receives it).
# This is all the global knowledge the paper allows a module (hex.md 3.1): n and the goal G.

# Run identifier; every intent and sensing of the run carries it.
uint32 run
# Module count; modules with id >= n are not part of this run and stay silent.
uint32 n
# The goal configuration G in the canonical frame (hex.md 2.1: the chain is (0,0)..(0,n-1)).
HexCell[] goal
# Substrate-path heuristic every module must use (hex.md 3.8), e.g. 'prefer_se'.
string heuristic
