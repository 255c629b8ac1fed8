# Defines a 2D detection result.
Header header
# Class probabilities.
ObjectHypothesisWithPose[] results
# 2D bounding box surrounding the object.
BoundingBox2D bbox
# The 2D data that generated these results (may be empty).
sensor_msgs/Image source_img
