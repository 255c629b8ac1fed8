# Defines a 3D detection result.
std_msgs/Header header
# Class probabilities.
ObjectHypothesisWithPose[] results
# 3D bounding box surrounding the object.
BoundingBox3D bbox
# ID used for consistency across multiple detection messages; may be empty.
string id
