"""slip_controller as a ROS citizen: parameters refused with reasons, live retuning,
fail-safe on NaN and on stale input, recovery when good samples return."""
import math

import pytest
from rcl_interfaces.srv import SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from moto_brake_ros.testing import spin_until, wait_for_publishers, wait_for_subscribers
from moto_brake_msgs.msg import (BrakeTorqueCommand, SlipControllerState, SlipSetpoint,
                                 VehicleSpeed, WheelSpeeds)
from moto_brake_control.nodes.slip_controller import StartupError, create_node
from moto_brake_ros.qos import control_qos

R_FRONT = 0.294


class Driver:
    """Publishes sensor samples to one controller and keeps what it answers."""

    def __init__(self, context, extra_params=()):
        self.node = Node("controller_driver", context=context)
        self.ctrl = create_node("front", context=context, parameter_overrides=[
            Parameter("config", value="fs_sosm"), Parameter("stale_timeout", value=0.05),
            Parameter("wheel_radius", value=R_FRONT), *extra_params])
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.ctrl)
        q = control_qos()
        self.ws = self.node.create_publisher(WheelSpeeds, "/moto/wheel_speeds", q)
        self.vs = self.node.create_publisher(VehicleSpeed, "/moto/vehicle_speed", q)
        self.sp = self.node.create_publisher(SlipSetpoint, "/moto/slip_setpoint/front", q)
        self.states, self.commands = [], []
        st = self.node.create_subscription(SlipControllerState, "/moto/controller_state/front",
                                           self.states.append, q)
        cmd = self.node.create_subscription(BrakeTorqueCommand, "/moto/brake_torque/front",
                                            self.commands.append, q)
        for pub in (self.ws, self.vs, self.sp):
            wait_for_subscribers(self.executor, pub)
        wait_for_publishers(self.executor, st)
        wait_for_publishers(self.executor, cmd)
        self.k = 0
        # Matched as seen from here is not matched both ways: warm up until an answer
        # comes back (each try is a new sample; the controller ignores repeats).
        for _ in range(40):
            try:
                self.send(timeout=0.5)
                break
            except TimeoutError:
                continue
        self.states.clear()
        self.commands.clear()

    def send(self, v=25.0, slip=0.08, setpoint=0.1, valid=True, wheel=None, timeout=5.0):
        k = self.k
        w = v * (1.0 - slip) / R_FRONT if wheel is None else wheel
        self.sp.publish(SlipSetpoint(sample=k, wheel=0, slip=setpoint))
        self.vs.publish(VehicleSpeed(sample=k, speed=v, valid=True))
        self.ws.publish(WheelSpeeds(sample=k, front=w, rear=w, front_valid=valid,
                                    rear_valid=True))
        self.k += 1
        n = len(self.states)
        # the answer to k (the watchdog may report stale input in between: not an answer)
        def answers():
            return [m for m in self.states[n:]
                    if m.sample == k and not m.fault_flags & m.FAULT_STALE]
        spin_until(self.executor, lambda: bool(answers()), timeout, f"the answer to {k}")
        return answers()[0]

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.ctrl.destroy_node()
        self.node.destroy_node()


@pytest.fixture
def driver(rclpy_context):
    d = Driver(rclpy_context)
    yield d
    d.close()


def remote_set(driver, name, value):
    client = driver.node.create_client(SetParameters, "/moto/slip_controller_front/set_parameters")
    spin_until(driver.executor, client.service_is_ready, 10, "the parameter service")
    future = client.call_async(SetParameters.Request(
        parameters=[Parameter(name, value=value).to_parameter_msg()]))
    spin_until(driver.executor, future.done, 10, "set_parameters")
    return future.result().results[0]


def test_a_gain_that_breaks_its_rule_is_refused_with_the_field_and_rule(driver):
    # (a gain the design theory cannot certify is not refused: design.certify reports it)
    before = list(driver.ctrl.get_parameter("V").value)
    result = remote_set(driver, "V", [0.0] * len(before))
    assert not result.successful
    assert "V[0] = 0.0 must be in (0, 1e+07]" in result.reason
    assert list(driver.ctrl.get_parameter("V").value) == before


def test_a_valid_change_takes_effect_at_the_next_sample(driver):
    first = driver.send()
    gains = list(driver.ctrl.get_parameter("V").value)
    region = first.region
    assert first.gain == pytest.approx(gains[region])
    new = [g * 1.5 for g in gains]
    result = remote_set(driver, "V", new)
    assert result.successful, result.reason
    nxt = driver.send()
    assert nxt.region == region and nxt.gain == pytest.approx(new[region])


def test_read_only_parameters_cannot_change(driver):
    result = remote_set(driver, "wheel", "rear")
    assert not result.successful


def test_nan_input_triggers_the_fail_safe_and_clears(driver):
    for _ in range(20):
        good = driver.send()
    assert good.mode == BrakeTorqueCommand.MODE_ACTIVE and good.fault_flags & good.FAULT_NAN == 0
    bad = driver.send(wheel=math.nan)
    assert bad.mode == BrakeTorqueCommand.MODE_FAILSAFE and bad.fault_flags & bad.FAULT_NAN
    assert bad.torque == pytest.approx(good.torque, rel=0.05)  # held, not dropped
    again = driver.send()
    assert again.mode == BrakeTorqueCommand.MODE_ACTIVE and again.fault_flags & again.FAULT_NAN == 0


def test_invalid_sensor_flag_triggers_the_fail_safe(driver):
    for _ in range(5):
        driver.send()
    bad = driver.send(valid=False)
    assert bad.mode == BrakeTorqueCommand.MODE_FAILSAFE and bad.fault_flags & bad.FAULT_INVALID


def test_stale_input_trips_the_watchdog_then_recovers(driver):
    for _ in range(20):
        good = driver.send()
    n = len(driver.states)
    # no samples: within a few stale timeouts the watchdog answers on its own
    spin_until(driver.executor, lambda: any(s.fault_flags & s.FAULT_STALE
                                            for s in driver.states[n:]), 5, "the watchdog")
    stale = [s for s in driver.states[n:] if s.fault_flags & s.FAULT_STALE][-1]
    assert stale.mode == BrakeTorqueCommand.MODE_FAILSAFE and stale.sample == good.sample
    back = driver.send()
    assert back.mode == BrakeTorqueCommand.MODE_ACTIVE and not back.fault_flags & back.FAULT_STALE


def test_a_modulation_outside_the_law_is_refused_at_startup(rclpy_context):
    with pytest.raises(StartupError, match=r"alpha_star\[1\] = 1.5 must be in \(0, 1\]"):
        create_node("front", context=rclpy_context, parameter_overrides=[
            Parameter("config", value="fs_sosm"), Parameter("wheel_radius", value=R_FRONT),
            Parameter("alpha_star", value=[0.3, 1.5, 0.2, 0.1])])


def test_rider_demand_topic_bounds_the_torque(driver):
    from std_msgs.msg import Float64
    pub = driver.node.create_publisher(Float64, "/moto/rider_demand/front", control_qos())
    wait_for_subscribers(driver.executor, pub)
    pub.publish(Float64(data=150.0))
    spin_until(driver.executor, lambda: driver.ctrl.rider == 150.0, 5, "the rider's demand")
    # slip below the set-point: without the demand the torque would ramp to T_max
    for _ in range(200):
        state = driver.send(slip=0.02)
        assert state.torque <= 150.0
    assert state.torque == pytest.approx(150.0)
    pub.publish(Float64(data=-1.0))          # no rider any more
    spin_until(driver.executor, lambda: math.isnan(driver.ctrl.rider), 5, "no rider")


def test_an_external_rider_beats_the_scenario_demand_while_it_sends_one(driver):
    """The scenario's demand (a RiderDemand span, the latest without sync_rider) bounds the
    torque; an external rider_demand takes over while it carries a demand and hands back
    with a negative one."""
    from std_msgs.msg import Float64

    from moto_brake_msgs.msg import RiderDemand
    scenario = driver.node.create_publisher(RiderDemand, "/moto/rider_profile/front",
                                            control_qos())
    external = driver.node.create_publisher(Float64, "/moto/rider_demand/front", control_qos())
    wait_for_subscribers(driver.executor, scenario)
    wait_for_subscribers(driver.executor, external)
    scenario.publish(RiderDemand(sample=driver.k, last_sample=10**6, wheel=0, torque=400.0))
    spin_until(driver.executor, lambda: driver.ctrl.sync.latest_rider == 400.0, 5,
               "the scenario's demand")
    for _ in range(300):     # slip below the set-point: the torque ramps up to the demand
        state = driver.send(slip=0.02)
        assert state.torque <= 400.0
    assert state.torque == pytest.approx(400.0)
    external.publish(Float64(data=150.0))
    spin_until(driver.executor, lambda: driver.ctrl.rider == 150.0, 5, "the external rider")
    assert driver.send(slip=0.02).torque == pytest.approx(150.0)
    external.publish(Float64(data=-1.0))     # the external rider lets go
    spin_until(driver.executor, lambda: math.isnan(driver.ctrl.rider), 5, "no external rider")
    assert 150.0 < driver.send(slip=0.02).torque <= 400.0


def _spy_publications(ctrl):
    """Every (sample, torque, mode, extra flags) the node publishes from now on."""
    published, publish = [], ctrl._publish

    def spy(sample, stamp_ns, out, extra_flags, node_flags=0):
        published.append((sample, out.torque, out.mode, extra_flags))
        return publish(sample, stamp_ns, out, extra_flags, node_flags)

    ctrl._publish = spy
    return published


def test_after_a_stop_the_controller_is_silent_until_the_next_sample(driver):
    """The run ended (the law handed back below cutout_speed, then no samples): no more
    commands or states, however long nobody sends."""
    for _ in range(5):
        driver.send()
    stopped = driver.send(v=1.0)
    assert stopped.mode == BrakeTorqueCommand.MODE_CUTOUT
    published = _spy_publications(driver.ctrl)
    spin_until(driver.executor, lambda: driver.ctrl._last_input is None, 5,
               "the watchdog to see the input stale")
    for _ in range(3):
        driver.ctrl._watchdog()
    assert published == []
    assert driver.send().mode == BrakeTorqueCommand.MODE_ACTIVE  # the next run wakes it


def test_a_stale_run_ramps_down_then_goes_silent(driver):
    for _ in range(20):
        good = driver.send()
    assert good.torque > 0.0
    published = _spy_publications(driver.ctrl)
    spin_until(driver.executor, lambda: driver.ctrl._last_input is None, 10,
               "the fail-safe ramp to end")
    assert published and all(flags & SlipControllerState.FAULT_STALE
                             for _, _, _, flags in published)
    assert published[-1][1] == 0.0 and published[-1][2] == BrakeTorqueCommand.MODE_FAILSAFE
    n = len(published)
    for _ in range(3):
        driver.ctrl._watchdog()
    assert len(published) == n


def _backlog_torques(driver, monkeypatch, mode, samples=300):
    """The simulator's status says ``mode``; then ``samples`` samples of a free-rolling wheel
    (slip 0, below the set-point: the law ramps its torque up) answered all at one instant of
    the steady clock, as a controller resumed after a stop works off its queue. The states'
    (torque, FAULT_LATE) per sample."""
    from types import SimpleNamespace

    from moto_brake_msgs.msg import SimulatorStatus
    from moto_brake_control.nodes import slip_controller
    from moto_brake_ros.qos import status_qos

    status = driver.node.create_publisher(SimulatorStatus, "/moto/status", status_qos())
    status.publish(SimulatorStatus(mode=mode, state=SimulatorStatus.STATE_RUNNING))
    realtime = mode == SimulatorStatus.MODE_REALTIME
    spin_until(driver.executor, lambda: driver.ctrl._realtime == realtime
               and driver.ctrl.watchdog.lockstep != realtime, 5, "the status")
    now = SimpleNamespace(monotonic_ns=lambda: 5_000_000_000)
    monkeypatch.setattr(slip_controller, "time", now)
    states = [driver.send(slip=0.0) for _ in range(samples)]
    return [(s.torque, bool(s.fault_flags & SlipControllerState.FAULT_LATE)) for s in states]


def test_a_backlog_worked_off_in_realtime_does_not_wind_the_torque_up(driver, monkeypatch):
    """Answered 300 samples late at most, each later than the actuator's 20 ms: the
    actuator released them all, and the law's integrator is cut to that release for every
    20 ms of the backlog instead of ramping on slips the released wheel made."""
    from moto_brake_msgs.msg import SimulatorStatus

    got = _backlog_torques(driver, monkeypatch, SimulatorStatus.MODE_REALTIME)
    cut = [k for k, (_, late) in enumerate(got) if late]
    # every 20 ms of backlog (21 samples; 20 where k dt rounds past the timeout)
    assert cut[0] == 21 and all(b - a in (20, 21) for a, b in zip(cut, cut[1:])), cut
    assert len(cut) >= 300 // 21
    highest = max(torque for torque, _ in got)
    assert highest <= max(torque for torque, _ in got[:21]) + 1e-9


def test_the_same_backlog_in_lockstep_is_answered_as_offline(driver, monkeypatch):
    """Lockstep has no command timeout: the same samples ramp the torque as the offline
    loop does (no cut, no flag), far above what the realtime backlog kept."""
    from moto_brake_msgs.msg import SimulatorStatus

    got = _backlog_torques(driver, monkeypatch, SimulatorStatus.MODE_LOCKSTEP)
    assert not any(late for _, late in got)
    assert got[-1][0] > 5.0 * max(torque for torque, _ in got[:21])


def test_a_status_that_says_the_actuator_releases_holds_the_integrator(driver, monkeypatch):
    """Answers that keep the samples' pace by the steady clock (nothing proves them late)
    while the simulator's status says the actuator releases the front's commands, as it
    does for a controller a steady 30 ms behind: the law's torque stops ramping, held at its
    torque before the answers the actuator had not had, each state flagged FAULT_LATE,
    until a status says the commands are applied again."""
    import itertools
    from types import SimpleNamespace

    from moto_brake_msgs.msg import SimulatorStatus
    from moto_brake_control.nodes import slip_controller
    from moto_brake_ros.qos import status_qos

    ticks = itertools.count()
    monkeypatch.setattr(slip_controller, "time", SimpleNamespace(
        monotonic_ns=lambda: 5_000_000_000 + next(ticks) * 1_000_000))
    status = driver.node.create_publisher(SimulatorStatus, "/moto/status", status_qos())

    def say(fallback: int, sample: int) -> None:
        status.publish(SimulatorStatus(mode=SimulatorStatus.MODE_REALTIME,
                                       state=SimulatorStatus.STATE_RUNNING,
                                       sample=sample, fallback=fallback))
        spin_until(driver.executor, lambda: driver.ctrl._realtime and (
            driver.ctrl._released.hold is not None) == bool(fallback), 5, "the status")

    say(0, 0)
    ramp = [driver.send(slip=0.0) for _ in range(60)]
    assert not any(s.fault_flags & SlipControllerState.FAULT_LATE for s in ramp)
    assert ramp[-1].torque > ramp[30].torque > 0.0
    say(SimulatorStatus.FALLBACK_FRONT, 60)   # nothing answering sample 40 on had come
    held = [driver.send(slip=0.0) for _ in range(100)]
    assert all(s.fault_flags & SlipControllerState.FAULT_LATE for s in held)
    assert max(s.torque for s in held) <= ramp[40].torque + 1e-9
    say(0, 160)
    again = [driver.send(slip=0.0) for _ in range(30)]
    assert not any(s.fault_flags & SlipControllerState.FAULT_LATE for s in again)
    assert again[-1].torque > held[-1].torque
