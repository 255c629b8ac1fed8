# A 3D bounding box that can be positioned and rotated about its center (6 DOF).
geometry_msgs/Pose center
# Size of the box in metres, along the axes of the center pose.
geometry_msgs/Vector3 size
