# Internals of one wheel's S-SOSM slip controller at one sample (paper Sec. II-III).
# Frame (REP 105): header.frame_id front_wheel / rear_wheel. Signs as BrakeTorqueCommand
# (torque >= 0 brakes) and SlipSetpoint (slip > 0 braking). Published for every answered
# sample; between runs nothing (TRANSIENT_LOCAL: a reader that joins late gets the last).

uint8 FRONT=0
uint8 REAR=1

# controller: which law runs
uint8 CONTROLLER_SOSM=0    # fixed-parameter sub-optimal SOSM, eqs. (3)-(4)
uint8 CONTROLLER_GS_SOSM=1 # gain-switched SOSM, eq. (18)
uint8 CONTROLLER_FS_SOSM=2 # fully switched SOSM, eqs. (16)-(17)

# phase: where in the algorithm the law is
uint8 PHASE_IDLE=0         # no sample processed yet
uint8 PHASE_INIT=1         # initialisation up to the first extremum, eqs. (6)/(13)
uint8 PHASE_OUTER=2        # outermost region Z1, variable commutation point, eqs. (14)-(15)
uint8 PHASE_SOSM=3         # inner regions: sub-optimal SOSM, eqs. (3), (16), (18)
uint8 PHASE_CUTOUT=4       # below the cut-out speed: control handed back
uint8 PHASE_FAILSAFE=5     # watchdog fail-safe

# fault_flags: bit set
uint32 FAULT_NONE=0
uint32 FAULT_STALE=1       # sensor sample older than the configured age
uint32 FAULT_INVALID=2     # sensor flagged the sample invalid (dropout)
uint32 FAULT_NAN=4         # NaN or inf in an input
uint32 FAULT_SATURATED=8   # torque held at 0 or T_max by the integrator clamp
uint32 FAULT_SETPOINT=16   # the last set-point received was outside [0, 1): refused, not applied
uint32 FAULT_REJECTED=32   # messages refused since the previous state (undecodable, sample
                           #   index out of range, set-point outside [0, 1)): rejected_messages
uint32 FAULT_LATE=64       # realtime: answers came too late for the actuator's command timeout
                           #   (a backlog worked off, or the simulator's status says the actuator
                           #   released them): the torque integrator is held at its torque before

std_msgs/Header header     # stamp: sample time t_k
uint64 sample              # sample index k answered
uint8 wheel                # FRONT or REAR
uint8 controller           # CONTROLLER_*
uint8 phase                # PHASE_*
uint8 mode                 # BrakeTorqueCommand MODE_* sent with this sample
uint8 region               # active region index (0 = outermost / highest speed band)
float64 slip               # measured slip lambda [-]
float64 slip_setpoint      # lambda* [-]
float64 sliding_variable   # s = lambda - lambda* [-], eq. (29)
float64 sliding_variable_rate  # Levant estimate of ds/dt [1/s], eq. (12)
float64 z_max              # z1 at the last extremum [-]
float64 alpha              # modulation factor in use [-]
float64 gain               # V in use [N m/s]
float64 torque_rate        # v = dT/dt commanded by the switching law [N m/s]
float64 torque             # commanded brake torque [N m]
float64 vehicle_speed      # vehicle speed used [m/s]
uint32 fault_flags         # FAULT_* bits
uint32 region_switches     # region changes since start

# Estimation (docs/control.md, "Estimation and the auto set-point"): what the node's speed
# and friction estimators saw at this sample. NaN / false / 0 where the node runs none.
uint8 SPEED_MEASURED=0     # speed_source: vehicle_speed from the vehicle_speed topic
uint8 SPEED_ESTIMATED=1    #   from the node's own estimator (wheel speeds + IMU)
uint8 POLICY_SEARCH=0      # setpoint_policy_phase: lambda* ramps up while the curve is fitted
uint8 POLICY_TRACK=1       #   lambda* follows the fitted target slip (jump test armed)
uint8 speed_source         # SPEED_*
float64 vehicle_speed_estimate  # v_hat of the speed estimator [m/s]
float64 friction_mu        # mu = Fx/Fz measured over this period [-] (NaN: no regression sample)
float64 peak_slip          # slip at the peak of the fitted mu-slip curve [-]
float64 target_slip        # smallest slip with mu >= (1 - margin) mu_peak on the fitted curve [-]
bool mu_jump               # the friction estimator declared a mu jump at this sample
uint8 setpoint_policy_phase  # POLICY_* of the auto set-point (POLICY_SEARCH under policy scenario)
uint32 rejected_messages   # input messages refused since the node started
