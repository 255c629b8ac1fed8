# A 2D point in pixel coordinates.
float64 x
float64 y
