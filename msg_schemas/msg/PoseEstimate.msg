# The camera's estimate of a grasped part's pose: which of the k known poses (set through
# camera/set_mark) the registration mark says the part is in (Rao 1993, Sec. 3.6, App. B).
#
# header: stamp of the frame the estimate comes from; frame_id is the world frame.
std_msgs/Header header
# The identified known pose (x, y in metres, theta in rad), world frame.
geometry_msgs/Pose2D pose
# Index of that pose in the list given to camera/set_mark (0-based).
int32 pose_index
# Distance margin, metres: second-nearest minus nearest distance from the observed mark to the
# expected mark images; an observation error below margin / 2 cannot change the answer
# (infinity when only one pose is known).
float64 margin
# Distance from the observed mark to the identified pose's expected mark image, metres.
float64 residual
# The observed mark (sub-pixel blob centroid mapped to the world frame), metres; z = 0.
geometry_msgs/Point mark
# Number of known poses k.
uint32 pose_count
# Blob pixels above the mark threshold, and the blob's contrast (peak - local base, grey levels).
uint32 mark_pixels
float64 mark_contrast
