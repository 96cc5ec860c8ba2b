# A planar rigid part: its name and its outline in the part frame.
#
# outline: the part's boundary, metres, in the part frame (z ignored). Any point set is accepted
#          when bulges is empty; the cell works with its convex hull (a parallel-jaw gripper only
#          ever touches the hull).
# bulges:  empty = the outline is a polygon (every existing client). Otherwise one number per
#          outline point, in the DXF polyline convention: edge i runs from outline[i] to
#          outline[i+1] (the last back to outline[0]) and is straight for bulge 0, else a circular
#          arc with bulge = tan(included angle / 4), positive counter-clockwise (bulge 1 is a half
#          circle to the left of the chord). The outline is then a simple closed curve of
#          segments and arcs (a generalized polygon, Rao 1993, Sec. 3.3); a clockwise outline
#          is accepted and reversed.
string name
geometry_msgs/Polygon outline
float64[] bulges
