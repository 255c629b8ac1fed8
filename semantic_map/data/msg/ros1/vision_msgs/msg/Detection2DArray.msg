# A list of 2D detections, for a multi-object 2D detector.
Header header
Detection2D[] detections
