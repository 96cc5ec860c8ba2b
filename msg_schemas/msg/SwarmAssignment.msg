# What every module of a run is told once, at its start (topic hex/assignment, latched:
# reliable + transient local, so a module host that starts late still receives it).
# This is all the global knowledge the paper allows a module (Walter-Welch-Amato Sec. VI-A,
# assumption 1): n and the goal G.

# Run identifier; every intent and sensing of the run carries it.
uint32 run
# Module count; modules with id >= n are not part of this run and stay silent.
uint32 n
# The goal configuration G in the canonical frame (Sec. V-A: the chain is (0,0)..(0,n-1)).
HexCell[] goal
# Substrate-path heuristic every module must use (all must find the same path), e.g. 'prefer_se'.
string heuristic
