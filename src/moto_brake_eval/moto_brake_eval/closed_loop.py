"""Offline closed loop: Simulation + two SlipControllers, the sample protocol of ARCHITECTURE.md.

Per control sample k: ``sample = sim.sample()`` (sensors of x_k) -> ``front.step``,
``rear.step`` -> ``sim.advance(u_f, u_r)`` (commands held over [t_k, t_k + dt)).
The ground truth recorded for sample k is the state x_k the sample was taken from.

`run_offline` runs that loop as one compiled function (``loop_kernel.closed_loop``) on the
arrays of the very objects the stepwise loop (``compiled=False``, what a lockstep ROS
graph does one message at a time) would use; both give the same floats.

`RunRecord` is a plain dataclass of per-sample columns (lists while running, numpy
arrays after `finish`) so that a bag reader can build the same record from the
recorded messages and hand it to `moto_brake_eval.metrics.evaluate`.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

COLUMNS = (
    "t", "k", "v", "x", "a",
    "slip_f", "slip_r",                      # ground-truth slip
    "slip_meas_f", "slip_meas_r",            # slip the controllers computed
    "setpoint_f", "setpoint_r",
    "s_f", "s_r", "s_dot_f", "s_dot_r",      # controller's s and Levant ds/dt estimate
    "torque_cmd_f", "torque_cmd_r",          # command u_k
    "torque_f", "torque_r",                  # applied (actuator) torque at t_k
    "mode_f", "mode_r", "phase_f", "phase_r", "region_f", "region_r",
    "locked_f", "locked_r", "rear_lift",
    "z_max_f", "z_max_r", "alpha_f", "alpha_r", "V_f", "V_r",
    "pitch",                                 # body pitch [rad], nose down +
    "mu_peak",                               # peak friction of the road under the front wheel
    # estimation (NaN / 0 where the run has none): estimated speed, friction estimate
    # (measured mu, fitted peak and target slip), mu jump declared, set-point policy phase
    "v_hat", "mu_hat_f", "mu_hat_r", "peak_hat_f", "peak_hat_r", "target_f", "target_r",
    "jump_f", "jump_r", "policy_f", "policy_r",
)


@dataclass
class RunRecord:
    """One run, one row per control sample (columns in `COLUMNS`) plus run metadata."""
    scenario: str = ""
    controller: str = ""
    dt: float = 1e-3
    cutout_speed: float = 3.0
    wall_time_s: float = float("nan")
    stopped: bool = False
    t: list = field(default_factory=list)
    k: list = field(default_factory=list)
    v: list = field(default_factory=list)
    x: list = field(default_factory=list)
    a: list = field(default_factory=list)
    slip_f: list = field(default_factory=list)
    slip_r: list = field(default_factory=list)
    slip_meas_f: list = field(default_factory=list)
    slip_meas_r: list = field(default_factory=list)
    setpoint_f: list = field(default_factory=list)
    setpoint_r: list = field(default_factory=list)
    s_f: list = field(default_factory=list)
    s_r: list = field(default_factory=list)
    s_dot_f: list = field(default_factory=list)
    s_dot_r: list = field(default_factory=list)
    torque_cmd_f: list = field(default_factory=list)
    torque_cmd_r: list = field(default_factory=list)
    torque_f: list = field(default_factory=list)
    torque_r: list = field(default_factory=list)
    mode_f: list = field(default_factory=list)
    mode_r: list = field(default_factory=list)
    phase_f: list = field(default_factory=list)
    phase_r: list = field(default_factory=list)
    region_f: list = field(default_factory=list)
    region_r: list = field(default_factory=list)
    locked_f: list = field(default_factory=list)
    locked_r: list = field(default_factory=list)
    rear_lift: list = field(default_factory=list)
    pitch: list = field(default_factory=list)
    mu_peak: list = field(default_factory=list)
    z_max_f: list = field(default_factory=list)
    z_max_r: list = field(default_factory=list)
    alpha_f: list = field(default_factory=list)
    alpha_r: list = field(default_factory=list)
    V_f: list = field(default_factory=list)
    V_r: list = field(default_factory=list)
    # the vehicle's geometry, for the physical limit and the pitch-over angle (metrics);
    # NaN: unknown (metrics then take the default vehicle)
    g: float = float("nan")
    l_f: float = float("nan")
    h: float = float("nan")
    v_hat: list = field(default_factory=list)
    mu_hat_f: list = field(default_factory=list)
    mu_hat_r: list = field(default_factory=list)
    peak_hat_f: list = field(default_factory=list)
    peak_hat_r: list = field(default_factory=list)
    target_f: list = field(default_factory=list)
    target_r: list = field(default_factory=list)
    jump_f: list = field(default_factory=list)
    jump_r: list = field(default_factory=list)
    policy_f: list = field(default_factory=list)
    policy_r: list = field(default_factory=list)
    speed_source: str = "measured"
    # final ground truth (the state after the last command), for stop distance / time
    t_end: float = float("nan")
    x_end: float = float("nan")
    v_end: float = float("nan")
    # the road profile the run ended on, speed-triggered jumps placed where the simulator
    # put them (`estimation_metrics.jump_delays` against ground truth); None: not known
    # (a record rebuilt from a bag)
    road_profile: object = None

    def finish(self) -> "RunRecord":
        """Turn the columns into numpy arrays (idempotent)."""
        for name in COLUMNS:
            setattr(self, name, np.asarray(getattr(self, name)))
        return self

    def __len__(self) -> int:
        return len(self.t)

    def columns(self) -> dict:
        return {name: getattr(self, name) for name in COLUMNS}

    @classmethod
    def from_columns(cls, columns: dict, **meta) -> "RunRecord":
        """Build from a mapping of column arrays (e.g. decoded from a bag); missing -> NaN."""
        n = len(columns["t"])
        rec = cls(**meta)
        for name in COLUMNS:
            setattr(rec, name, np.asarray(columns.get(name, np.full(n, np.nan))))
        return rec


def make_controllers(controller_config, vehicle, dt: float, validate: bool = True):
    """Both wheels' controllers (`moto_brake_control.factory.make_controller`)."""
    from moto_brake_control.factory import make_controller
    front = make_controller(controller_config, "front", dt, vehicle.r_f, validate=validate)
    rear = make_controller(controller_config, "rear", dt, vehicle.r_r, validate=validate)
    return front, rear


def _resolve(scenario, controller_config):
    from moto_brake_control.config import ControllerConfig, load_controller_config
    if isinstance(scenario, str):
        from moto_brake_sim.scenario import load_scenario
        scenario = load_scenario(scenario)
    if not isinstance(controller_config, ControllerConfig):
        controller_config = load_controller_config(controller_config)
    return scenario, controller_config


def road_peaks(scenario) -> dict:
    """``{road name: peak mu}`` of every surface the scenario can put under a wheel."""
    roads = [r for _, r in scenario.road_profile.segments]
    roads += [r for _, r in getattr(scenario, "speed_jumps", ())]
    return {r.name: r.peak_mu for r in roads}


def run_offline(scenario, controller_config, vehicle=None, roads=None, validate: bool = True,
                t_max: float | None = None, compiled: bool = True,
                model_vehicle=None) -> RunRecord:
    """Run `scenario` (object or name) closed loop with `controller_config` (object, name or path).

    Steps 1-2-3 of the sample protocol until ``sim.done`` (stopped or the scenario's
    t_max; `t_max` here can shorten it). ``compiled``: the whole loop as one compiled
    function (default); ``False``: sample by sample through the objects' methods.
    With the scenario's ``speed_source: estimated`` or a controller config with an
    ``estimation`` block, the estimators of `moto_brake_control.estimation` run between
    1 and 2 (compiled in the loop; ``compiled=False``: `_run_estimated`, sample by
    sample); their vehicle model is `model_vehicle` (default: the nominal vehicle file),
    not the simulated `vehicle`.
    """
    from moto_brake_control.config import ControllerConfig, check_period, config_label
    from moto_brake_control.factory import compiled_law
    from moto_brake_sim.simulation import Simulation
    scenario, cfg = _resolve(scenario, controller_config)
    label = config_label(None if isinstance(controller_config, ControllerConfig)
                         else controller_config, cfg)
    dt = float(scenario.dt)
    if validate:
        check_period(cfg, dt, source=f"scenario {getattr(scenario, 'name', '')}")
        check_stated_bounds(cfg, f"controller {cfg.controller}")
    sim = Simulation(scenario, vehicle=vehicle, roads=roads)
    front, rear = make_controllers(cfg, sim.vehicle, dt, validate)
    rec = RunRecord(scenario=str(getattr(scenario, "name", "")), controller=label,
                    dt=dt, cutout_speed=cfg.cutout_speed, g=sim.vehicle.g,
                    l_f=sim.vehicle.l_f, h=sim.vehicle.h)
    stop_time = math.inf if t_max is None else t_max - 0.5 * dt
    estimating = (getattr(scenario, "speed_source", "measured") == "estimated"
                  or cfg.estimation is not None)
    est = _make_estimators(sim, cfg, rec, model_vehicle) if estimating else None
    # the compiled loop runs the S-SOSM laws; the baselines go sample by sample
    if compiled and compiled_law(cfg):
        _run_compiled(sim, front, rear, stop_time, rec, est, cfg.cutout_speed)
    elif est is not None:
        _run_estimated(sim, cfg, front, rear, rec, stop_time, est)
    else:
        _run_stepwise(sim, front, rear, stop_time, rec)
    end = sim.state
    rec.t_end, rec.x_end, rec.v_end = end.t, end.x, end.v
    rec.stopped = bool(end.stopped)
    rec.road_profile = sim.model.road_profile
    return rec.finish()


_ESTIMATION_COLUMNS = COLUMNS[COLUMNS.index("v_hat"):]


def _no_estimation(rec: RunRecord, n: int) -> None:
    """The estimation columns of a run without estimators: NaN, or 0 for the flags."""
    for name in _ESTIMATION_COLUMNS:
        fill = 0 if name.startswith(("jump", "policy")) else math.nan
        setattr(rec, name, np.full(n, fill))


def _run_stepwise(sim, front, rear, stop_time: float, rec: RunRecord) -> None:
    peak_mu = road_peaks(sim.scenario)
    cols = {name: getattr(rec, name) for name in COLUMNS}
    ap = {name: col.append for name, col in cols.items()}
    wall0 = time.perf_counter()
    step_f, step_r, advance, sample = front.step, rear.step, sim.advance, sim.sample
    while not sim.done:
        smp = sample()
        if smp.t > stop_time:
            break
        st = sim.state
        of = step_f(smp.w_f, smp.v, smp.setpoint_f, smp.valid_f and smp.valid_v, smp.rider_f)
        orr = step_r(smp.w_r, smp.v, smp.setpoint_r, smp.valid_r and smp.valid_v, smp.rider_r)
        advance(of.torque, orr.torque)
        _append_sample(ap, smp, st, of, orr, smp.setpoint_f, smp.setpoint_r, peak_mu)
    rec.wall_time_s = time.perf_counter() - wall0
    _no_estimation(rec, len(rec.t))


def _append_sample(ap, smp, st, of, orr, setpoint_f: float, setpoint_r: float,
                   peak_mu: dict) -> None:
    """One row of the columns before ``v_hat``: truth x_k, the sample, both answers."""
    ap["t"](smp.t); ap["k"](smp.k); ap["v"](st.v); ap["x"](st.x); ap["a"](st.a)
    ap["slip_f"](st.slip_f); ap["slip_r"](st.slip_r)
    ap["slip_meas_f"](of.slip); ap["slip_meas_r"](orr.slip)
    ap["setpoint_f"](setpoint_f); ap["setpoint_r"](setpoint_r)
    ap["s_f"](of.s); ap["s_r"](orr.s); ap["s_dot_f"](of.s_dot_hat); ap["s_dot_r"](orr.s_dot_hat)
    ap["torque_cmd_f"](of.torque); ap["torque_cmd_r"](orr.torque)
    ap["torque_f"](st.Tb_f); ap["torque_r"](st.Tb_r)
    ap["mode_f"](of.mode); ap["mode_r"](orr.mode)
    ap["phase_f"](of.phase); ap["phase_r"](orr.phase)
    ap["region_f"](of.region); ap["region_r"](orr.region)
    ap["locked_f"](st.locked_f); ap["locked_r"](st.locked_r); ap["rear_lift"](st.rear_lift)
    ap["z_max_f"](of.z_max); ap["z_max_r"](orr.z_max)
    ap["alpha_f"](of.alpha); ap["alpha_r"](orr.alpha)
    ap["V_f"](of.V); ap["V_r"](orr.V)
    ap["pitch"](st.pitch); ap["mu_peak"](peak_mu[st.road_f])


NOISE_CHUNK = 4096     # samples of the compiled loop's first call (then doubling)
_INT_COLUMNS = ("k", "mode_f", "mode_r", "phase_f", "phase_r", "region_f", "region_r",
                "policy_f", "policy_r")
_BOOL_COLUMNS = ("locked_f", "locked_r", "rear_lift", "jump_f", "jump_r")


def _run_compiled(sim, front, rear, stop_time: float, rec: RunRecord, est=None,
                  v_cut: float = 0.0) -> None:
    """The loop of `_run_stepwise` (``est`` None) or of `_run_estimated` (``est`` from
    `_make_estimators`) as ``loop_kernel.closed_loop`` on the objects' arrays (left in
    their final state, so ``sim.state`` is the end of the run afterwards)."""
    from moto_brake_sim.errors import ModelError
    from moto_brake_sim.kernel import STEPS, STOPPED
    from .loop_kernel import (EST_ESTIMATED_SPEED, EST_MEASURED_SPEED, EST_NONE, N_COLUMNS,
                              N_COLUMNS_EST, STATUS_OK, loop_module, no_estimation, no_guard)
    model, sens, scen = sim.model, sim.sensors, sim.scenario
    if sim.k != 0:
        raise RuntimeError("the compiled loop runs a simulation from its start")
    n_sub = model.steps_for(sim.dt)
    model.prepare(n_sub)
    k_left = sim.samples_left()
    n_cols = N_COLUMNS if est is None else N_COLUMNS_EST
    rows = np.empty((n_cols, k_left))     # a column per row: contiguous columns
    if est is None:
        mode = EST_NONE
        imu, speed, wheel_f, wheel_r = no_estimation()
        guard = no_guard()
    else:
        speed_est, wf, wr, estimated, _, lift_guard = est
        guard = (lift_guard.gp, lift_guard.gs)
        mode = EST_ESTIMATED_SPEED if estimated else EST_MEASURED_SPEED
        imu_arrays = sim.imu._arrays
        speed = (speed_est.sp, speed_est.ss)
        wheel_f, wheel_r = wf.arrays(), wr.arrays()
    loop = loop_module(model.kernel).closed_loop
    # speed jumps: their roads appended to the profile from the start (at inf)
    jumps = list(sim._jumps)
    n_seg = len(model.road_profile.segments)
    roads = [road for _, road in jumps]
    P, starts = model._P, model._starts
    if jumps:
        from types import SimpleNamespace

        from moto_brake_sim.kernel import param_table
        full = SimpleNamespace(segments=list(model.road_profile.segments) +
                               [(math.inf, road) for road in roads])
        P = param_table(model.vehicle, full, model.relaxation, model.drag, model.v_eps,
                        model.v_stop, model.cutout_speed)
        starts = np.concatenate([model._starts, np.full(len(jumps), math.inf)])
    jumps_v = np.array([v for v, _ in jumps], dtype=float)
    jst = np.zeros(1, dtype=np.int64)
    spf_t, spf_v = scen.setpoint_f.arrays()
    spr_t, spr_v = scen.setpoint_r.arrays()
    none = np.zeros(0)
    rider = (*(scen.rider_f.arrays() if scen.rider_f is not None else (none, none)),
             *(scen.rider_r.arrays() if scen.rider_r is not None else (none, none)))
    veh = sim.vehicle
    tprev = np.zeros(2)
    wall0 = time.perf_counter()
    # in chunks of samples, each with the noise it draws: a run that stops early (a
    # campaign's t_max covers its slowest road) draws no noise for the samples it never
    # takes; the same draws in the same order as one table (or the stepwise run)
    n, chunk = 0, NOISE_CHUNK
    while True:
        k_stop = min(k_left, n + chunk)
        noise = sens.noise_table(k_stop - n)
        if est is not None:
            imu = (*imu_arrays, sim.imu.noise_table(k_stop - n))
        n, status = loop(n, k_stop, stop_time, sim.dt, n_sub, model.physics_dt, model._eh,
                         model._e1, veh.T_max_f, veh.T_max_r, model._dbuf, model._y,
                         model._ist, model._ev, P, starts, veh.wheelbase, *sens._arrays,
                         noise, spf_t, spf_v, spr_t, spr_v, front.cp, front.cs, rear.cp,
                         rear.cs, rows, mode, float(v_cut), veh.l_r, veh.l_f, imu, speed,
                         wheel_f, wheel_r, jumps_v, n_seg, jst, guard, rider, tprev)
        if status != STATUS_OK or n < k_stop or k_stop == k_left or model._ist[STOPPED]:
            break
        chunk *= 2
    rec.wall_time_s = time.perf_counter() - wall0
    sim.k += n
    rows = rows[:, :n]
    # the compiled loop writes the front wheel's segment of the profile with every jump
    segments = list(model.road_profile.segments) + [(math.inf, road) for road in roads]
    done = int(jst[0])
    if done:
        # the profile the stepwise run ends on: the segments that kept some length
        x_front = float(starts[n_seg + done - 1])
        from moto_brake_sim.params import RoadProfile
        kept = tuple(seg for seg in model.road_profile.segments if seg[0] < x_front)
        model.set_road_profile(RoadProfile(kept + ((x_front, roads[done - 1]),)))
        del sim._jumps[:done]
    if n:
        model.refresh(rows[COLUMNS.index("torque_cmd_f"), -1],
                      rows[COLUMNS.index("torque_cmd_r"), -1])
    for j, name in enumerate(COLUMNS[:n_cols]):
        col = rows[j]
        if name in _INT_COLUMNS:
            col = col.astype(np.int64)
        elif name in _BOOL_COLUMNS:
            col = col != 0.0
        setattr(rec, name, col)
    # one peak per segment, looked up per sample
    peaks = np.array([road.peak_mu for _, road in segments])
    rec.mu_peak = peaks[np.asarray(rec.mu_peak).astype(np.int64)]  # type: ignore[assignment]
    if est is None:
        _no_estimation(rec, n)
    if status != STATUS_OK:
        t = int(model._ist[STEPS]) * model.physics_dt
        what = "brake command not finite" if status == 1 else "state is not finite"
        raise ModelError(what, t, model.state.as_dict())


_NOMINAL: dict = {}


def nominal_vehicle():
    """The vehicle file ``config/vehicle.yaml`` (the estimators' model), read once per
    process until the file changes (``VehicleParams`` is immutable)."""
    from moto_brake_sim.params import load_vehicle
    from moto_brake_sim.paths import config_file
    path = config_file("vehicle.yaml")
    key = (str(path), path.stat().st_mtime_ns)
    vehicle = _NOMINAL.get(key)
    if vehicle is None:
        vehicle = _NOMINAL.setdefault(key, load_vehicle(path))
    return vehicle


def check_stated_bounds(cfg, source: str = "") -> None:
    """Refuse `cfg` if the bounds G1, G2, F it states contradict the design model (the
    nominal vehicle file and roads.yaml) over its design envelope
    (`moto_brake_control.design.stated_bound_violations`); a file stating none uses the
    model's, so there is nothing to compute."""
    from moto_brake_control import design
    from moto_brake_sim.params import load_roads
    if any(w.G1 or w.G2 or w.F for w in (cfg.front, cfg.rear)):
        design.check_stated_bounds(nominal_vehicle(), load_roads(), cfg, source)


def _make_estimators(sim, cfg, rec: RunRecord, model_vehicle) -> tuple:
    """``(speed estimator, front and rear WheelEstimation, estimated speed?, the
    estimators' vehicle, the front wheel's LiftGuard)`` of a run."""
    from moto_brake_control.estimation import WheelEstimation, make_speed_estimator
    from moto_brake_control.lift_guard import LiftGuard
    if model_vehicle is None:
        model_vehicle = nominal_vehicle()
    dt = rec.dt
    est_cfg = cfg.estimation
    estimated = getattr(sim.scenario, "speed_source", "measured") == "estimated"
    rec.speed_source = "estimated" if estimated else "measured"
    speed = make_speed_estimator(est_cfg, model_vehicle, dt)
    wheel_f = WheelEstimation(est_cfg, "front", model_vehicle, dt, cfg.cutout_speed)
    wheel_r = WheelEstimation(est_cfg, "rear", model_vehicle, dt, cfg.cutout_speed)
    # rear-lift protection acts on the front brake only
    guard = LiftGuard(est_cfg, model_vehicle, dt, float(cfg.front.T_max))
    return speed, wheel_f, wheel_r, estimated, model_vehicle, guard


def _run_estimated(sim, cfg, front, rear, rec: RunRecord, stop_time: float, est) -> None:
    """The loop of `run_offline` with the estimators of `moto_brake_control.estimation`
    (``est`` from `_make_estimators`), sample by sample through the objects."""
    speed, wheel_f, wheel_r, estimated, _, guard = est
    peak_mu = road_peaks(sim.scenario)
    cols = {name: getattr(rec, name) for name in COLUMNS}
    ap = {name: col.append for name, col in cols.items()}
    wall0 = time.perf_counter()
    v_cut = cfg.cutout_speed
    T_f = T_r = 0.0
    isfinite = math.isfinite
    while not sim.done:
        smp = sim.sample()
        if smp.t > stop_time:
            break
        st = sim.state
        se = speed.step(smp.w_f, smp.w_r, smp.valid_f, smp.valid_r, smp.ax, smp.pitch_rate,
                        smp.valid_imu, smp.az)
        if estimated:
            v, valid_v = se.v, isfinite(se.v)
        else:
            v, valid_v = smp.v, smp.valid_v
        active = valid_v and v > v_cut
        ef = wheel_f.step(smp.w_f, smp.valid_f, v, se.a, T_f, active, smp.setpoint_f,
                          se.pitch_acc)
        er = wheel_r.step(smp.w_r, smp.valid_r, v, se.a, T_r, active, smp.setpoint_r,
                          se.pitch_acc)
        if ef.torque_boost:
            front.T = min(front.T + ef.torque_boost, front.T_max)
        if er.torque_boost:
            rear.T = min(rear.T + er.torque_boost, rear.T_max)
        if ef.torque_limit == ef.torque_limit:      # a number: mu dropped under this wheel
            front.T = min(front.T, ef.torque_limit)
        if er.torque_limit == er.torque_limit:
            rear.T = min(rear.T, er.torque_limit)
        if guard.enabled:
            front.T = min(front.T, guard.step(se.a, se.pitch, T_f, se.pitch_acc))
        of = front.step(smp.w_f, v, ef.setpoint, smp.valid_f and valid_v, smp.rider_f)
        orr = rear.step(smp.w_r, v, er.setpoint, smp.valid_r and valid_v, smp.rider_r)
        T_f, T_r = of.torque, orr.torque
        sim.advance(T_f, T_r)
        _append_sample(ap, smp, st, of, orr, ef.setpoint, er.setpoint, peak_mu)
        ap["v_hat"](se.v)
        fe, fr = ef.friction, er.friction
        ap["mu_hat_f"](fe.mu); ap["mu_hat_r"](fr.mu)
        ap["peak_hat_f"](fe.peak_slip); ap["peak_hat_r"](fr.peak_slip)
        ap["target_f"](fe.target_slip); ap["target_r"](fr.target_slip)
        ap["jump_f"](fe.jump); ap["jump_r"](fr.jump)
        ap["policy_f"](ef.phase); ap["policy_r"](er.phase)
    rec.wall_time_s = time.perf_counter() - wall0
