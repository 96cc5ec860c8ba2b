# Parts of a recognition request that the plan may end on together (PlanRecognition.srv).

# The parts' names (at least two), in request order.
string[] parts
# Why they cannot be told apart, for a person (e.g. "identical diameter functions (Theorem 4:
# same ANGLES and PARTIALS ...)", or widths that chain within the sensor tolerance).
string reason
# True when no plan of any length can separate them (identical diameter functions, Rao 1993,
# Sec. 2.1.2, Theorem 4, or one constant width each equal within the tolerance); false when it is
# this planner at this sensor tolerance that cannot (a smaller tolerance may separate them).
bool exact
