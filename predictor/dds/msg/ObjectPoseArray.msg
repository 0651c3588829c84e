# Object poses: the perception's estimates (input) or the poses refined by touches (output).
std_msgs/Header header
ObjectPose[] objects
