# Every pad of the hand at one stamp (pads left out keep their last values at the server).
std_msgs/Header header
TactilePad[] pads
