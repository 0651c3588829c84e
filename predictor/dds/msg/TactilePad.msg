# One tactile pad's taxel values (sensor units), in the robot config's taxel order (row-major).
string name
float64[] values
