# A planar rigid part: its name and its outline in the part frame.
#
# outline: the part's boundary, metres, in the part frame (z ignored). Any point set is accepted;
#          the cell works with its convex hull (a parallel-jaw gripper only ever touches the hull).
string name
geometry_msgs/Polygon outline
