# Defines a 2D detection result.
std_msgs/Header header
# Class probabilities.
ObjectHypothesisWithPose[] results
# 2D bounding box surrounding the object.
BoundingBox2D bbox
# ID used for consistency across multiple detection messages; may be empty.
string id
