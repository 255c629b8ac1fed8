# An object hypothesis that contains position information.
# The unique numeric ID of object detected.
int64 id
# The probability or confidence value of the detected object, in [0, 1] by convention.
float64 score
# The 6D pose of the object hypothesis, in the frame of the detection's header.
geometry_msgs/PoseWithCovariance pose
