# One node of a recognition decision tree (Rao 1993, Sec. 2.2.5, Fig. 2.10), as returned by
# PlanRecognition.srv in a flat array; node 0 is the root, children are indices into that array.
#
# How to walk the tree: put the part in the gripper (any orientation, gripper at any angle beta)
# and start at node 0.
#  * A grasp node (is_leaf false): rotate the gripper by rotate_by relative to the gripper angle
#    of the previous grasp (the root's rotate_by is 0: grasp where the gripper is), squeeze, read
#    the jaw width w (m) and go to node branch_child[k] for the k with
#    branch_lo[k] <= w < branch_hi[k]. A width in no range means the part is not one of the set
#    (or the sensor error exceeds half the sensor tolerance).
#  * A leaf (is_leaf true): stop. candidate_parts names the part (every entry the same name) or
#    a set of parts no plan at this tolerance tells apart (then reason says why), and
#    candidate_orientations gives the part's orientation relative to the gripper at the LAST grasp.
# Angles follow docs/conventions.md: the orientation relative to the gripper is phi = psi - beta
# (psi the part's world orientation, beta the gripper angle), and a squeeze at beta maps psi to
# beta + Gamma(psi - beta).

# Gripper rotation before this node's grasp, rad, counter-clockwise in the world frame, relative
# to the gripper angle of the previous grasp, in [-pi/2, pi/2) (grasp outcomes repeat every pi).
# 0 at leaves.
float64 rotate_by
# Slack of rotate_by, rad: any rotation in [rotate_by - margin, rotate_by + margin] gives the same
# outcomes. 0 at leaves.
float64 margin
# Expected jaw-width ranges [branch_lo[k], branch_hi[k]), metres, sorted by width and disjoint;
# branch_child[k] is the node to go to when the reading falls in range k. Empty at leaves.
float64[] branch_lo
float64[] branch_hi
uint32[] branch_child
# True when this node ends the plan (no branches).
bool is_leaf
# The states still consistent with the readings that lead here (at a leaf: the answer), three
# parallel arrays: part name; its orientation relative to the gripper at the last grasp made
# before reaching this node, rad in [0, period); the part's symmetry period, rad (pi/k, pi for a
# part without rotational symmetry). The orientation is known modulo the period only: phi and
# phi + period look the same to every grasp.
string[] candidate_parts
float64[] candidate_orientations
float64[] candidate_periods
# Why a leaf still holds several candidates (indistinguishable parts, or orientations of one
# part no grasp tells apart); empty otherwise.
string reason
