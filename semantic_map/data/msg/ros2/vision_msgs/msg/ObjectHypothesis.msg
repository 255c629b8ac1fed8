# An object hypothesis that contains no position information.
# The unique ID of the object class.
string class_id
# The probability or confidence value of the detected object, in [0, 1] by convention.
float64 score
