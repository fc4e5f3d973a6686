# Desired longitudinal slip of one wheel (lambda*, paper eq. (29)).

uint8 FRONT=0
uint8 REAR=1

std_msgs/Header header     # stamp: time from which the set-point holds
uint64 sample              # sample index k it belongs to (0 when published by a user)
uint8 wheel                # FRONT or REAR
float64 slip               # lambda* [-], in [0, 1)
