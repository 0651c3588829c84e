# One condensed contact of a fusion cycle.
uint64 id                          # stable while the contact lasts
string link                        # the robot link it is on; "" when no link is near
geometry_msgs/Point point_link     # centroid in the link frame (m)
geometry_msgs/Point point_world    # centroid in the world frame (m)
geometry_msgs/Vector3 normal       # outward robot surface normal (world)
bool has_force
geometry_msgs/Vector3 force        # this contact's share of the measured force (N, world)
float64 sigma                      # spread of the evidence around the centroid (m)
float64 confidence                 # probability that the contact is real
float64 total_likelihood
float64 peak_likelihood
string[] sources                   # sources with evidence in it: ft, tactile, range, finger, motion, simulator
string object_name                 # the mirror object it touches; "" for none
