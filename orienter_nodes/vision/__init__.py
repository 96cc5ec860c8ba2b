"""Synthetic camera pipeline: render a mono8 image, find the registration mark, identify the pose.

Pure numpy, no ROS: `render` draws the part and its mark, `blob` finds the mark's sub-pixel
centroid, `pose_id` tells which of the k known poses (Rao 1993, Sec. 3.6, App. B) the part is
in.
"""
