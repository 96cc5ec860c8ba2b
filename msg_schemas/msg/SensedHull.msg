# The hull sensor's reading of one arriving part (node hull_sensor, topic hull_sensor/hulls).
std_msgs/Header header
uint32 part_id
# False when no hull could be read (message says why: no part, part cut off by the border, ...).
bool success
string message
# The extreme points of the part's convex hull, metres, world frame at the sensing spot,
# counter-clockwise. The sensor does not report the part's orientation.
PartShape shape
# Side of one image pixel, m (the resolution of the reading).
float64 pixel_size
