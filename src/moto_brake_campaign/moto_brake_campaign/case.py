"""One case: build its scenario, vehicle and controller, run it, return its result row.

`run_case` is the only thing a worker executes (``run_offline`` + ``metrics.evaluate``
behind it); it never raises: a case whose build or run raises (a `ModelError`, a
configuration a combination of factors broke) is a row with status ``failed`` and the
error's first line, one that takes longer than the spec's ``timeout_s`` of wall time is
``timed-out``. The row holds every factor (roads as labels, relative vehicle factors as
the fraction), every figure of `figure_types` (`moto_brake_eval.metrics.FIGURE_TYPES` and
the estimators' figures against the simulator's ground truth,
`moto_brake_eval.estimation_metrics.GROUND_TRUTH_TYPES`), the status and the wall time.
"""
from __future__ import annotations

import copy
import ctypes
import json
import threading
import time
from contextlib import contextmanager
from functools import lru_cache
from typing import Any

from moto_brake_sim.errors import ConfigError
from moto_brake_sim.params import VehicleParams
from moto_brake_sim.scenario import scenario_from_mapping

from moto_brake_sim import yamlio

from .spec import VEHICLE_GROUPS, Block, CampaignSpec

STATUSES = ("ok", "failed", "timed-out")
# wall-clock columns: the only ones that differ between two runs of the same case
TIMING_COLUMNS = ("wall_time_s", "realtime_factor")


class CaseTimeout(Exception):
    """Raised inside a case's thread when its wall-time budget is spent."""


# ------------------------------------------------------------------ controllers

def controller_text(value: str) -> str:
    """The YAML text of a controller name (``config/controllers/NAME.yaml``) or file."""
    from moto_brake_control.config import resolve_config_path
    return resolve_config_path(value).read_text()


@lru_cache(maxsize=64)
def controller_from_text(text: str, label: str = ""):
    """A checked `ControllerConfig` from YAML text (cached per worker process)."""
    from moto_brake_control.config import (
        check_controller_config,
        config_from_parameters,
        parameters_from_yaml,
    )
    from moto_brake_control.errors import ControllerConfigError
    try:
        cfg = config_from_parameters(parameters_from_yaml(text))
    except ControllerConfigError as exc:
        raise ControllerConfigError(exc.reasons, source=label) from None
    return check_controller_config(cfg, source=label)


# ------------------------------------------------------------------ roads

def road_spec(value: Any) -> Any:
    """A road factor value as a scenario ``road``: a name, a scenario segment list, or
    ``{jump: [from, to], at_v: m/s}`` / ``{jump: [from, to], at_x: m}``."""
    if isinstance(value, (str, list)):
        return value
    if not isinstance(value, dict):
        raise ConfigError("<road>", "road", value, "must be a road name, a segment list or "
                          "{jump: [from, to], at_v | at_x}")
    yamlio.check_keys(value, ["jump", "at_v", "at_x"], "<road>", "road", required=["jump"])
    pair = value["jump"]
    if not (isinstance(pair, list) and len(pair) == 2 and all(isinstance(r, str) for r in pair)):
        raise ConfigError("<road>", "road.jump", pair, "must be [from_road, to_road]")
    if ("at_v" in value) == ("at_x" in value):
        raise ConfigError("<road>", "road", value, "give exactly one of at_v (speed, m/s) "
                          "or at_x (position, m)")
    first = {"from_x": 0.0, "road": pair[0]}
    if "at_v" in value:
        return [first, {"below_v": value["at_v"], "road": pair[1]}]
    return [first, {"from_x": value["at_x"], "road": pair[1]}]


def road_label(value: Any) -> str:
    """Short text of a road factor value: ``dry_asphalt``, ``dry_asphalt>snow@15m/s``."""
    if isinstance(value, str):
        return value
    if isinstance(value, dict) and "jump" in value:
        a, b = value["jump"]
        if "at_v" in value:
            return f"{a}>{b}@{value['at_v']:g}m/s"
        return f"{a}>{b}@{value['at_x']:g}m"
    return json.dumps(value, sort_keys=True, separators=(",", ":"))


def factor_cell(name: str, value: Any) -> Any:
    """The Parquet cell of a factor value (numbers stay numbers, the rest is text)."""
    if name == "road":
        return road_label(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value if isinstance(value, str) else json.dumps(value, sort_keys=True)
    return value


# ------------------------------------------------------------------ build

@lru_cache(maxsize=1)
def _roads() -> dict:
    """The road table, read once per process."""
    from moto_brake_sim.params import load_roads
    return load_roads()


def _set_path(data: dict, path: list[str], value: Any) -> None:
    node = data
    for key in path[:-1]:
        nxt = node.get(key)
        if nxt is None:
            nxt = node[key] = {}
        elif not isinstance(nxt, dict):
            raise ConfigError("<scenario>", ".".join(path), value,
                              f"{key} is not a mapping in the base scenario")
        node = nxt
    node[path[-1]] = copy.deepcopy(value)


def _apply_vehicle(veh: dict, field: str, value: Any, mode: str) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError("<vehicle>", field, value, "must be a number")
    for name in VEHICLE_GROUPS.get(field, (field,)):
        new = veh[name] * (1.0 + value) if mode == "relative" else float(value)
        veh[name] = new
        # the CoG moves along a fixed wheelbase
        if name == "l_f":
            veh["l_r"] = veh["wheelbase"] - new
        elif name == "l_r":
            veh["l_f"] = veh["wheelbase"] - new


def case_data(spec: CampaignSpec, values: dict, block: Block, sensor_seed: int):
    """``(scenario data, vehicle fields)`` of a case: the base with the factors applied."""
    data = copy.deepcopy(spec.base)
    veh = dict(spec.vehicle)
    modes = {f.name: f.mode for f in block.factors}
    for name, value in values.items():
        if name in ("controller", "seed"):
            continue
        if name == "road":
            data["road"] = road_spec(value)
        elif name == "v0_kmh":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ConfigError("<scenario>", "v0_kmh", value, "must be a number")
            data["v0"] = float(value) / 3.6
        elif name == "setpoint":
            data["setpoint"] = copy.deepcopy(value)
        elif name.startswith("scenario."):
            _set_path(data, name.split(".")[1:], value)
        elif name.startswith("vehicle."):
            _apply_vehicle(veh, name.split(".", 1)[1], value, modes.get(name, "absolute"))
    sensors = dict(data.get("sensors") or {})
    sensors["seed"] = int(values["seed"]) if "seed" in values else int(sensor_seed)
    data["sensors"] = sensors
    return data, veh


def build(spec: CampaignSpec, values: dict, block: Block, sensor_seed: int):
    """``(scenario, controller_config, vehicle)`` of a case with these factor values."""
    data, veh = case_data(spec, values, block, sensor_seed)
    scenario = scenario_from_mapping(data, source=f"{spec.source} (case scenario)",
                                     roads=_roads(), default_name=spec.base_name)
    vehicle = VehicleParams(**veh)
    ctl = values["controller"]
    cfg = controller_from_text(spec.controllers[ctl], ctl)
    # a case's control period is the scenario's (a `scenario.dt` factor varies both): the
    # controller file's dt is for the scenarios it was written for
    return scenario, cfg.replace(dt=scenario.dt), vehicle


# ------------------------------------------------------------------ run

@contextmanager
def deadline(seconds: float):
    """Raise `CaseTimeout` in this thread once ``seconds`` of wall time have passed.

    The exception is posted with ``PyThreadState_SetAsyncExc`` and arrives at the next
    bytecode the thread runs: within a control period in the stepwise loop, at the end of
    the run for the compiled loop (one call; at most the scenario's t_max simulated).
    """
    tid = threading.get_ident()
    lock = threading.Lock()
    armed = [True]

    def fire():
        with lock:
            if armed[0]:
                ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(tid),
                                                           ctypes.py_object(CaseTimeout))
    timer = threading.Timer(seconds, fire)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        with lock:
            armed[0] = False
        timer.cancel()


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


def base_row(case) -> dict:
    row = {"case_id": case.case_id, "block": case.block, "status": "failed", "message": "",
           "wall_time_s": float("nan"), "sensor_seed": case.sensor_seed}
    for name, value in case.values.items():
        row[name] = factor_cell(name, value)
    return row


def figure_types() -> dict:
    """Every figure column of a row and its type."""
    from moto_brake_eval.estimation_metrics import GROUND_TRUTH_TYPES
    from moto_brake_eval.metrics import FIGURE_TYPES
    return {**FIGURE_TYPES, **GROUND_TRUTH_TYPES}


def case_figures(record, vehicle) -> dict:
    """`metrics.evaluate` of a case's record and its `ground_truth_figures` (the road
    profile the run ended on, the simulated vehicle)."""
    from moto_brake_eval.estimation_metrics import ground_truth_figures
    from moto_brake_eval.metrics import evaluate
    return {**evaluate(record), **ground_truth_figures(record, record.road_profile, vehicle)}


def run_case(case) -> dict:
    """Run one `Case` offline; its result row (never raises)."""
    from moto_brake_eval.closed_loop import run_offline

    row = base_row(case)
    t0 = time.perf_counter()
    try:
        try:
            with deadline(case.spec.timeout_s):
                scenario, cfg, vehicle = build(case.spec, case.values, case.block_spec,
                                               case.sensor_seed)
                figures = case_figures(run_offline(scenario, cfg, vehicle=vehicle), vehicle)
        except CaseTimeout:
            row["status"] = "timed-out"
            row["message"] = f"wall time over timeout_s = {case.spec.timeout_s:g} s"
        except Exception as exc:
            row["message"] = _first_line(exc)
        else:
            row["status"] = "ok"
            row.update({k: figures[k] for k in figure_types()})
    except CaseTimeout:  # posted just as the case ended
        row["status"] = "timed-out"
        row["message"] = f"wall time over timeout_s = {case.spec.timeout_s:g} s"
    row["wall_time_s"] = time.perf_counter() - t0
    return row


def record_case(case):
    """``(record, figures)`` of a case, for ``moto-brake campaign case`` (raises)."""
    from moto_brake_eval.closed_loop import run_offline
    scenario, cfg, vehicle = build(case.spec, case.values, case.block_spec, case.sensor_seed)
    record = run_offline(scenario, cfg, vehicle=vehicle)
    return record, case_figures(record, vehicle), (scenario, cfg, vehicle)
