# A server's hypothesis batch, shared with other robots' servers (contactfusion serve --share).
uint8 REGULAR=0
uint8 SUPPORT=1
uint8 NULL_HYPOTHESIS=2
std_msgs/Header header   # the reading's stamp
string source            # the sender's generator: ft, tactile, range, finger, motion, simulator
uint8 type
Hypothesis[] hypotheses
