# What the cell says about one part, exactly once (node cell_controller, topic cell/part_reports).
string DELIVERED=delivered
string REJECTED=rejected

std_msgs/Header header
uint32 part_id
# Arrival time on the belt, s of simulated time.
float64 arrival_time
# The belt's ground truth, for checking the cell (the controller does not use it to plan).
string true_part
# Identity as recognized (catalogue name), or '' for an unknown part whose hull was sensed.
string identity
# 'hull_sensor' (POSE mode) or 'recognizer' (SHAPE+POSE mode).
string identity_source
# The outline the plan was made for: measured (world frame at sensing) or the catalogue's.
PartShape outline
# The squeezes executed: gripper angles (rad, world frame) in execution order, and the station
# of each. Normally the plan split over the stations; after a re-feed, the failed station's
# chunk is followed by the whole plan at that station.
float64[] gripper_angles
int32[] plan_stations
# Ground-truth pose when the part left the last station (m, rad, world frame).
geometry_msgs/Pose2D final_pose
bool verified
# How it was verified (ground-truth outline distance, last jaw width), with the numbers.
string verification
# Seconds spent in each stage, parallel arrays (sense or recognize, plan, execute, verify).
string[] stage_names
float64[] stage_times
# Each station visit: station index, start and end, s since the run started.
int32[] station_ids
float64[] station_starts
float64[] station_ends
# 'delivered' or 'rejected'; for a rejected part the reason (unrecognized, indistinguishable,
# verification_mismatch, timeout, station_failure, sensing_failed, unplannable, belt_failure,
# canceled) and a sentence.
string outcome
string reason
string message
