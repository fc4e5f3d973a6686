"""``simulator``: the motorcycle braking model as a ROS 2 node.

Publishes (relative to the namespace, default ``/moto``): per sample k ``wheel_speeds``
(WheelSpeeds), ``vehicle_speed`` (VehicleSpeed) and ``imu`` (sensor_msgs/Imu,
:mod:`moto_brake_ros.imu`), as raw CDR (:mod:`.wire`), and
``vehicle_state`` (VehicleState, ground truth) while somebody subscribes;
``slip_setpoint/front|rear`` (SlipSetpoint, unless ``publish_setpoints`` is false) where
the scenario's set-point changes, naming the samples it holds for; likewise
``rider_profile/front|rear`` (RiderDemand) where a scenario with a ``rider:`` profile
changes its demand (:mod:`.rider`); ``/clock`` every
``clock_period``; ``status`` (SimulatorStatus, 10 Hz, as an actuator's fallback changes
(realtime), and at the end; TRANSIENT_LOCAL).
Subscribes: ``brake_torque/front|rear`` (BrakeTorqueCommand), ``observer_progress``
(ObserverProgress: how far a recorder or probe has taken the run).
Services: ``~/start``, ``~/reset`` (std_srvs/Trigger).

Modes
- ``lockstep``: sample k is published, and the model advances one control period only
  when every expected controller (``controllers``) has answered sample k. Deterministic,
  as fast as the graph allows, and bit-identical to the offline loop
  (:mod:`moto_brake_eval.closed_loop`). A controller that does not answer within
  ``answer_timeout`` wall seconds: its last command is held, the miss is counted and
  reported, and after ``max_misses`` misses in a row the run fails with a clear error.
  The start is a handshake (:class:`moto_brake_sim.pacing.StartHandshake`): sample 0
  is never passed over; after a match re-made on the simulator's side or a miss it goes
  out again until every expected controller has answered it (a reader or an answer lost
  to a match that DDS completed on one side only).
  Observers that report their progress hold the run when more than ``observer_lead``
  samples behind, so a loaded recorder slows the run instead of losing messages
  (:class:`moto_brake_sim.pacing.ObserverPacing`).
- ``realtime``: at every control-period deadline of the wall clock (the spin loop wakes
  the node: :meth:`SimulatorNode.wall_deadline`) the model advances one period with the
  latest command of each wheel; a tick later than a period moves the schedule on instead
  of running the model through samples nobody saw (:mod:`moto_brake_sim.pacing`). Tick
  lateness, command latency and missed ticks are measured and published in ``status``.
  A command older than ``command_timeout`` (plant time) is not applied: the actuator
  releases (:class:`moto_brake_sim.pacing.CommandTimeout`), counted and flagged in
  ``status`` (``fallback``, ``fallback_front|rear``).

Hostile input: a command that does not decode, with a non-finite or negative torque,
another wheel's code or a sample not yet published is dropped and counted
(``rejected_messages`` of ``status``), never raised.

``realtime_priority`` and ``cpu_dma_latency`` (:mod:`.scheduling`): the process's threads
under SCHED_FIFO; a PM QoS request on while samples are in flight (the whole run in
lockstep; in realtime from each tick until every expected controller answered it).

The model, sensors and scenario are :class:`moto_brake_sim.simulation.Simulation`, the run's
states, its start and its end :class:`moto_brake_sim.run_state.RunState` (what the start
waits for: :class:`moto_brake_sim.run_state.GraphNeeds`); this node moves the samples and
commands through ROS and acts on their answers.
"""
from __future__ import annotations

import functools
import sys
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from std_srvs.srv import Trigger

from moto_brake_msgs.msg import (BrakeTorqueCommand, ObserverProgress, SimulatorStatus,
                                 SlipSetpoint, VehicleSpeed, VehicleState, WheelSpeeds)
from moto_brake_ros import imu, scheduling
from moto_brake_ros.actuator import COMMAND_TIMEOUT
from moto_brake_ros.frames import BASE_FRAME, wheel_frame
from moto_brake_ros.parameters import declare, make_descriptor
from moto_brake_ros.intra import (CountedPublisher, IntraProcess, Refusals, make_publisher,
                                  make_subscription, readers_to_match)
from moto_brake_ros.qos import (CONTROL_DEPTH, control_qos, observer_qos, progress_qos,
                                status_qos)
from moto_brake_ros.runner import ExitRequest, StartupError, run_nodes
from moto_brake_ros.wire import WHEELS, FlatCodec
from moto_brake_sim.nodes.messages import (VEHICLE_SPEED_FIELDS, WHEEL_SPEEDS_FIELDS,
                                           fill_setpoint, fill_truth, stamp, status_message,
                                           vehicle_speed_values, wheel_speeds_values)
from moto_brake_sim.nodes.rider import RiderPublication
from moto_brake_sim.pacing import (CommandTimeout, LockstepPacing, ObserverPacing,
                                   RealtimePacing, StartHandshake, applied_torques,
                                   command_refusal, unanswered)
from moto_brake_sim.run_state import Ending, GraphCounts, GraphNeeds, RunState
from moto_brake_sim.setpoint_spans import SetpointSpans
from moto_brake_sim.timing import RecentValues, SendTimes

MODES = ("lockstep", "realtime")


class SimulatorNode(Node):
    """The simulator; ``intra`` (an :class:`..intra.IntraProcess`) when composed with the
    controllers in one process."""

    def __init__(self, intra: IntraProcess | None = None, **kwargs):
        kwargs.setdefault("namespace", "/moto")
        super().__init__("simulator", **kwargs)
        self.intra = intra
        p = self._param
        self.scenario_name = p("scenario", "paper_steps", "scenario name (config/scenarios) or "
                               "YAML path", read_only=True)
        self.mode = p("mode", "lockstep", "lockstep | realtime", read_only=True)
        if self.mode not in MODES:
            raise StartupError(f"parameter mode = {self.mode!r} must be one of {MODES}")
        vehicle_file = p("vehicle_config", "", "vehicle YAML path; empty = default",
                         read_only=True)
        roads_file = p("roads_config", "", "roads YAML path; empty = default", read_only=True)
        # `-p controllers:=[]` (open loop) arrives as an untyped empty array: None
        self.controllers = list(p("controllers", list(WHEELS), "wheels whose commands are "
                                  "expected (lockstep waits for them)", read_only=True) or [])
        bad = [w for w in self.controllers if w not in WHEELS]
        if bad or len(set(self.controllers)) != len(self.controllers):
            raise StartupError(f"parameter controllers = {self.controllers} must list distinct "
                               f"wheels of {WHEELS}")
        self.publish_setpoints = p("publish_setpoints", True, "publish the scenario's slip "
                                   "set-points (false: somebody else does)")
        self.answer_timeout = p("answer_timeout", 2.0, "lockstep: wall seconds to wait for an "
                                "answer before the last command is held", lo=0.0, hi=3600.0)
        self.command_timeout = p("command_timeout", COMMAND_TIMEOUT, "realtime: plant seconds after "
                                 "which a wheel's latest command is too old to apply: the "
                                 "actuator releases until a fresh one comes", lo=1e-4, hi=10.0)
        self.max_misses = p("max_misses", 25, "lockstep: misses in a row of one controller "
                            "that fail the run; 0 = never fail", lo=0, hi=10**9)
        self.autostart = p("autostart", True, "start once the controllers are matched "
                           "(false: wait for ~/start, then for the controllers)")
        self.extra_subscribers = p("extra_subscribers", 0, "the start also waits for this "
                                   "many subscribers of vehicle_state, status and /clock "
                                   "(e.g. a recorder)", lo=0, hi=1000)
        self.observer_lead = p("observer_lead", 2000, "lockstep: samples the run may be "
                               "ahead of its slowest observer (ObserverProgress, e.g. a "
                               "recorder); 0 = never wait for observers", lo=0,
                               hi=CONTROL_DEPTH - 1)
        self.observer_timeout = p("observer_timeout", 10.0, "lockstep: wall seconds an "
                                  "observer that holds the run may report no progress "
                                  "before it is dropped", lo=0.0, hi=3600.0)
        self.exit_on_finish = p("exit_on_finish", False, "exit (status 0, or 1 on failure) "
                                "when the run ends")
        self.wait_for_imu = p("wait_for_imu", False, "the start also waits for every expected "
                              "controller to subscribe imu (always with speed_source "
                              "estimated; set it for controllers with an estimation block)")
        self.publish_clock = p("publish_clock", True, "publish /clock (sim time)")
        self.clock_period = p("clock_period", 0.01, "sim-time seconds between /clock "
                              "messages (0: every sample); keep it below the controllers' "
                              "stale_timeout", lo=0.0, hi=60.0)
        setup = scheduling.declare(self)
        # the process gets the priority; the latency request is the node's own, on only while
        # samples are in flight (scheduling's docstring says why)
        self.realtime = scheduling.RealtimeSetup(priority=setup.priority)
        self.cpu_latency = scheduling.LatencyRequest(setup.cpu_dma_latency) \
            if setup.cpu_dma_latency >= 0 else None

        from moto_brake_sim.params import load_roads, load_vehicle
        from moto_brake_sim.scenario import load_scenario

        self.vehicle = load_vehicle(vehicle_file or None)
        self.roads = load_roads(roads_file or None)
        self.scenario = load_scenario(self.scenario_name, roads=self.roads)
        self.dt = self.scenario.dt
        # /clock every n-th sample: a message to every use_sim_time node per sample was
        # the dearest publish of the lockstep loop across processes
        self._clock_every = max(1, int(round(self.clock_period / self.dt)))

        qos = control_qos()
        # the two messages of every sample go out as tuples, serialized by nodes.wire
        self.wheel_pub = make_publisher(self, intra, WheelSpeeds, "wheel_speeds", qos,
                                        FlatCodec(WheelSpeeds, WHEEL_SPEEDS_FIELDS))
        self.speed_pub = make_publisher(self, intra, VehicleSpeed, "vehicle_speed", qos,
                                        FlatCodec(VehicleSpeed, VEHICLE_SPEED_FIELDS))
        # the IMU of the sample: what a controller with speed_source estimated waits for
        self.imu_pub = make_publisher(self, intra, imu.codec().msg_type, "imu", qos, imu.codec())
        self._imu_variance = imu.noise_variances(self.scenario.sensors.imu.noise)
        self.truth_pub = make_publisher(self, intra, VehicleState, "vehicle_state",
                                        observer_qos())
        self.setpoint_pubs = [make_publisher(self, intra, SlipSetpoint, f"slip_setpoint/{w}", qos)
                              for w in WHEELS]
        self.rider = RiderPublication(self, intra, self.scenario, qos)
        self.clock_pub = CountedPublisher(self, ClockMsg, "/clock", qos)
        self.status_pub = self.create_publisher(SimulatorStatus, "status", status_qos())
        # taken raw, decoded to (..., sample, wheel, torque, mode) tuples (nodes.wire)
        command = FlatCodec(BrakeTorqueCommand)
        self._command_fields = (command.index("sample"), command.index("torque"),
                                command.index("wheel"))
        self._reject = Refusals(self.get_logger())
        # writers each command reader ever matched (the start handshake watches them)
        self._command_matches = [0, 0]
        self.command_subs = [
            make_subscription(self, intra, BrakeTorqueCommand, f"brake_torque/{w}",
                              lambda m, i=i: self._on_command(i, m), qos, codec=command,
                              on_reject=self._reject,
                              on_matched=functools.partial(self._on_command_match, i))
            for i, w in enumerate(WHEELS)]
        # observers that want every message report how far they are (pacing.ObserverPacing)
        self.create_subscription(ObserverProgress, "observer_progress", self._on_observer,
                                 progress_qos())
        self.create_service(Trigger, "~/start", self._on_start)
        self.create_service(Trigger, "~/reset", self._on_reset)

        self._expected = [w in self.controllers for w in WHEELS]
        estimates = self.wait_for_imu or self.scenario.speed_source == "estimated"
        self.graph_needs = GraphNeeds(
            (self._expected[0], self._expected[1]), self.extra_subscribers,
            f"speed_source {self.scenario.speed_source}, wait_for_imu {self.wait_for_imu}: "
            "controllers that estimate the speed" if estimates else "", self.publish_setpoints)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.exit_request: ExitRequest | None = None  # set by the runner
        self._msgs = (VehicleState(),
                      [SlipSetpoint(wheel=i) for i in range(2)], ClockMsg())
        self._msgs[0].header.frame_id = BASE_FRAME
        for i, w in enumerate(WHEELS):
            self._msgs[1][i].header.frame_id = wheel_frame(w)
        self.spans = SetpointSpans()
        self.run = RunState(self.autostart, self.exit_on_finish)
        self._reset_run()
        self.create_timer(0.1, self._publish_status, clock=self._steady)
        # latched from the start: a controller learns the pacing mode (its watchdog's rule)
        # as it matches, before the first sample can reach it
        self._publish_status()
        # start-up, answer time-outs and open-loop runs are driven from here
        self.create_timer(min(0.02, self.answer_timeout / 4) if self.answer_timeout > 0
                          else 0.02, self._check_progress, clock=self._steady)
        self.get_logger().info(
            f"scenario {self.scenario.name!r}, {self.mode}, dt = {self.dt:g} s, controllers "
            f"{self.controllers or 'none (open loop)'}")

    # ------------------------------------------------------------------ parameters
    def _param(self, name, default, text, read_only=True, lo=None, hi=None):
        # Every simulator parameter is read when the node starts: a change at run time
        # would be silently ignored, so ROS refuses it (read-only) and says so. A number
        # outside [lo, hi] or NaN is refused naming the parameter; an integer where a
        # double is declared is taken as the double (moto_brake_ros.parameters).
        return declare(self, name, default, make_descriptor(
            text + (f"; in [{lo:g}, {hi:g}]" if lo is not None else ""), lo, hi, read_only,
            integer=isinstance(default, int) and not isinstance(default, bool)))

    # ------------------------------------------------------------------ run control
    def _reset_run(self) -> tuple[bool, str]:
        from moto_brake_sim.simulation import Simulation

        self.sim = Simulation(self.scenario, vehicle=self.vehicle, roads=self.roads)
        self.spans.reset(self.sim)
        self.rider.reset(self.sim)
        reply = self.run.reset()
        self.commands = [0.0, 0.0]
        self.answers = LockstepPacing((self._expected[0], self._expected[1]), self.answer_timeout,
                                      self.max_misses)
        self.schedule = RealtimePacing(self.dt)
        self.opening = StartHandshake()
        self._opening_spans: tuple[list, list] = ([], [])  # what sample 0 went out with
        self.observers = ObserverPacing(self.observer_lead, self.observer_timeout)
        self._held = False  # lockstep: the next sample waits for an observer
        self.actuator = CommandTimeout(self.dt, self.command_timeout)
        self._fallback_published = list(self.actuator.on_fallback)  # as the last status said
        self.last_command_sample = self.actuator.last_sample
        self.jitter = RecentValues()
        self.latency = RecentValues()
        self._sent_at = SendTimes()
        self._started_wall: float | None = None
        self._published_at = 0.0
        return reply

    @property
    def state(self) -> int:
        """The run's ``SimulatorStatus.STATE_*`` code (:mod:`moto_brake_sim.run_state`)."""
        return self.run.state

    def _on_start(self, request, response):
        response.success, response.message = self.run.request_start()
        return response

    def _on_reset(self, request, response):
        self._in_flight(False)
        response.success, response.message = self._reset_run()
        return response

    def start(self) -> None:
        """Begin the run now (the graph is assumed ready; see ``graph_ready``)."""
        self.run.begin()
        self._started_wall = time.monotonic()
        self.get_logger().info("run started")
        self._in_flight(True)
        self._publish_sample()
        # the wall-clock origin is sample 0 on the wire: the first publish to a new reader
        # sets up its transport (several realtime periods)
        self._started_wall = time.monotonic()
        self.schedule.start(self._started_wall)

    def graph_ready(self) -> bool:
        """Every expected controller is matched, and ``extra_subscribers`` observers of the
        ground truth and the status (a recorder, a test probe): the start waits for it."""
        return not self.waiting_for()

    def waiting_for(self) -> str:
        """What the start still waits for ('' when nothing): see :meth:`graph_ready`."""
        observed = (self.truth_pub, self.status_pub) + \
            ((self.clock_pub,) if self.publish_clock else ())
        front, rear = self.command_subs
        per_sample = (self.wheel_pub, self.speed_pub, self.imu_pub, self.truth_pub,
                      *self.setpoint_pubs, *self.rider.pubs) + \
            ((self.clock_pub,) if self.publish_clock else ())
        return self.rider.missing(self._expected) or self.graph_needs.missing(GraphCounts(
            wheel_speeds=self.wheel_pub.get_subscription_count(),
            vehicle_speed=self.speed_pub.get_subscription_count(),
            imu=self.imu_pub.get_subscription_count(),
            observers=tuple(pub.get_subscription_count() for pub in observed),
            commands=(front.get_publisher_count(), rear.get_publisher_count()),
            setpoints=(self.setpoint_pubs[0].get_subscription_count(),
                       self.setpoint_pubs[1].get_subscription_count()),
            unmatched=tuple((pub.topic_name, readers_to_match(self, pub))
                            for pub in per_sample)))

    # ------------------------------------------------------------------ samples
    def _publish_sample(self) -> None:
        sample = self.sim.sample()
        k = sample.k
        sample_stamp = stamp(sample.t)
        truth, clock = self._msgs[0], self._msgs[2]
        # a set-point only where it changes, naming the samples it holds for: two
        # messages per sample fewer, and the controllers still pair by sample index
        spans = self.spans.due(k, (sample.setpoint_f, sample.setpoint_r)) \
            if self.publish_setpoints else []
        self._send_setpoints(spans, sample_stamp)
        riders = self.rider.publish(sample, sample_stamp)
        if k == 0:
            self._opening_spans = (spans, riders)
        self._send_measurements(sample, sample_stamp)
        wheel_speeds = wheel_speeds_values(sample_stamp.sec, sample_stamp.nanosec, sample)
        self.answers.published()
        now = time.monotonic()
        self._published_at = now
        if self.mode == "realtime":
            # realtime commands answer older samples too: keep when each went out
            self._sent_at.sent(k, now)
        elif k == 0:
            self.opening.sent(now, self._opening_matches())
        # the wheel speeds complete a controller's input
        self.wheel_pub.publish_values(wheel_speeds)
        # Nobody waits for these: they go out after the sample, off the loop's critical
        # path, and only to listeners (serialising the ground truth costs about as much as
        # the physics step). The state is still x_k: the model advances only on the answers.
        if self.truth_pub.get_subscription_count():
            fill_truth(truth, self.sim.state, self.roads, sample_stamp, k)
            self.truth_pub.publish(truth)
        if self.publish_clock and k % self._clock_every == 0 and \
                self.clock_pub.get_subscription_count():
            clock.clock = sample_stamp
            self.clock_pub.publish(clock)

    def _send_setpoints(self, spans: list, at) -> None:
        setpoints = self._msgs[1]
        for span in spans:
            fill_setpoint(setpoints[span.wheel], span, at)
            self.setpoint_pubs[span.wheel].publish(setpoints[span.wheel])

    def _send_measurements(self, sample, at) -> None:
        """The vehicle speed and the IMU of ``sample`` (the wheel speeds go out last)."""
        sec, nanosec = at.sec, at.nanosec
        self.speed_pub.publish_values(vehicle_speed_values(sec, nanosec, sample))
        self.imu_pub.publish_values(imu.imu_values(sec, nanosec, sample.ax, sample.az,
                                                   sample.pitch_rate, sample.valid_imu,
                                                   self._imu_variance))

    def _on_command_match(self, wheel: int, total: int) -> None:
        self._command_matches[wheel] = total

    def _opening_matches(self) -> int:
        """Matches ever made by the writers of the sample's topics and the command readers:
        one made after sample 0 went out has not had it (the start handshake)."""
        writers = (self.wheel_pub, self.speed_pub, self.imu_pub, *self.setpoint_pubs,
                   *self.rider.pubs)
        return sum(pub.matches for pub in writers) + sum(self._command_matches)

    def _send_opening_again(self) -> None:
        """The start handshake (lockstep, :mod:`moto_brake_sim.pacing`): sample 0 again,
        the spans it went out with to the wheels that have not answered it, then its sensor
        messages. The ground truth and /clock are not sent again (observers have them)."""
        sample = self.sim.sample()
        at = stamp(sample.t)
        if self.opening.resends == 1:
            self.get_logger().info(
                "sample 0 sent again: an expected controller has not answered it, and a "
                "match was re-made or the answer is late (DDS matches the two sides of a "
                "topic on their own)")
        silent = [not answered for answered in self.answers.answered]
        setpoints, riders = self._opening_spans
        self._send_setpoints([span for span in setpoints if silent[span.wheel]], at)
        self.rider.send([span for span in riders if silent[span.wheel]], at)
        self._send_measurements(sample, at)
        self.wheel_pub.publish_values(wheel_speeds_values(at.sec, at.nanosec, sample))

    def _torques(self) -> tuple[float, float]:
        return applied_torques((self._expected[0], self._expected[1]), self.commands,
                               self.sim.open_loop_command(),
                               self.actuator if self.mode == "realtime" else None, self.sim.k)

    @property
    def rejected(self) -> int:
        """Messages refused since the node started (``rejected_messages`` of the status)."""
        return self._reject.count

    def _advance(self) -> bool:
        """Advance one control period; False when the run ended."""
        try:
            self.sim.advance(*self._torques())
        except Exception as exc:  # the model refuses an invalid state: report, don't die
            self._finish(True, f"model failed: {exc}")
            return False
        if self.mode == "realtime" and self.actuator.on_fallback != self._fallback_published:
            # as it happens, not at the next 10 Hz status: a controller that fell behind
            # holds its torque integrator while its commands are released
            # (moto_brake_control.watchdog.ReleasedActuator)
            self._publish_status()
        if self.sim.done:
            self._finish(False, self.sim.end_reason())
            return False
        return True

    def _on_command(self, wheel: int, command: tuple) -> None:
        """``command``: a BrakeTorqueCommand as the flat tuple of :mod:`.wire`."""
        if not self.run.running or not self._expected[wheel]:
            return
        k = self.sim.k
        i_sample, i_torque, i_wheel = self._command_fields
        sample, torque = command[i_sample], command[i_torque]
        why = command_refusal(wheel, torque, command[i_wheel], sample, k)
        if why:
            self._reject(f"brake_torque/{WHEELS[wheel]}: {why}")
            return
        if self.mode == "realtime":
            self.commands[wheel] = torque
            self.actuator.command(wheel, sample)
            latency = self._sent_at.latency(sample, time.monotonic())
            if latency is not None:
                self.latency.add(latency)
            if self.cpu_latency is not None and \
                    not unanswered(self._expected, self.last_command_sample, k):
                self._in_flight(False)  # every expected controller answered this tick
            return
        if sample != k or self.answers.answered[wheel]:
            return  # an answer to an earlier sample that timed out: already handled
        self.commands[wheel] = torque
        self.latency.add(time.monotonic() - self._published_at)
        if self.answers.answer(wheel) and self._advance():
            self._next_sample()

    def _check_progress(self) -> None:
        if self.publish_setpoints:
            # a controller that joined (or came back) gets the span in force again
            for i, pub in enumerate(self.setpoint_pubs):
                self.spans.matched(i, pub.matches)
        self.rider.matched()
        if self.run.wants_start:
            step = self.run.look(self.waiting_for(), time.monotonic())
            if step.start:
                self.start()
            elif step.note:
                self.get_logger().info(step.note)  # a start that cannot happen says why
            return
        if not self.run.running or self.mode != "lockstep":
            return
        if self._held:
            self._next_sample()  # an observer may have been dropped meanwhile
            return
        if not self._expected[0] and not self._expected[1]:
            # open loop: no controller to wait for; run in slices so services stay responsive
            for _ in range(200):
                if not self._advance():
                    return
                self._next_sample()
                if self._held:
                    return
            return
        now = time.monotonic()
        opening = self.sim.k == 0
        if not self.answers.timed_out(now - self._published_at):
            if opening and self.opening.due(now, self._opening_matches()):
                self._send_opening_again()
            return
        silent, failed = self.answers.count_misses()
        for i in silent:
            self.get_logger().warning(
                f"{WHEELS[i]} controller did not answer sample {self.sim.k} within "
                f"{self.answer_timeout:g} s: " + ("sending it again" if opening else
                                                 f"holding {self.commands[i]:.1f} N m")
                + f" ({self.answers.misses[i]} misses)")
        if failed is not None:
            self._finish(True, f"{WHEELS[failed]} controller missed "
                         f"{self.answers.misses_in_row[failed]} samples in a row "
                         f"(max_misses = {self.max_misses})")
            return
        if opening:
            # sample 0 is never passed over (the start handshake): the next miss is
            # counted from now
            self._published_at = now
            self.opening.again(now)
            self._send_opening_again()
            return
        if self._advance():
            self._next_sample()

    def _next_sample(self) -> None:
        """Lockstep: publish the sample the model has advanced to, unless an observer is
        too far behind (then it goes out when that observer catches up or is dropped)."""
        held, dropped = self.observers.holds(self.sim.k, time.monotonic())
        for observer in dropped:
            self.get_logger().warning(
                f"observer {observer} reported no progress for {self.observer_timeout:g} s: "
                "the run goes on without waiting for it")
        self._held = held
        if not held:
            self._publish_sample()

    def _on_observer(self, msg: ObserverProgress) -> None:
        self.observers.report(msg.observer, msg.sample, time.monotonic())
        if self._held and self.run.running:
            self._next_sample()

    def wall_deadline(self) -> float | None:
        """Realtime: the monotonic time sample k+1 is due (the spin loop wakes us then)."""
        if self.mode != "realtime" or not self.run.running:
            return None
        return self.schedule.due(self.sim.k + 1)

    def on_wall_deadline(self) -> None:
        """Realtime: advance one period with the latest commands (:mod:`..pacing`: a late
        tick moves the schedule on, never the model through unpublished samples)."""
        if not self.run.running:
            return
        late = self.schedule.tick(time.monotonic(), self.sim.k)
        if late is None:
            return  # the timer fired early: this period is not over yet
        self.jitter.add(late)
        self.answers.count_late(self.last_command_sample, self.sim.k)
        if not self._advance():
            return
        self._in_flight(True)
        self._publish_sample()

    # ------------------------------------------------------------------ status
    def _in_flight(self, on: bool) -> None:
        """The ``cpu_dma_latency`` request on while a sample awaits its answers (none do
        in an open-loop run)."""
        if self.cpu_latency is None:
            return
        if on and any(self._expected):
            self.cpu_latency.request()
        else:
            self.cpu_latency.release()

    def close(self) -> None:
        if self.cpu_latency is not None:
            self.cpu_latency.close()

    def _finish(self, failed: bool, message: str) -> None:
        self._in_flight(False)
        self.run.end(failed, message)
        # the state after the last command (stop distance and time are read from it)
        truth = self._msgs[0]
        fill_truth(truth, self.sim.state, self.roads, stamp(self.sim.t), self.sim.k)
        self.truth_pub.publish(truth)
        log = self.get_logger().error if failed else self.get_logger().info
        log(f"run {self.run.name} at t = {self.sim.t:.3f} s (sample {self.sim.k}): "
            f"{message}")
        self._publish_status()
        ending = self.run.ending(self.sim.k, time.monotonic())
        if ending is not None and self.exit_request is not None:
            self.create_timer(0.05, lambda: self._leave_when_taken(ending), clock=self._steady)

    def _leave_when_taken(self, ending: Ending) -> None:
        """exit_on_finish: exit once the observers have the final sample
        (:class:`moto_brake_sim.run_state.Ending`)."""
        now = time.monotonic()
        taken, dropped = self.observers.caught_up(ending.final_sample, now)
        for observer in dropped:
            self.get_logger().warning(f"observer {observer} did not take the run's "
                                      f"end within {self.observer_timeout:g} s")
        if ending.may_leave(taken, now) and self.exit_request is not None:
            self.exit_request.request(ending.code)

    def status(self) -> SimulatorStatus:
        wall = None if self._started_wall is None else time.monotonic() - self._started_wall
        return status_message(lockstep=self.mode == "lockstep", state=self.state,
                              message=self.run.message, sim=self.sim, wall=wall,
                              answers=self.answers, schedule=self.schedule, jitter=self.jitter,
                              latency=self.latency, rejected=self.rejected,
                              actuator=self.actuator, observers=self.observers)

    def _publish_status(self) -> None:
        self._fallback_published = list(self.actuator.on_fallback)
        self.status_pub.publish(self.status())


def create_node(intra: IntraProcess | None = None, **kwargs) -> SimulatorNode:
    return SimulatorNode(intra, **kwargs)


def main(argv: list[str] | None = None) -> int:
    from moto_brake_sim.errors import ConfigError

    return run_nodes(lambda context: [create_node(context=context)], argv,
                     errors=(ConfigError, ValueError))


if __name__ == "__main__":
    sys.exit(main())
