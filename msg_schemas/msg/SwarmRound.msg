# Round tick of the hex_world node (topic hex/round): round `round` of run `run` has started.
# Published once per synchronous round, before the world collects the round's intents.

# Identifier of the reconfiguration run (changes with every Reconfigure goal).
uint32 run
# Round number, 1, 2, ... (0 is the assignment handshake, which has no tick).
uint32 round
# Module count n of the run.
uint32 n
# Totals so far (before this round is applied): accepted moves and rejected intents.
uint32 moves
uint32 violations
