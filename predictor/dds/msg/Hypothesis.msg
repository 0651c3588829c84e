geometry_msgs/Point position   # the sender's world frame (m)
float64 likelihood
