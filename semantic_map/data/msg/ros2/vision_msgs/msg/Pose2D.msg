# A 2D pose in pixel coordinates: position and rotation (radians) in the image plane.
Point2D position
float64 theta
