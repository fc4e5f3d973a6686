"""The simulator's messages from the model's values: stamps, the per-sample sensor
messages, the set-points, the ground truth, the status.

The per-sample sensor messages go out as flat tuples (:mod:`moto_brake_ros.wire`: the
fields ``WHEEL_SPEEDS_FIELDS`` / ``VEHICLE_SPEED_FIELDS`` of their codecs, in that order);
the ground truth, published only while somebody listens, and the set-points are filled
into reused messages.
"""
from __future__ import annotations

from typing import Mapping

from builtin_interfaces.msg import Time

from moto_brake_msgs.msg import SimulatorStatus, SlipSetpoint, VehicleState
from moto_brake_ros.frames import BASE_FRAME
from moto_brake_ros.wire import HEADER_FIELDS

# the fields of the flat tuples the sample's sensor messages go out as (their codecs')
WHEEL_SPEEDS_FIELDS = HEADER_FIELDS + ("sample", "front", "rear", "front_valid", "rear_valid")
VEHICLE_SPEED_FIELDS = HEADER_FIELDS + ("sample", "speed", "valid")


def stamp(t: float) -> Time:
    """The header stamp of simulated time ``t`` [s] (nanoseconds rounded)."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def vehicle_speed_values(sec: int, nanosec: int, sample) -> tuple:
    """The VehicleSpeed of ``sample`` (a ``moto_brake_sim.simulation.SensorSample``) as the
    tuple of ``VEHICLE_SPEED_FIELDS``, stamped ``sec``, ``nanosec``."""
    return (sec, nanosec, BASE_FRAME, sample.k, sample.v, sample.valid_v)


def wheel_speeds_values(sec: int, nanosec: int, sample) -> tuple:
    """The WheelSpeeds of ``sample`` as the tuple of ``WHEEL_SPEEDS_FIELDS``."""
    return (sec, nanosec, BASE_FRAME, sample.k, sample.w_f, sample.w_r, sample.valid_f,
            sample.valid_r)


def fill_setpoint(msg: SlipSetpoint, span, at: Time) -> None:
    """Fill ``msg`` (its wheel and frame set once) with ``span`` (a
    ``moto_brake_sim.setpoint_spans.SetpointSpan``: the slip and the samples it holds for)."""
    msg.header.stamp = at
    msg.sample, msg.last_sample, msg.slip = span.sample, span.last_sample, span.slip


def fill_truth(msg: VehicleState, s, roads: Mapping, at: Time, k: int) -> None:
    """Fill ``msg`` with the model state ``s`` (a ``moto_brake_sim.model.VehicleState``)
    of sample ``k``; ``roads`` (name -> BurckhardtRoad) gives the front road's peak mu."""
    msg.header.stamp = at
    msg.sample = k
    msg.speed = s.v
    msg.distance = s.x
    msg.acceleration = s.a
    msg.wheel_speed_front = s.w_f
    msg.wheel_speed_rear = s.w_r
    msg.slip_front = s.slip_f
    msg.slip_rear = s.slip_r
    msg.force_x_front = s.Fx_f
    msg.force_x_rear = s.Fx_r
    msg.force_z_front = s.Fz_f
    msg.force_z_rear = s.Fz_r
    msg.torque_front = s.Tb_f
    msg.torque_rear = s.Tb_r
    msg.torque_command_front = s.T_cmd_f
    msg.torque_command_rear = s.T_cmd_r
    msg.pitch = s.pitch
    msg.pitch_rate = s.pitch_rate
    road = roads.get(s.road_f)
    msg.mu_peak = road.peak_mu if road is not None else float("nan")
    msg.road = s.road_f
    msg.front_locked = s.locked_f
    msg.rear_locked = s.locked_r
    msg.rear_lift = s.rear_lift
    msg.stopped = s.stopped


def status_message(*, lockstep: bool, state: int, message: str, sim, wall: float | None,
                   answers, schedule, jitter, latency, rejected: int, actuator,
                   observers) -> SimulatorStatus:
    """The `SimulatorStatus` of a run of ``sim`` (a `moto_brake_sim.simulation.Simulation`):
    ``wall`` [s] since the run started (None: not started), the pacing objects of
    :mod:`moto_brake_sim.pacing` (``answers``: misses, ``schedule``: slipped ticks,
    ``actuator``: fallbacks, ``observers``: samples held for them), the `RecentValues` of
    tick ``jitter`` and command ``latency``, and the refused messages so far."""
    st = SimulatorStatus()
    st.header.stamp = stamp(sim.t)
    st.header.frame_id = BASE_FRAME
    st.mode = SimulatorStatus.MODE_LOCKSTEP if lockstep else SimulatorStatus.MODE_REALTIME
    st.state = state
    st.scenario = sim.scenario.name
    st.sample = sim.k
    st.sim_time = sim.t
    if wall is not None:
        st.realtime_factor = sim.t / wall if wall > 0 else 0.0
    st.missed_front, st.missed_rear = answers.misses
    st.missed_ticks = schedule.slipped
    st.tick_jitter_p50, st.tick_jitter_p99 = jitter.percentiles(50, 99)
    st.latency_p50, st.latency_p99 = latency.percentiles(50, 99)
    st.message = message
    st.rejected_messages = rejected
    st.fallback = sum(bit for bit, on in zip(
        (SimulatorStatus.FALLBACK_FRONT, SimulatorStatus.FALLBACK_REAR),
        actuator.on_fallback) if on)
    st.fallback_front, st.fallback_rear = actuator.fallback_periods
    st.observer_holds = observers.held_samples
    return st
