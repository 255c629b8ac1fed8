# A list of 3D detections, for a multi-object 3D detector.
Header header
Detection3D[] detections
