"""``slip_controller``: one wheel's S-SOSM slip controller as a ROS 2 node.

Subscribes (relative to the node namespace, default ``/moto``):
  ``wheel_speeds`` (WheelSpeeds), ``vehicle_speed`` (VehicleSpeed),
  ``slip_setpoint/<wheel>`` (SlipSetpoint), ``rider_profile/<wheel>`` (RiderDemand: the
  scenario's rider demand, spans), ``rider_demand/<wheel>`` (std_msgs/Float64: an
  external rider, the latest; it wins while it carries a demand, `input_check.rider_for`)
Publishes, per answered sample:
  ``brake_torque/<wheel>`` (BrakeTorqueCommand), ``controller_state/<wheel>`` (SlipControllerState)
All five are taken or published as raw CDR (:mod:`moto_brake_ros.wire`).

A command answers sample ``k`` once wheel speed, vehicle speed (and, with
``sync_setpoint``, the set-point) of sample ``k`` are in (:mod:`..sample_sync`), so a
lockstep run is bit-identical to the offline loop. The last answered sample sent again
(the lockstep simulator's start handshake: its reader may have missed the answer) gets
the same command again, and the law does not step. The law itself is
:class:`moto_brake_control.controller.SlipController`; this node only adapts messages and
parameters to it.

Parameters: ``wheel`` (front|rear), ``config`` (a controller YAML by name or path whose
values become the defaults), the shared entries of
:data:`moto_brake_control.config.PARAMETERS` (``controller``, ``speed_bands``, ...) and its
own wheel's by their short names (``V``, ``alpha_star``, ``outer.G11``, ...; the other
wheel's are not this node's), ``wheel_radius`` (required, > 0),
``sync_setpoint``, ``sync_rider`` (answer a sample only with the scenario's rider demand
for it; launch and graph set it for a scenario with a ``rider:`` profile),
``default_setpoint``, ``stale_timeout``, ``realtime_priority`` and
``cpu_dma_latency`` (:mod:`moto_brake_ros.scheduling`). Gains that break (4)/(17)/(19)
are refused at start-up (exit status 2) and at ``set_parameters`` (the reason says which
inequality).

Estimation (:mod:`moto_brake_control.node_estimation`): with ``speed_source`` estimated
(launch and graph set it from the scenario) or an ``estimation`` block in the config
(``estimation.*`` parameters, read-only), the node also takes ``imu``
(sensor_msgs/Imu, :mod:`moto_brake_ros.imu`) and the other wheel's speed, runs its own
speed estimator and its wheel's friction estimator and set-point policy, and publishes
their state in ``controller_state``; the estimators' vehicle model is the ``vehicle.*``
parameters. With ``estimated`` the node does not wait for ``vehicle_speed``.

Watchdog (:mod:`moto_brake_control.watchdog`): when no complete sample arrived for
``stale_timeout`` seconds of the steady clock (whatever the node's clock: sim time stands
still when the simulator is gone), the controller enters its fail-safe (hold, then ramp
down: ``invalid_hold_time``, ``release_rate``) and flags FAULT_STALE, unless the simulator's
``status`` says lockstep (then silence is the simulator waiting, and the law is left
alone); NaN/inf or invalid samples do the same through the law itself. Good samples clear
it. The watchdog looks every ``min(10 ms, stale_timeout / 2)`` of steady time and dates a
sample by the look that first sees it (reading the clock per sample was a noticeable share
of what a sample costs across processes), so it trips between ``stale_timeout`` and
``stale_timeout`` plus one look after the last sample. Between runs the node is silent:
a stale input after the law handed back (CUTOUT: the vehicle stopped) publishes nothing,
and a fail-safe ramp publishes until the torque is 0; the next complete sample wakes it.

Hostile input: a message that does not decode, a sample index out of range, a set-point
outside [0, 1) (:mod:`..sample_sync`) is counted (``rejected_messages`` of the state) and
flagged (FAULT_REJECTED on the next state), never raised.
"""
from __future__ import annotations

import functools
import math
import sys
import time
from array import array
from typing import Any

from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import Float64, String

from moto_brake_msgs.msg import (BrakeTorqueCommand, RiderDemand, SimulatorStatus,
                                 SlipControllerState, SlipSetpoint, VehicleSpeed, WheelSpeeds)
from moto_brake_control import baseline_config
from moto_brake_control.config import (PARAMETERS, ControllerConfig, config_label,
                                       config_from_parameters, load_controller_config,
                                       node_parameter_name, old_name_refusal, to_parameters,
                                       validate_controller_config)
from moto_brake_control.controller import (CONTROLLER_CODES, FAULT_STALE,
                                           MODE_CUTOUT, MODE_IDLE)
from moto_brake_control.factory import make_controller
from moto_brake_control.node_estimation import (ESTIMATE_FIELDS, SPEED_SOURCES,
                                                 VEHICLE_DESCRIPTIONS, VEHICLE_PREFIX,
                                                 NodeEstimation, estimate_fields,
                                                 estimation_parameter_specs, no_estimate,
                                                 runs_estimation, vehicle_from_parameters)
from moto_brake_control.input_check import (FAULT_LATE, SetpointGate, rider_demand,
                                            rider_for, state_flags)
from moto_brake_control.sample_sync import Repeat, SampleAssembler
from moto_brake_control.replay import config_document
from moto_brake_control.watchdog import LateAnswers, ReleasedActuator, SampleWatchdog
from moto_brake_ros import imu, scheduling
from moto_brake_ros.actuator import COMMAND_TIMEOUT
from moto_brake_ros.frames import wheel_frame
from moto_brake_ros.parameters import accept_integers, declare, descriptor, make_descriptor
from moto_brake_ros.intra import IntraProcess, Refusals, make_publisher, make_subscription
from moto_brake_ros.qos import control_qos, controller_output_qos, status_qos
from moto_brake_ros.runner import StartupError, run_nodes
from moto_brake_ros.topics import RIDER_DEMAND, RIDER_PROFILE, per_wheel
from moto_brake_ros.wire import HEADER_FIELDS, WHEELS, FlatCodec

# the tuples _publish builds, field by field (nodes.wire refuses a message that differs)
COMMAND_FIELDS = HEADER_FIELDS + ("sample", "wheel", "torque", "mode")
STATE_FIELDS = HEADER_FIELDS + ("sample", "wheel", "controller", "phase", "mode", "region", "slip",
                         "slip_setpoint", "sliding_variable", "sliding_variable_rate",
                         "z_max", "alpha", "gain", "torque_rate", "torque", "vehicle_speed",
                         "fault_flags", "region_switches") + ESTIMATE_FIELDS + (
                             "rejected_messages",)


# statuses a controller that is behind keeps unread (10 Hz and the actuator's changes)
STATUS_READER_DEPTH = 64


class SlipControllerNode(Node):
    """One wheel's controller; named ``slip_controller_<wheel>`` unless remapped."""

    def __init__(self, wheel: str | None = None, intra: IntraProcess | None = None, **kwargs):
        kwargs.setdefault("namespace", "/moto")
        name = kwargs.pop("node_name", None) or \
            (f"slip_controller_{wheel}" if wheel in WHEELS else "slip_controller")
        if wheel is not None:
            overrides = list(kwargs.pop("parameter_overrides", []))
            overrides.append(Parameter("wheel", value=wheel))
            kwargs["parameter_overrides"] = overrides
        super().__init__(name, **kwargs)
        self.intra = intra
        self.wheel = self._declare_str("wheel", "front", "front | rear", read_only=True)
        if self.wheel not in WHEELS:
            raise StartupError(f"parameter wheel = {self.wheel!r} must be front or rear")
        config_name = self._declare_str(
            "config", "", "controller YAML (name in config/controllers or a path) giving "
            "the defaults of the gain parameters", read_only=True)
        base = load_controller_config(config_name, validate=False) if config_name \
            else ControllerConfig()
        self.config_label = config_label(config_name, base)
        # this wheel's parameters by their short names (V, alpha_star, ...) and the shared
        # ones; the other wheel's are not this node's (they stay as the file has them)
        self._names = {ros: spec for spec in PARAMETERS
                       if (ros := node_parameter_name(self.wheel, spec.name)) is not None}
        self._names.update(estimation_parameter_specs(base))
        self._names.update(baseline_config.node_parameter_specs(base.controller))
        self._base = base
        self._refuse_old_names()
        self._declare_gain_parameters(to_parameters(base))
        radius = declare(self, "wheel_radius", 0.0, make_descriptor(
            "rolling radius [m] of this wheel (launch and graph fill it from the vehicle "
            "file)", read_only=True))
        if not 0.0 < radius < float("inf"):
            raise StartupError(f"parameter wheel_radius = {radius!r} must be > 0: the "
                               f"{self.wheel} wheel's rolling radius [m] (r_f / r_r of the "
                               "vehicle file)")
        self.sync_setpoint = self.declare_parameter(
            "sync_setpoint", True, make_descriptor(
                "answer a sample only with the set-point published for it (lockstep with "
                "the simulator's set-points); false: use the latest set-point received",
                read_only=True)).value
        self.sync_rider = self.declare_parameter(
            "sync_rider", False, make_descriptor(
                "answer a sample only with the scenario's rider demand published for it "
                "(rider_profile/<wheel>; launch and graph set it for a scenario with a "
                "rider: profile); false: the latest received", read_only=True)).value
        default_setpoint = declare(self, "default_setpoint", 0.1, make_descriptor(
            "set-point used before any is received (sync_setpoint false)", 0.0, 0.99,
            read_only=True))
        self.stale_timeout = declare(self, "stale_timeout", 0.05, make_descriptor(
            "age [s] of the last complete sample that trips the watchdog", 1e-3, 10.0))
        self.command_timeout = declare(self, "command_timeout", COMMAND_TIMEOUT, make_descriptor(
            "realtime: the actuator's command timeout [s] (the simulator's): answers "
            "later than it were not applied, and the law's torque integrator is held at "
            "its torque before them", 1e-4, 10.0, read_only=True))

        self.realtime = scheduling.declare(self)
        self.speed_source = self._declare_str(
            "speed_source", "measured", "measured | estimated: the vehicle speed from the "
            "vehicle_speed topic or from the node's estimator (launch and graph set it from "
            "the scenario)", read_only=True)
        if self.speed_source not in SPEED_SOURCES:
            raise StartupError(f"parameter speed_source = {self.speed_source!r} must be one "
                               f"of {SPEED_SOURCES}")
        model = {VEHICLE_PREFIX + n: self.declare_parameter(
            VEHICLE_PREFIX + n, float("nan"), make_descriptor(text, read_only=True)).value
            for n, text in VEHICLE_DESCRIPTIONS.items()}

        self.config = self._config_from_parameters({})
        reasons = validate_controller_config(self.config, (self.wheel,))
        if reasons:
            raise StartupError("controller parameters refused: " + "; ".join(reasons))
        # validated above for this wheel only (the other wheel's parameters are not its own)
        self.core = make_controller(self.config, self.wheel, wheel_radius=radius,
                                    validate=False)
        self.estimation = None
        if runs_estimation(self.speed_source, self.config):
            vehicle, why = vehicle_from_parameters(model)
            if vehicle is None:
                raise StartupError("; ".join(why))
            self.estimation = NodeEstimation(self.config, self.wheel, vehicle,
                                             self.speed_source)
        warm_up(self.core, self.estimation, radius)
        self.controller_code = CONTROLLER_CODES[self.config.controller]
        self.wheel_code = WHEELS.index(self.wheel)
        self.frame_id = wheel_frame(self.wheel)
        self.sync = SampleAssembler(self.sync_setpoint, default_setpoint,
                                    on_restart=self._new_run,
                                    needs_vehicle=self.speed_source == "measured",
                                    needs_imu=self.estimation is not None,
                                    sync_rider=self.sync_rider)
        self.setpoints = SetpointGate()
        self.add_on_set_parameters_callback(self._on_set_parameters)
        accept_integers(self)  # `ros2 param set ... V "[6000, 3430, 1000, 490]"`

        qos = control_qos()
        # both TRANSIENT_LOCAL: an observer whose reader the controller matches only after
        # the run started still gets the first samples (moto_brake_ros.qos)
        self.cmd_pub = make_publisher(self, intra, BrakeTorqueCommand,
                                      f"brake_torque/{self.wheel}", controller_output_qos(),
                                      FlatCodec(BrakeTorqueCommand, COMMAND_FIELDS))
        # published for every sample, readers or not (cheap as raw CDR): a reader is served
        # from the moment DDS matches it, not from when this node hears of the match
        self.state_pub = make_publisher(self, intra, SlipControllerState,
                                        f"controller_state/{self.wheel}",
                                        controller_output_qos(),
                                        FlatCodec(SlipControllerState, STATE_FIELDS))
        # The effective configuration, latched: a bag of the run then holds what
        # `moto-brake replay-check` needs to rebuild this controller.
        self.config_pub = self.create_publisher(String, f"controller_config/{self.wheel}",
                                                status_qos())
        # taken raw and decoded to tuples (moto_brake_ros.wire): rclpy's own
        # conversion to message objects was a tenth of a sample's cost across processes
        ws, vs, sp = FlatCodec(WheelSpeeds), FlatCodec(VehicleSpeed), FlatCodec(SlipSetpoint)
        # undecodable messages; the assembler counts the rest
        self._reject = reject = Refusals(self.get_logger())
        self._rejected_published = 0
        k, speed, valid = ws.index("sample"), ws.index(self.wheel), ws.index(f"{self.wheel}_valid")
        other = WHEELS[1 - WHEELS.index(self.wheel)]
        o_speed, o_valid = ws.index(other), ws.index(f"{other}_valid")
        make_subscription(
            self, intra, WheelSpeeds, "wheel_speeds",
            lambda m: self._on_input(self.sync.wheel(
                m[k], m[0] * 1_000_000_000 + m[1], m[speed], m[valid], m[o_speed],
                m[o_valid])), qos, codec=ws, on_reject=reject)
        if self.estimation is not None:
            dt = self.core.dt
            make_subscription(
                self, intra, imu.codec().msg_type, "imu",
                lambda m: self._on_input(self.sync.imu(imu.sample_index(m[0], m[1], dt),
                                                       imu.read_imu(m))),
                qos, codec=imu.codec(), on_reject=reject)
        v_k, v_speed, v_valid = (vs.index(f) for f in ("sample", "speed", "valid"))
        make_subscription(
            self, intra, VehicleSpeed, "vehicle_speed",
            lambda m: self._on_input(self.sync.vehicle(m[v_k], m[v_speed], m[v_valid])),
            qos, codec=vs, on_reject=reject)
        s_k, s_slip, s_last = (sp.index(f) for f in ("sample", "slip", "last_sample"))
        make_subscription(
            self, intra, SlipSetpoint, f"slip_setpoint/{self.wheel}",
            lambda m: self._on_setpoint(m[s_k], m[s_slip], m[s_last]), qos, codec=sp,
            on_reject=reject)
        # the scenario's rider demand, spans paired by sample index like the set-points
        rd = FlatCodec(RiderDemand)
        r_k, r_torque, r_last = (rd.index(f) for f in ("sample", "torque", "last_sample"))
        make_subscription(
            self, intra, RiderDemand, per_wheel(RIDER_PROFILE, self.wheel),
            lambda m: self._on_input(self.sync.rider(m[r_k], rider_demand(m[r_torque]),
                                                     m[r_last])),
            qos, codec=rd, on_reject=reject)
        # an external rider's brake demand [N m] (the latest; NaN until one arrives, or
        # after a negative or non-finite one: no external rider)
        self.rider = math.nan
        self.create_subscription(Float64, per_wheel(RIDER_DEMAND, self.wheel), self._on_rider,
                                 qos)
        # the simulator's pacing mode decides what the watchdog does (..watchdog), and its
        # actuator's fallback whether the integrator is held; taken raw: a status that does
        # not deserialize is counted, not raised. Deeper than the writer's latched one: a
        # controller that is behind reads each status in its turn, not only the newest.
        status_reader = status_qos()
        status_reader.depth = STATUS_READER_DEPTH
        self.create_subscription(SimulatorStatus, "status", self._on_status, status_reader,
                                 raw=True)
        self._last_input: Any = None
        self._answer: tuple | None = None  # the command of the last answered sample
        self._last_mode = MODE_IDLE
        self._estimate = no_estimate(self.speed_source)
        self._samples = 0  # complete samples answered; the watchdog dates them
        self.watchdog = SampleWatchdog(self.stale_timeout, self.core.dt)
        # realtime only (the status says so): answers too late for the actuator
        self._late = LateAnswers(self.command_timeout, self.core.dt)
        self._released = ReleasedActuator(self.command_timeout, self.core.dt)
        self._fallback_bit = SimulatorStatus.FALLBACK_FRONT if self.wheel == "front" else \
            SimulatorStatus.FALLBACK_REAR
        self._realtime = False
        self.late_holds = 0  # times the integrator was held back for that
        self.release_holds = 0  # times the actuator said it released this wheel's commands
        self._silence_reported = False
        # A steady timer on the steady clock: it costs nothing per sample and runs when
        # sim time stands still.
        self.create_timer(min(0.01, self.stale_timeout / 2), self._watchdog,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.radius = radius
        self._publish_config()
        self.get_logger().info(
            f"{self.config.controller} on the {self.wheel} wheel, r = {radius:.3f} m, "
            f"{self.config.n_regions} region(s), dt = {self.core.dt:g} s")

    # ---------------------------------------------------------------- parameters
    def _declare_str(self, name, default, text, read_only=False) -> str:
        return self.declare_parameter(name, default, make_descriptor(text, read_only=read_only)).value

    def _refuse_old_names(self) -> None:
        """``-p front.V:=...`` (the names before a node held only its own wheel's): refused
        with the name the parameter has now."""
        given = getattr(self, "_parameter_overrides", {})  # rclpy: the command line's -p
        why = old_name_refusal(self.wheel, given)
        if why:
            raise StartupError(why)

    def _declare_gain_parameters(self, defaults: dict) -> None:
        # an integer for a double is converted; any other refusal names the schema's rule
        for ros, spec in self._names.items():
            declare(self, ros, defaults[spec.name], descriptor(spec),
                    check=functools.partial(spec.refusal, name=ros))

    def _config_from_parameters(self, changes: dict) -> ControllerConfig:
        """The configuration from this node's parameters (``changes``: by their ROS names)
        on top of the file's (the other wheel's parameters)."""
        values = {spec.name: self.get_parameter(ros).value for ros, spec in self._names.items()}
        values.update({self._names[ros].name: v for ros, v in changes.items()})
        # rclpy hands double arrays over as array('d'): the core takes plain sequences
        return config_from_parameters({k: list(v) if isinstance(v, array) else v
                                       for k, v in values.items()}, base=self._base)

    def _on_set_parameters(self, params: list[Parameter]) -> SetParametersResult:
        changes = {p.name: p.value for p in params if p.name in self._names}
        for p in params:
            if p.name == "stale_timeout":
                self.stale_timeout = self.watchdog.stale_timeout = p.value
        if not changes:
            return SetParametersResult(successful=True)
        try:
            candidate = self._config_from_parameters(changes)
        except ValueError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        reasons = validate_controller_config(candidate, (self.wheel,))
        if reasons:
            return SetParametersResult(successful=False, reason="; ".join(reasons))
        # Applied now; the executor is single-threaded, so the next sample is the
        # first to see the new gains.
        self.core.retune(candidate, validate=False)  # this wheel's checked above
        self.config = candidate
        self._publish_config()
        self.get_logger().info(f"retuned: {changes}")
        return SetParametersResult(successful=True)

    def _publish_config(self) -> None:
        est = self.estimation
        self.config_pub.publish(String(data=config_document(
            self.config, self.wheel, self.radius, self.speed_source,
            est.vehicle if est is not None else None, self.config_label)))

    # ---------------------------------------------------------------- samples
    def _on_input(self, ready) -> None:
        if ready is None:
            return
        if ready.__class__ is Repeat:
            # answered already: the same command again (the simulator has not had it)
            if self._answer is not None and self._answer[3] == ready.sample:
                self.cmd_pub.publish_values(self._answer)
            return
        self._last_input = ready
        self._samples += 1
        late = self._hold_if_late(ready.sample)
        if self.estimation is None:
            out = self.core.step(ready.wheel_speed, ready.vehicle_speed, ready.slip_setpoint,
                                 ready.valid, rider_for(self.rider, ready.rider))
            self._last_mode = out.mode
            self._answer = self._publish(ready.sample, ready.stamp_ns, out, 0, late)
            return
        est = self.estimation.step(self.core, ready.wheel_speed, ready.wheel_valid,
                                   ready.other_wheel_speed, ready.other_valid, ready.imu,
                                   ready.vehicle_speed, ready.vehicle_valid,
                                   ready.slip_setpoint, rider_for(self.rider, ready.rider))
        # what the law used, for the state message and the watchdog's repeats
        ready.vehicle_speed, ready.slip_setpoint = est.vehicle_speed, est.wheel.setpoint
        self._estimate = estimate_fields(self.speed_source, est)
        self._last_mode = est.output.mode
        self._answer = self._publish(ready.sample, ready.stamp_ns, est.output, 0, late)

    def _hold_if_late(self, sample: int) -> int:
        """Realtime: once this controller's answers are known to have come too late to be
        applied (a backlog worked off: :class:`~moto_brake_control.watchdog.LateAnswers`),
        cut the law's torque integrator back to where it was before the first of them; while
        the simulator's status says the actuator releases them
        (:class:`~moto_brake_control.watchdog.ReleasedActuator`), hold it there; FAULT_LATE
        for this sample's state if either."""
        if not self._realtime:
            return 0
        torque = self._late.cut(sample, time.monotonic_ns(), self.core.T)
        if torque is not None:
            self.core.T = min(self.core.T, torque)
            self.late_holds += 1
            self.get_logger().warning(
                f"answers more than {self.command_timeout:g} s late (a backlog worked off): "
                "the actuator had released them; the torque integrator is held at "
                f"{torque:.0f} N m, where it was before them ({self.late_holds} so far)",
                throttle_duration_sec=1.0)
        held = self._released.answer(sample, self.core.T)
        if held is not None:
            self.core.T = min(self.core.T, held)
        return FAULT_LATE if torque is not None or held is not None else 0

    def _on_rider(self, msg) -> None:
        self.rider = rider_demand(msg.data)

    def _on_setpoint(self, sample: int, slip: float, last_sample: int) -> None:
        # a set-point outside [0, 1) is refused, counted and flagged (input_check)
        if not self.setpoints.accept(slip):
            self.get_logger().warning(f"{self.setpoints.last_reason}: refused, not applied "
                                      f"({self.setpoints.refused} so far)",
                                      throttle_duration_sec=1.0)
            return
        self._on_input(self.sync.setpoint(sample, slip, last_sample))

    def _new_run(self) -> None:
        # The simulator restarted at sample 0: a new run, the controller starts afresh.
        self.get_logger().info("sample index went back to 0: new run, controller reset")
        self.core.reset()
        self._answer = None
        if self.estimation is not None:
            self.estimation.reset()
            self._estimate = no_estimate(self.speed_source)
        self._last_input = None
        self._late.reset()
        self._released.reset()

    def _on_status(self, data: bytes) -> None:
        from rclpy.serialization import deserialize_message

        try:
            status = deserialize_message(data, SimulatorStatus)
        except Exception as exc:  # rclpy's own error types for bytes that do not decode
            self._reject(f"SimulatorStatus: {len(data)} bytes that do not deserialize ({exc})")
            return
        self.watchdog.lockstep = status.mode == SimulatorStatus.MODE_LOCKSTEP
        self._realtime = status.mode == SimulatorStatus.MODE_REALTIME
        if self._realtime and status.state == SimulatorStatus.STATE_RUNNING:
            released = bool(status.fallback & self._fallback_bit)
            if released and self._released.hold is None:
                self.release_holds += 1
                self.get_logger().warning(
                    f"the actuator releases this wheel's commands (sample {status.sample}: "
                    f"they come more than {self.command_timeout:g} s late): the torque "
                    f"integrator is held until it applies them again ({self.release_holds} "
                    "so far)", throttle_duration_sec=1.0)
            self._released.report(released, status.sample, self.core.T)

    def _watchdog(self) -> None:
        last = self._last_input
        if last is None:
            return
        periods = self.watchdog.look(time.monotonic_ns(), self._samples)
        if self.watchdog.silent and not self._silence_reported:
            self._silence_reported = True
            self.get_logger().warning(
                f"no sample for {self.stale_timeout:g} s: " + (
                    "lockstep, the simulator waits; the law is left alone"
                    if self.watchdog.lockstep else "fail-safe"))
        elif not self.watchdog.silent:
            self._silence_reported = False
        if periods > 0 and self._last_mode in (MODE_CUTOUT, MODE_IDLE):
            # the run is over (the law had handed back: the vehicle stopped) or never
            # began: silent until the next sample, the last state stays latched
            self._last_input = None
            return
        if periods <= 0:
            return
        # Run the law's fail-safe once per control period that went by without data.
        for _ in range(periods):
            out = self.core.step(last.wheel_speed, last.vehicle_speed, last.slip_setpoint,
                                 False, rider_for(self.rider, last.rider))
        self._publish(last.sample, self.get_clock().now().nanoseconds, out, FAULT_STALE)
        if out.torque == 0.0:
            self._last_input = None  # ramped down: silent until the next sample

    def _publish(self, sample: int, stamp_ns: int, out, extra_flags: int,
                 node_flags: int = 0) -> tuple:
        """Publish the command and the state of ``sample``; returns the command's tuple.
        ``extra_flags``: the watchdog's (FAULT_STALE); ``node_flags``: more bits (FAULT_LATE)."""
        sec, nanosec = divmod(stamp_ns, 1_000_000_000)
        command = (sec, nanosec, self.frame_id, sample, self.wheel_code, out.torque,
                   out.mode)  # COMMAND_FIELDS
        self.cmd_pub.publish_values(command)
        rejected = self._reject.count + self.sync.rejected
        flags = state_flags(out.fault_flags, extra_flags, self.setpoints.flagged,
                            rejected != self._rejected_published) | node_flags
        self._rejected_published = rejected
        self.state_pub.publish_values((  # STATE_FIELDS
            sec, nanosec, self.frame_id, sample, self.wheel_code, self.controller_code, out.phase,
            out.mode, out.region, out.slip, out.setpoint, out.s, out.s_dot_hat, out.z_max,
            out.alpha, out.V, out.torque_rate, out.torque, self._last_input.vehicle_speed,
            flags, out.region_switches, *self._estimate, rejected))
        return command


def warm_up(core, estimation, radius: float) -> None:
    """One sample through copies of the law and the estimators, at start-up: the first
    call of each compiled function goes through numba's dispatcher once (~16 ms for
    ``abs``'s per-sample path here), which a realtime run's first samples would otherwise
    pay, late enough for the actuator to release them. The node's own objects are not
    touched: its first sample is the offline loop's first."""
    import copy

    core = copy.deepcopy(core)
    v = 20.0  # [m/s] a rolling wheel: any finite sample goes the same compiled way
    if estimation is None:
        core.step(v / radius, v, 0.1, True, math.nan)
        return
    copy.deepcopy(estimation).step(core, v / radius, True, v / radius, True,
                                   (0.0, -9.81, 0.0, True), v, True, 0.1, math.nan)


def create_node(wheel: str | None = None, intra: IntraProcess | None = None,
                **kwargs) -> SlipControllerNode:
    """Build the node in an initialised rclpy context (kwargs go to ``rclpy.node.Node``)."""
    return SlipControllerNode(wheel, intra, **kwargs)


def wheel_from_arguments(argv: list[str]) -> str | None:
    """The ``wheel`` given as ``-p wheel:=X`` on the command line (to name the node)."""
    for i, arg in enumerate(argv[:-1]):
        if arg in ("-p", "--param") and argv[i + 1].startswith("wheel:="):
            return argv[i + 1].split(":=", 1)[1]
    return None


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv if argv is None else argv)
    wheel = wheel_from_arguments(args)
    # the wheel parameter itself still comes from the command line; only the name uses it
    return run_nodes(lambda context: [create_node(
        context=context, node_name=f"slip_controller_{wheel}" if wheel in WHEELS else None)],
        args, errors=(ValueError,))


if __name__ == "__main__":
    sys.exit(main())
