# A 2D bounding box that can be rotated about its center.
geometry_msgs/Pose2D center
# Size of the box in pixels.
float64 size_x
float64 size_y
