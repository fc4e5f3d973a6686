"""Compiled kernel speed: model, closed loop and batch real-time factors, compile and warm-start
times, side by side with the interpreted path (``NUMBA_DISABLE_JIT=1``). JSON on stdout.

    source env.sh && python bench/kernel_speed.py [--repeat 5] [--cases 40] [--json FILE]

* ``model_rtf``: the compiled model (pitch + relaxation, 10 kHz physics) over a 3 s
  stop with the brake commands held, one compiled call;
* ``closed_loop_rtf``: ``run_offline`` (compiled model + sensors + two FS-SOSM controllers
  at 1 kHz) on ``--scenario``, the loop's own wall time; ``closed_loop_rtf_call`` with the
  set-up of the run (objects, arrays, record) included;
* ``estimated_closed_loop_rtf``: the same for controller ``abs`` on
  ``emergency_wet_asphalt`` (compiled loop with the IMU, the speed estimator, both
  wheels' friction estimation / auto set-point and the rear-lift guard);
  ``estimated_stepwise_rtf`` the same run sample by sample through the objects
  (``compiled=False``);
* ``python_*``: the same code interpreted, in a subprocess with ``NUMBA_DISABLE_JIT=1``;
* ``compile_s``: first run in a fresh cache (every kernel compiled), in a subprocess;
  ``estimated_compile_s`` what the estimated loop and the estimators add to it;
  ``warm_start_s``: import, build and first sample of a simulator and a controller with
  that cache warm, in a new process (``numba_import_s`` of it is importing numba);
* ``batch_rtf``: ``moto_brake_eval.batch.run_cases`` over ``--cases`` cases (scenarios x
  vehicles x seeds) with one thread per CPU, simulated time / wall time, metrics included;
  ``batch_rtf_one_worker`` the same on one thread; ``batch_rtf_measured_speed`` the same
  cases with the measured speed (no estimators in the loop), ``batch_rtf_abs`` with
  controller abs (see :func:`batch_cases`); ``*_cpu_ms_per_case`` the process's CPU time
  per case (loop, set-up and metrics: what a quiet machine's cores divide among them),
  ``*_one_worker_per_cpu_s`` against ``batch_rtf_per_cpu_s`` what running the cases side
  by side costs in CPU; ``load_average_batch`` the load right after the batch.

Single figures are the best of ``--repeat`` runs (a virtual machine's neighbours steal
time); the ``*_cpu`` / ``*_per_cpu_s`` variants divide by CPU time instead of wall time (less
sensitive to other load), ``load_average_*`` and ``steal_s_per_s`` say how busy it was.
Targets: model_rtf >= 1000, closed_loop_rtf >= 500, batch_rtf >= 1000.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from emit import emit

SCENARIO = "paper_steps"
ESTIMATED = ("emergency_wet_asphalt", "abs")     # speed_source: estimated, auto set-point
MODEL_SECONDS = 3.0
TARGETS = {"model_rtf": 1000.0, "closed_loop_rtf": 500.0, "batch_rtf": 1000.0}


def model_rtf(repeat: int, seconds: float = MODEL_SECONDS) -> tuple[float, float]:
    """Simulated / (wall, CPU) time of ``seconds`` of a held-command stop in one compiled
    call, best of ``repeat``."""
    from moto_brake_sim.simulation import Simulation
    model = Simulation(SCENARIO).model
    n = int(round(seconds / model.physics_dt))
    best = best_cpu = float("inf")
    for _ in range(repeat):
        model.reset(33.0)
        model.prepare(n)
        c0, t0 = time.thread_time(), time.perf_counter()
        model.kernel.advance(n, model.physics_dt, model._eh, model._e1, 700.0, 250.0,
                             model._dbuf, model._y, model._ist, model._ev, model._P,
                             model._starts)
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.thread_time() - c0)
    return n * model.physics_dt / best, n * model.physics_dt / best_cpu


def closed_loop_rtf(repeat: int, scenario: str = SCENARIO, controller: str = "fs_sosm",
                    compiled: bool = True) -> tuple[float, float, float]:
    """(loop only, whole run_offline call, loop on CPU time) real-time factors, best of
    ``repeat``."""
    from moto_brake_eval.closed_loop import run_offline
    run_offline(scenario, controller, compiled=compiled)   # loads (or compiles) the kernels
    loop = call = cpu = 0.0
    for _ in range(repeat):
        c0, t0 = time.thread_time(), time.perf_counter()
        rec = run_offline(scenario, controller, compiled=compiled)
        wall, used = time.perf_counter() - t0, time.thread_time() - c0
        sim = len(rec) * rec.dt
        loop, call = max(loop, sim / rec.wall_time_s), max(call, sim / wall)
        # the loop's share of the call's CPU time, as its share of the wall time
        cpu = max(cpu, sim / (used * rec.wall_time_s / wall))
    return loop, call, cpu


BATCH_SCENARIOS = ("paper_steps", "emergency_dry_asphalt", "emergency_wet_asphalt",
                   "jump_dry_to_wet")


def batch_cases(n: int, kind: str = "mixed") -> list[dict]:
    """Scenarios x vehicle variations x seeds, as a robustness campaign would give.

    ``mixed``: the scenarios as they are (three of four estimate the speed: speed
    estimator and both wheels' friction estimation in the loop) with fs_sosm;
    ``measured``: the same with ``speed_source: measured`` (no estimators);
    ``abs``: as ``mixed`` with controller abs (auto set-point, lift guard)."""
    from moto_brake_sim.scenario import load_scenario
    scenarios: list = list(BATCH_SCENARIOS)
    if kind == "measured":
        scenarios = [load_scenario(s).replace(speed_source="measured") for s in scenarios]
    controller = "abs" if kind == "abs" else "fs_sosm"
    cases = []
    for i in range(n):
        cases.append({"scenario": scenarios[i % len(scenarios)], "controller": controller,
                      "vehicle": {"mass": 250.0 + 5.0 * (i % 9), "h": 0.60 + 0.01 * (i % 7),
                                  "sigma_f": 0.15 + 0.02 * (i % 5)},
                      "seed": i, "id": i})
    return cases


def batch_rtf(n_cases: int, workers: int | None, repeat: int, kind: str = "mixed"
              ) -> tuple[float, float, float]:
    """(simulated / wall time, simulated / CPU time of the process, CPU ms per case), best
    of ``repeat``."""
    from moto_brake_eval.batch import run_cases
    cases = batch_cases(n_cases, kind)
    run_cases(cases[:2], workers=1)
    best = best_cpu = 0.0
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        results = run_cases(cases, workers=workers)
        wall, used = time.perf_counter() - t0, time.process_time() - c0
        failed = [r for r in results if r["error"]]
        if failed:
            raise RuntimeError(f"batch case failed: {failed[0]['error']}")
        sim = sum(r["samples"] for r in results) * 1e-3
        best, best_cpu = max(best, sim / wall), max(best_cpu, sim / used)
    return best, best_cpu, 1e3 * sim / best_cpu / len(cases)


def _steal_seconds() -> float:
    """CPU time the hypervisor gave to others (all CPUs; /proc/stat's steal column)."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()
        return int(fields[8]) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return float("nan")


def _load() -> float:
    try:
        return float(Path("/proc/loadavg").read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


# ------------------------------------------------------------------ subprocess parts
def _child_env(**extra) -> dict:
    env = dict(os.environ)
    env.pop("NUMBA_CACHE_DIR", None)       # moto_brake_jit derives it from the cache dir
    env.update(extra)
    return env


def _child(part: str, env: dict, *args: str) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child", part, *args], env=env,
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _child_main(part: str, args) -> dict:
    if part == "python":
        return {"python_model_rtf": model_rtf(1, 0.3)[0],
                "python_closed_loop_rtf": closed_loop_rtf(1)[0]}
    if part == "cold":
        # everything a run and a node compile: the compiled loop and the stepwise calls
        t0 = time.perf_counter()
        from moto_brake_eval.closed_loop import run_offline
        run_offline(SCENARIO, "fs_sosm")
        run_offline(SCENARIO, "fs_sosm", compiled=False, t_max=0.01)
        first = time.perf_counter() - t0
        t0 = time.perf_counter()
        run_offline(SCENARIO, "fs_sosm")
        run_offline(SCENARIO, "fs_sosm", compiled=False, t_max=0.01)
        out = {"compile_s": first - (time.perf_counter() - t0)}
        # then what the estimated loop adds (IMU, estimators, their loop variant)
        t0 = time.perf_counter()
        run_offline(*ESTIMATED, t_max=0.01)
        run_offline(*ESTIMATED, compiled=False, t_max=0.01)
        first = time.perf_counter() - t0
        t0 = time.perf_counter()
        run_offline(*ESTIMATED, t_max=0.01)
        run_offline(*ESTIMATED, compiled=False, t_max=0.01)
        out["estimated_compile_s"] = first - (time.perf_counter() - t0)
        return out
    if part == "warm":
        return {"warm_start_s": _node_start()}
    if part == "numba":
        t0 = time.perf_counter()
        import numba  # noqa: F401
        return {"numba_import_s": time.perf_counter() - t0}
    raise ValueError(part)


def _node_start() -> float:
    """Import, build and answer the first sample as a simulator and a controller node do."""
    t0 = time.perf_counter()
    from moto_brake_control.config import load_controller_config
    from moto_brake_control.controller import SlipController
    from moto_brake_sim.simulation import Simulation
    sim = Simulation(SCENARIO)
    ctl = SlipController(load_controller_config("fs_sosm"), "front", sim.dt, sim.vehicle.r_f)
    s = sim.sample()
    sim.advance(ctl.step(s.w_f, s.v, s.setpoint_f).torque, 0.0)
    return time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--json", type=Path, help="also write the JSON here")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(_child_main(args.child, args)))
        return 0
    out: dict = {"scenario": SCENARIO, "python": sys.version.split()[0],
                 "cpus": os.cpu_count(), "load_average_start": _load()}
    steal0, wall0 = _steal_seconds(), time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="moto-brake-cache-") as cache:
        # a fresh cache: the first run compiles everything; the second process finds it
        out.update(_child("cold", _child_env(MOTO_BRAKE_CACHE_DIR=cache)))
        out.update(_child("warm", _child_env(MOTO_BRAKE_CACHE_DIR=cache)))
        out.update(_child("numba", _child_env(MOTO_BRAKE_CACHE_DIR=cache)))
    out["model_rtf"], out["model_rtf_cpu"] = model_rtf(args.repeat)
    (out["closed_loop_rtf"], out["closed_loop_rtf_call"],
     out["closed_loop_rtf_cpu"]) = closed_loop_rtf(args.repeat)
    (out["estimated_closed_loop_rtf"], out["estimated_closed_loop_rtf_call"],
     out["estimated_closed_loop_rtf_cpu"]) = closed_loop_rtf(args.repeat, *ESTIMATED)
    out["estimated_stepwise_rtf"] = closed_loop_rtf(max(1, args.repeat // 2), *ESTIMATED,
                                                    compiled=False)[0]
    out["batch_cases"] = args.cases
    (out["batch_rtf"], out["batch_rtf_per_cpu_s"],
     out["batch_cpu_ms_per_case"]) = batch_rtf(args.cases, None, max(1, args.repeat // 2))
    out["load_average_batch"] = _load()
    (out["batch_rtf_one_worker"], out["batch_rtf_one_worker_per_cpu_s"],
     out["batch_cpu_ms_per_case_one_worker"]) = batch_rtf(args.cases, 1, 1)
    for kind, key in (("measured", "batch_rtf_measured_speed"), ("abs", "batch_rtf_abs")):
        out[key], out[f"{key}_per_cpu_s"], out[f"{key}_cpu_ms_per_case"] = batch_rtf(
            args.cases, None, max(1, args.repeat // 2), kind)
    out.update(_child("python", _child_env(NUMBA_DISABLE_JIT="1")))
    out["load_average_end"] = _load()
    out["steal_s_per_s"] = (_steal_seconds() - steal0) / (time.perf_counter() - wall0)
    out["speedup_model"] = out["model_rtf"] / out["python_model_rtf"]
    out["speedup_closed_loop"] = out["closed_loop_rtf"] / out["python_closed_loop_rtf"]
    out["targets"] = TARGETS
    out["meets_target"] = all(out[k] >= v for k, v in TARGETS.items())
    emit(out, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
