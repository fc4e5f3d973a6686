# Desired longitudinal slip of one wheel (lambda*, paper eq. (29)).
# The simulator publishes one where the scenario's set-point changes, naming the span of
# samples it holds for; a controller with sync_setpoint answers sample k only with a
# set-point whose span covers k (moto_brake_control/sample_sync.py).

uint8 FRONT=0
uint8 REAR=1

std_msgs/Header header     # stamp: time from which the set-point holds
uint64 sample              # first sample index k it holds for (0 when published by a user)
uint64 last_sample         # last sample index it holds for; < sample: for `sample` only
uint8 wheel                # FRONT or REAR
float64 slip               # lambda* [-], in [0, 1)
