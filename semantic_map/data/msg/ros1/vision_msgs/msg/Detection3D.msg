# Defines a 3D detection result.
Header header
# Class probabilities.
ObjectHypothesisWithPose[] results
# 3D bounding box surrounding the object.
BoundingBox3D bbox
# The 3D data that generated these results; may be empty.
sensor_msgs/PointCloud2 source_cloud
