std_msgs/Header header
Surprise[] surprises
