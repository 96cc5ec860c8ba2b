# One event of the cell's belt (node belt): a part put on it, or carried to a station.
string ARRIVAL=arrival
string HANDOVER=handover

std_msgs/Header header
# 'arrival' (the part is at the sensing spot) or 'handover' (the belt moved it to a station).
string event
uint32 part_id
# Station the part is at after the event, 0-based; -1 = the sensing spot.
int32 station
# The physical part and its pose in the world frame (m, rad): the ground truth that the hull
# sensor renders and that verification checks against. The controller never plans from it.
PartShape part
geometry_msgs/Pose2D pose
# When the part arrived, s of simulated time since the belt started (Poisson arrivals).
float64 arrival_time
