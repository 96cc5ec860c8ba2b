# What the catalogue check says about one part (CheckCatalogue.srv): can the cell feed it, and
# with what (Rao 1993, Secs. 1.4.2-1.4.3, 3.1-3.4, 3.6).

string part
# true when the part can be oriented and recognized (or needs no recognition) at the request's
# tolerances; reason says why not, or names the limiting number.
bool feedable
string reason
# Stable orientations of the squeeze (per period) and the best grasp quality among them (Sec. 1.4.3).
uint32 stable_orientations
float64 grasp_quality
# Sensorless plans: number of actions (0 = always oriented, or no plan: see reason) and the
# largest gripper-angle error (rad) each plan absorbs.
uint32 squeeze_plan_length
float64 squeeze_max_angle_error
uint32 push_grasp_plan_length
float64 push_grasp_max_angle_error
# Registration mark for the two-axis grasp (Sec. 3.6): position in the part frame (m) and the
# smallest distance between its images over the grasp's final poses (m); separation 0 = no mark
# found (see reason).
geometry_msgs/Point mark_position
float64 mark_separation
