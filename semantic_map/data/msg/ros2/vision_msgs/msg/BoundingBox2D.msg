# A 2D bounding box that can be rotated about its center.
Pose2D center
# Size of the box in pixels, along the axes of the center pose.
float64 size_x
float64 size_y
