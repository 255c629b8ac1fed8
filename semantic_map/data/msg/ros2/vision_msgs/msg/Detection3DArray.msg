# A list of 3D detections, for a multi-object 3D detector.
std_msgs/Header header
Detection3D[] detections
