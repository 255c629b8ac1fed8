# An object hypothesis that contains pose information.
ObjectHypothesis hypothesis
# The 6D pose of the object hypothesis, in the frame of the detection's header.
geometry_msgs/PoseWithCovariance pose
