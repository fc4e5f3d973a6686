# The rider's brake demand on one wheel for a span of samples: the scenario's `rider:`
# profile as the simulator publishes it, one message where the profile changes (like
# SlipSetpoint's spans). A controller with sync_rider answers sample k only with a demand
# whose span covers k (moto_brake_control/sample_sync.py), so a lockstep run uses the
# offline loop's demand for every sample. An external rider (teleop, a rider model) sends
# std_msgs/Float64 on rider_demand/<wheel> instead; it takes precedence while it carries a
# demand (docs/ros-interface.md, "The rider's demand").
# Frame (REP 105): header.frame_id front_wheel / rear_wheel. Sign: as BrakeTorqueCommand,
# a magnitude >= 0 that opposes the wheel's rolling.

uint8 FRONT=0
uint8 REAR=1

std_msgs/Header header     # stamp: time t_k of the sample it was sent with
uint64 sample              # first sample index k it holds for
uint64 last_sample         # last sample index it holds for; < sample: for `sample` only
uint8 wheel                # FRONT or REAR
float64 torque             # the demand [N m], >= 0; NaN: no rider on this wheel (the
                           #   controller may use up to T_max)
