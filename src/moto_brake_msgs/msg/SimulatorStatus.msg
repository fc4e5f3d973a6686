# Run status and timing diagnostics of the simulator, published about 10 times a second,
# as an actuator's fallback changes (realtime), and once more when a run ends.
# header.frame_id base_link (the vehicle it describes).

uint8 MODE_LOCKSTEP=0
uint8 MODE_REALTIME=1

uint8 STATE_WAITING=0      # waiting for controllers / a start request
uint8 STATE_RUNNING=1
uint8 STATE_FINISHED=2     # stop speed or t_max reached
uint8 STATE_FAILED=3       # too many missed answers, or the model failed

std_msgs/Header header     # stamp: sample time t_k
uint8 mode                 # MODE_*
uint8 state                # STATE_*
string scenario            # scenario name
uint64 sample              # current sample index k
float64 sim_time           # t_k [s]
float64 realtime_factor    # simulated seconds per wall second since start
uint64 missed_front        # lockstep: samples the front controller did not answer in time;
uint64 missed_rear         #   realtime: ticks without a fresh command for that wheel
uint64 missed_ticks        # realtime: timer ticks that came too late to run (overruns)
float64 tick_jitter_p50    # realtime: |actual - ideal tick time| median [s]
float64 tick_jitter_p99    # [s]
float64 latency_p50        # command latency, sample publish -> command receipt, median [s]
float64 latency_p99        # [s]
string message             # human-readable reason for FAILED / FINISHED
# faults (docs/ros-interface.md, "Faults"):
uint64 rejected_messages   # messages refused: undecodable, or a command with a non-finite
                           #   or negative torque, another wheel's code or a sample not published yet
uint8 FALLBACK_FRONT=1
uint8 FALLBACK_REAR=2
uint8 fallback             # FALLBACK_* bits: that actuator ignores its command now (realtime:
                           #   the command is older than command_timeout) and releases;
                           #   published as it changes (a controller holds its integrator)
uint64 fallback_front      # realtime: periods the front actuator spent on its fallback
uint64 fallback_rear       # realtime: periods the rear actuator spent on its fallback
uint64 observer_holds      # lockstep: samples held back until an observer caught up
                           #   (ObserverProgress; moto_brake_sim.pacing.ObserverPacing)
