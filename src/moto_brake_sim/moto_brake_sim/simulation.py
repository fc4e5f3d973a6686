"""Model + sensors + scenario behind the sample protocol of ``docs/ARCHITECTURE.md``.

Per control period ``k`` (``t_k = k dt``):

1. :meth:`Simulation.sample` - the :class:`SensorSample` of state x_k (idempotent: a
   second call for the same k returns the same object, so noise is drawn once);
2. the controllers map it to torque commands;
3. :meth:`Simulation.advance` holds them over ``[t_k, t_k + dt)`` and returns x_{k+1}.

Everything is deterministic (seeded noise, integer step counts, no wall clock), so a
lockstep ROS run and an offline loop give the same floats.
"""
from __future__ import annotations

import math

from typing import NamedTuple

from .model import MotorcycleModel, VehicleState
from .params import BurckhardtRoad, RoadProfile, VehicleParams, load_vehicle
from .scenario import Scenario, load_scenario
from .sensors import ImuModel, SensorModel


class SensorSample(NamedTuple):
    k: int
    t: float
    w_f: float
    w_r: float
    v: float
    valid_f: bool
    valid_r: bool
    valid_v: bool
    setpoint_f: float
    setpoint_r: float
    # IMU (sensors.ImuModel): body-x / body-z specific force [m/s^2], pitch rate [rad/s]
    ax: float = float("nan")
    pitch_rate: float = float("nan")
    valid_imu: bool = False
    az: float = float("nan")
    # the rider's brake demand [N m] at t_k (scenario `rider:`); NaN: no rider
    rider_f: float = float("nan")
    rider_r: float = float("nan")


class Simulation:
    """One run of a scenario. ``done`` once the vehicle stopped or ``t >= t_max``."""

    def __init__(self, scenario: Scenario | str, vehicle: VehicleParams | None = None,
                 roads: dict[str, BurckhardtRoad] | None = None):
        if not isinstance(scenario, Scenario):
            scenario = load_scenario(scenario, roads)
        elif roads is not None:
            scenario = scenario.with_roads(roads)
        self.scenario = scenario
        self.vehicle = vehicle if vehicle is not None else load_vehicle()
        self.dt = scenario.dt
        self.model = MotorcycleModel(self.vehicle, scenario.road_profile,
                                     physics_dt=scenario.physics_dt,
                                     load_transfer=scenario.load_transfer,
                                     relaxation=scenario.relaxation, drag=scenario.drag,
                                     v_stop=scenario.v_stop,
                                     cutout_speed=scenario.cutout_speed)
        self.sensors = SensorModel(scenario.sensors, dt=scenario.dt)
        self.imu = ImuModel(scenario.sensors.imu, seed=self.sensors.seed, dt=scenario.dt,
                            g=self.vehicle.g)
        self._start()      # the sensors and the IMU start in their reset state

    def reset(self) -> None:
        self.sensors.reset()
        self.imu.reset()
        self._start()

    def _start(self) -> None:
        if self.model.road_profile is not self.scenario.road_profile:
            self.model.road_profile = self.scenario.road_profile
        self._jumps = list(self.scenario.speed_jumps)
        self.model.reset(self.scenario.v0)
        self.k = 0
        self._sample: SensorSample | None = None
        # t_max counted in whole periods so `done` never depends on float accumulation
        self._k_max = int(round(self.scenario.t_max / self.dt))

    @property
    def t(self) -> float:
        return self.k * self.dt

    @property
    def state(self) -> VehicleState:
        return self.model.state

    @property
    def events(self):
        return self.model.events

    @property
    def done(self) -> bool:
        return self.model.stopped or self.k >= self._k_max

    def end_reason(self) -> str:
        """Why a run that is `done` ended: the vehicle stopped, or ``t_max``."""
        if self.state.stopped:
            return f"stopped (v <= {self.scenario.v_stop:g} m/s)"
        return f"t_max = {self.scenario.t_max:g} s reached"

    def samples_left(self) -> int:
        """Control periods until ``t_max`` (the run may stop earlier)."""
        return self._k_max - self.k

    def sample(self) -> SensorSample:
        """Measured signals of the current state and the set-points at ``t_k``."""
        s = self._sample
        if s is not None and s.k == self.k:
            return s
        t = self.t
        m = self.sensors.measure(self.model.state, t)
        imu = self.imu.measure(self.model.state, t)
        scen = self.scenario
        s = SensorSample(self.k, t, m.w_f, m.w_r, m.v, m.valid_f, m.valid_r, m.valid_v,
                         scen.setpoint_f(t), scen.setpoint_r(t), imu.ax, imu.q, imu.valid,
                         imu.az,
                         scen.rider_f(t) if scen.rider_f is not None else math.nan,
                         scen.rider_r(t) if scen.rider_r is not None else math.nan)
        self._sample = s
        return s

    def setpoint_last_sample(self, wheel: int, k: int | None = None) -> int:
        """Last sample index from ``k`` (default: the current sample) on whose set-point
        equals sample ``k``'s (wheel 0: front, 1: rear), at most the run's last sample:
        what a set-point message covers."""
        return self.profile_last_sample("setpoint", wheel, k)

    def profile_of(self, kind: str, wheel: int):
        """The scenario's ``kind`` profile (``setpoint`` or ``rider``) of ``wheel``; None:
        the scenario has none (a rider profile is optional)."""
        return getattr(self.scenario, f"{kind}_{'r' if wheel else 'f'}")

    def profile_last_sample(self, kind: str, wheel: int, k: int | None = None) -> int:
        """`setpoint_last_sample` for the ``kind`` profile (a wheel without one: the run's
        last sample)."""
        profile = self.profile_of(kind, wheel)
        k, dt = (self.k if k is None else k), self.dt
        change = profile.next_change(k * dt) if profile is not None else None
        if change is None:
            return self._k_max
        value = profile(k * dt)
        # the first sample at or after the breakpoint, found with the very expression
        # sample() evaluates (k * dt), so a float just below the breakpoint cannot slip by
        j = max(k + 1, int(change / dt) - 1)
        while profile(j * dt) == value:
            j += 1
        return min(j - 1, self._k_max)

    def advance(self, T_f: float, T_r: float) -> VehicleState:
        """Hold the torque commands for one control period; returns x_{k+1}."""
        if self.done:
            raise RuntimeError(f"scenario {self.scenario.name!r} is done at t = {self.t:.4f} s "
                               f"(stopped={self.model.stopped})")
        if self._sample is None or self._sample.k != self.k:
            self.sample()  # keep the sensor stream complete even if the caller skipped it
        state = self.model.advance(T_f, T_r, self.dt)
        self.k += 1
        if self._jumps and state.v < self._jumps[0][0]:
            state = self._speed_jump(state)
        return state

    def _speed_jump(self, state: VehicleState) -> VehicleState:
        """The speed fell below the next jump's threshold at this sample: its surface
        starts under the front wheel now (``Scenario.speed_jumps``)."""
        while self._jumps and state.v < self._jumps[0][0]:
            _, road = self._jumps.pop(0)
        x_front = state.x + self.vehicle.l_f
        kept = tuple(seg for seg in self.model.road_profile.segments if seg[0] < x_front)
        self.model.set_road_profile(RoadProfile(kept + ((x_front, road),)))
        return self.model.state

    def open_loop_command(self) -> tuple[float, float]:
        """The scenario's open-loop torques at ``t_k`` (0 where it has none)."""
        scen, t = self.scenario, self.t
        return (scen.torque_f(t) if scen.torque_f is not None else 0.0,
                scen.torque_r(t) if scen.torque_r is not None else 0.0)

    def run_open_loop(self) -> list[VehicleState]:
        """Run to the end with the scenario's torque profile; the states x_0 ... x_N."""
        states = [self.state]
        while not self.done:
            self.sample()
            states.append(self.advance(*self.open_loop_command()))
        return states
