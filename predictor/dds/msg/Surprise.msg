uint8 UNEXPECTED=0   # a sensed contact nothing predicted
uint8 MISSING=1      # a predicted contact nothing sensed
uint8 kind
geometry_msgs/Point position
float64 magnitude    # unexpected: the contact's total likelihood; missing: penetration depth (m)
