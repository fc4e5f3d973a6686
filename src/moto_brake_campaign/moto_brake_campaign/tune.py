"""Controller parameters from campaigns: an optuna search on the campaign engine.

A tune spec (YAML)::

    name: abs_suite_robustness
    campaigns:                  # name -> campaign spec (path, relative to this file, or a
      suite: ../campaigns/suite.yaml        # shipped name under config/campaigns); the
      robustness:                           # controller factor of each is replaced by the
        spec: ../campaigns/robustness.yaml  # trial's controller file
        sampling: {n: 100}                  # optional: keys merged into its sampling
        allow: {lock_runs: 1}               # optional: constraint counts tolerated
    controller: abs             # the config whose parameters are searched (name or file)
    trials: 20
    seed: 1
    parameters:                 # flat parameter names of a controller file; a per-region
      estimation.margin: [0.0, 0.04]        # list entry by index: front.V[1]
      front.V[1]: {range: [1000.0, 8000.0], log: true}
    objective:                  # sum of weight x stat(metric) over a campaign's valid runs
      - {campaign: suite, metric: distance_ratio, stat: max, weight: 1.0}
      - {campaign: robustness, metric: distance_ratio, stat: p95, weight: 1.0}
      - {campaign: suite, metric: J_s, stat: median, weight: 0.1}

The one-campaign form ``campaign: suite.yaml`` with ``objective: {distance_ratio: w_ratio,
J_s: w_Js}`` is ``w_ratio * mean(distance_ratio) + w_Js * median(J_s)`` on that campaign.
Stats are the campaign report's (`report._quantile`: empirical quantiles, no
interpolation); J_s is the front slip RMS error (``rmse_front``).

Each trial writes its controller file (``trials/NNN/controller.yaml``, the node-section
format of `config.parameters_tree`), runs every campaign into ``trials/NNN/<campaign>``
and scores the results, with the constraints (``Trial.set_constraint``, feasible when every
value is <= 0) per campaign: runs failed or without a valid stop, runs with a lock above
the cut-out, runs with the rear lifted for more than ``LIFT_RUN_MIN_S`` (the suite is to
have none), pitch-over runs, each less its ``allow``. When the controller's own values
of the searched parameters (its defaults for those the file leaves out) all lie in their
ranges, trial 0 is the file as it is. A trial whose file the controller checks refuse
(e.g. V below the (17) bound for the bounds the file carries) is infeasible and not run
(``refused`` in the report). The best feasible
trial's file is copied to ``best.yaml``; ``report.json`` lists every trial (parameters,
score, per-campaign figures and constraint counts). Deterministic for a seed: the sampler
is seeded and every case is deterministic from its id.
"""
from __future__ import annotations

import json
import math
import re
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path

from moto_brake_sim import yamlio
from moto_brake_sim.errors import ConfigError

_KEYS = ("name", "campaign", "campaigns", "controller", "trials", "seed", "parameters",
         "objective")
_CAMPAIGN_KEYS = ("spec", "sampling", "allow")
_TERM_KEYS = ("campaign", "metric", "stat", "weight")
OBJECTIVE_TERMS = ("distance_ratio", "J_s")        # the one-campaign form's weights
METRICS = {"distance_ratio": "distance_ratio", "J_s": "rmse_front"}   # name -> column
STATS = {"mean": None, "median": 0.5, "p95": 0.95, "max": 1.0}        # name -> quantile
CONSTRAINTS = ("failed", "lock_runs", "lift_runs", "pitch_over_runs")
LIFT_RUN_MIN_S = 0.05     # a run counts as a rear-lift run beyond this much lift time
_INDEXED = re.compile(r"^(?P<name>[A-Za-z_][\w.]*)\[(?P<i>\d+)\]$")


@dataclass(frozen=True)
class Param:
    name: str
    lo: float
    hi: float
    log: bool = False


@dataclass(frozen=True)
class Term:
    """One objective term: ``weight * stat(metric)`` over a campaign's valid runs."""
    campaign: str
    metric: str
    stat: str
    weight: float


@dataclass(frozen=True)
class TuneCampaign:
    name: str
    data: dict
    source: str
    dir: Path
    allow: dict


@dataclass(frozen=True)
class TuneSpec:
    name: str
    campaigns: tuple
    controller: str
    trials: int
    seed: int
    params: tuple
    terms: tuple


def _campaign_path(ref, spec_path: Path, f: str, field: str) -> Path:
    camp = Path(str(ref))
    if not camp.is_absolute() and (spec_path.parent / camp).is_file():
        camp = spec_path.parent / camp
    if not camp.is_file():
        from moto_brake_campaign import spec as spec_mod
        shipped = Path(spec_mod.__file__).resolve().parents[1] / "config" / "campaigns" / camp.name
        camp = shipped if shipped.is_file() else camp
    if not camp.is_file():
        raise ConfigError(f, field, ref, "campaign spec not found")
    return camp


def _load_campaign(name: str, entry, spec_path: Path, f: str) -> TuneCampaign:
    fld = f"campaigns.{name}"
    if not isinstance(entry, dict):
        entry = {"spec": entry}
    yamlio.check_keys(entry, _CAMPAIGN_KEYS, f, fld, required=["spec"])
    camp = _campaign_path(entry["spec"], spec_path, f, fld + ".spec")
    data = dict(yamlio.load_yaml(camp))
    samp = entry.get("sampling")
    if samp is not None:
        if not isinstance(samp, dict) or not samp:
            raise ConfigError(f, fld + ".sampling", samp, "must map sampling keys to values")
        data["sampling"] = {**(data.get("sampling") or {}), **samp}
    allow = entry.get("allow") or {}
    yamlio.check_keys(allow, CONSTRAINTS, f, fld + ".allow")
    allow = {k: yamlio.integer(v, f, f"{fld}.allow.{k}", lo=0) for k, v in allow.items()}
    return TuneCampaign(name, data, str(camp), camp.parent, allow)


def _load_terms(obj, names: list, f: str) -> tuple:
    if not isinstance(obj, list) or not obj:
        raise ConfigError(f, "objective", obj, "must be a non-empty list of "
                          "{campaign, metric, stat, weight} terms")
    terms = []
    for i, t in enumerate(obj):
        fld = f"objective[{i}]"
        yamlio.check_keys(t, _TERM_KEYS, f, fld, required=["campaign", "metric", "stat"])
        terms.append(Term(
            campaign=yamlio.string(t["campaign"], f, fld + ".campaign", names),
            metric=yamlio.string(t["metric"], f, fld + ".metric", METRICS),
            stat=yamlio.string(t["stat"], f, fld + ".stat", STATS),
            weight=yamlio.number(t.get("weight", 1.0), f, fld + ".weight", lo=0.0)))
    return tuple(terms)


def load_tune_spec(path: str | Path) -> TuneSpec:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, None, None, "tune spec not found")
    data = yamlio.load_yaml(path)
    f = str(path)
    yamlio.check_keys(data, _KEYS, f, "", required=["controller", "parameters"])
    if ("campaign" in data) == ("campaigns" in data):
        raise ConfigError(f, "campaigns", None, "give exactly one of campaign (one spec) "
                          "or campaigns (name -> spec)")
    if "campaign" in data:
        camps = [_load_campaign("campaign", data["campaign"], path, f)]
        obj = data.get("objective") or {}
        if not isinstance(obj, dict):
            raise ConfigError(f, "objective", obj, "with campaign: must map terms to weights")
        weights = {"distance_ratio": 1.0, "J_s": 0.0}
        for k, w in obj.items():
            if k not in OBJECTIVE_TERMS:
                raise ConfigError(f, f"objective.{k}", w,
                                  f"unknown term (known: {OBJECTIVE_TERMS})")
            weights[k] = yamlio.number(w, f, f"objective.{k}", lo=0.0)
        terms = (Term("campaign", "distance_ratio", "mean", weights["distance_ratio"]),
                 Term("campaign", "J_s", "median", weights["J_s"]))
    else:
        raw = data["campaigns"]
        if not isinstance(raw, dict) or not raw:
            raise ConfigError(f, "campaigns", raw, "must map campaign names to specs")
        camps = [_load_campaign(str(k), v, path, f) for k, v in raw.items()]
        if "objective" not in data:
            raise ConfigError(f, "objective", None, "campaigns needs an objective list")
        terms = _load_terms(data["objective"], [c.name for c in camps], f)
    from moto_brake_control.config import resolve_config_path
    from moto_brake_control.errors import ControllerConfigError
    try:
        own = resolve_config_path(str(data["controller"]))
    except ControllerConfigError as exc:
        raise ConfigError(f, "controller", data["controller"], exc.reasons[0]) from None
    for c in camps:
        _campaign_with(c, Path(own))     # each (merged) campaign spec must parse
    params = []
    raw = data["parameters"]
    if not isinstance(raw, dict) or not raw:
        raise ConfigError(f, "parameters", raw, "must map parameter names to ranges")
    for name, rng in raw.items():
        fld = f"parameters.{name}"
        log = False
        if isinstance(rng, dict):
            yamlio.check_keys(rng, ["range", "log"], f, fld, required=["range"])
            log = yamlio.boolean(rng.get("log", False), f, fld + ".log")
            rng = rng["range"]
        if not (isinstance(rng, list) and len(rng) == 2):
            raise ConfigError(f, fld, rng, "must be [lo, hi] or {range: [lo, hi], log: bool}")
        lo = yamlio.number(rng[0], f, fld + "[0]")
        hi = yamlio.number(rng[1], f, fld + "[1]")
        if not lo < hi or (log and lo <= 0.0):
            raise ConfigError(f, fld, rng, "needs lo < hi (and lo > 0 with log)")
        params.append(Param(str(name), float(lo), float(hi), log))
    spec = TuneSpec(
        name=yamlio.string(data.get("name", path.stem), f, "name"),
        campaigns=tuple(camps), controller=str(data["controller"]),
        trials=yamlio.integer(data.get("trials", 20), f, "trials", lo=1, hi=100_000),
        seed=yamlio.integer(data.get("seed", 0), f, "seed", lo=0, hi=2**31 - 1),
        params=tuple(params), terms=terms)
    # the parameter names (and indices) must be the controller's: a file with every
    # parameter at its lower end is built without the range / inequality checks (those
    # are each trial's), and the controller's own file must pass them
    controller_file(spec, {p.name: p.lo for p in spec.params}, f, validate=False)
    controller_file(spec, {}, f)
    return spec


def _base_parameters(spec: TuneSpec) -> dict:
    from moto_brake_control.config import (parameters_from_yaml, read_yaml,
                                           resolve_config_path)
    return parameters_from_yaml(read_yaml(resolve_config_path(spec.controller)))


def _set_parameters(base: dict, values: dict, source: str) -> dict:
    """The flat overrides of ``values``: ``name[i]`` replaces entry i of the list ``name``
    of ``base`` (the controller's own file)."""
    out: dict = {}
    for name, v in values.items():
        m = _INDEXED.match(name)
        if m is None:
            out[name] = v
            continue
        key, i = m["name"], int(m["i"])
        lst = out.get(key, base.get(key))
        if not isinstance(lst, list):
            raise ConfigError(source, f"parameters.{name}", v,
                              f"{key} is not a per-region list of the controller")
        if i >= len(lst):
            raise ConfigError(source, f"parameters.{name}", v,
                              f"index {i} beyond the {len(lst)} entries of {key}")
        lst = list(lst)
        lst[i] = v
        out[key] = lst
    return out


def controller_file(spec: TuneSpec, values: dict, source: str = "",
                    validate: bool = True) -> str:
    """The YAML text of the controller with ``values`` (checked as a file would be, unless
    ``validate`` is false); `ConfigError` naming the reasons if refused."""
    import yaml

    from moto_brake_control.config import load_controller_config, parameters_tree
    from moto_brake_control.errors import ControllerConfigError
    src = source or spec.name
    try:
        overrides = _set_parameters(_base_parameters(spec), values, src)
        cfg = load_controller_config(spec.controller, overrides=overrides, validate=validate)
    except ControllerConfigError as exc:
        raise ConfigError(src, "parameters", sorted(values),
                          "; ".join(exc.reasons)) from None
    return yaml.safe_dump(parameters_tree(cfg), sort_keys=False)


def _campaign_with(camp: TuneCampaign, controller_path: Path):
    from .spec import parse_spec
    data = json.loads(json.dumps(camp.data))
    blocks = data["blocks"] if "blocks" in data else [{"factors": data["factors"]}]
    for b in blocks:
        b["factors"]["controller"] = [str(controller_path)]
    return parse_spec(data, camp.source, camp.dir)


def constraint_counts(rows: list[dict]) -> dict:
    """The constraint counts of one campaign's result rows (module docstring)."""
    ok = [r for r in rows if r["status"] == "ok" and r.get("valid_stop")]
    return {"failed": len(rows) - len(ok),
            "lock_runs": sum(1 for r in ok if (r["lock_events"] or 0) > 0),
            "lift_runs": sum(1 for r in ok
                             if (r.get("rear_lift_time_s") or 0.0) > LIFT_RUN_MIN_S),
            "pitch_over_runs": sum(1 for r in rows if r.get("pitch_over"))}


def statistic(rows: list[dict], metric: str, stat: str) -> float:
    """``stat`` of ``metric`` over the valid runs of ``rows`` (NaN when there is none)."""
    from .report import _finite, _quantile
    col = METRICS[metric]
    vals = _finite(r[col] for r in rows if r["status"] == "ok" and r.get("valid_stop"))
    if not vals:
        return math.nan
    q = STATS[stat]
    return sum(vals) / len(vals) if q is None else _quantile(vals, q)


def score_campaigns(results: dict, terms) -> tuple[float, dict]:
    """``(objective, figures)`` of a trial: ``results`` maps campaign name -> result rows;
    the objective is ``sum(weight * stat(metric))`` (inf if a weighted figure is NaN), the
    figures each term's value (``<campaign>.<metric>_<stat>``)."""
    value, figures = 0.0, {}
    for t in terms:
        x = statistic(results[t.campaign], t.metric, t.stat)
        figures[f"{t.campaign}.{t.metric}_{t.stat}"] = x
        if t.weight:
            value += t.weight * x if math.isfinite(x) else math.inf
    return value, figures


def score(rows: list[dict], weights: dict) -> tuple[float, dict]:
    """``(objective, constraint counts)`` of one campaign's rows with the one-campaign
    weights: ``w_ratio * mean(distance_ratio) + w_Js * median(J_s)``."""
    terms = (Term("c", "distance_ratio", "mean", weights["distance_ratio"]),
             Term("c", "J_s", "median", weights["J_s"]))
    counts = constraint_counts(rows)
    if counts["failed"] == len(rows):
        return math.inf, counts
    return score_campaigns({"c": rows}, terms)[0], counts


def _violations(spec: TuneSpec, counts: dict) -> dict:
    """Per campaign and constraint: the count less its allowance (> 0: infeasible)."""
    return {f"{c.name}.{k}": counts[c.name][k] - c.allow.get(k, 0)
            for c in spec.campaigns for k in CONSTRAINTS}


def tune(spec: TuneSpec, out_dir: str | Path, workers: int | None = None,
         serial: bool = False, scheduler: str | None = None) -> dict:
    import optuna

    from .results import read_results
    from .runner import run_campaign
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    trials: list[dict] = []
    names = [f"{c.name}.{k}" for c in spec.campaigns for k in CONSTRAINTS]

    def objective(trial):
        values = {p.name: trial.suggest_float(p.name, p.lo, p.hi, log=p.log)
                  for p in spec.params}
        tdir = out / "trials" / f"{trial.number:03d}"
        tdir.mkdir(parents=True, exist_ok=True)
        try:
            text = controller_file(spec, values)
        except ConfigError as exc:
            # refused by the controller checks: infeasible, nothing run
            for k in names:
                trial.set_constraint(k, 1.0)
            trials.append({"trial": trial.number, "parameters": values,
                           "objective": math.inf, "refused": str(exc)})
            (out / "report.json").write_text(json.dumps(_report(spec, out, trials),
                                                        indent=1, default=float))
            return 1e9
        path = tdir / "controller.yaml"
        path.write_text(text)
        results, counts = {}, {}
        for c in spec.campaigns:
            cdir = tdir / c.name if len(spec.campaigns) > 1 else tdir
            run_campaign(_campaign_with(c, path), cdir, scheduler=scheduler,
                         workers=workers, serial=serial, progress=False)
            results[c.name] = read_results(cdir).to_pylist()
            counts[c.name] = constraint_counts(results[c.name])
        value, figures = score_campaigns(results, spec.terms)
        viol = _violations(spec, counts)
        for k in names:
            trial.set_constraint(k, float(viol[k]))
        trials.append({"trial": trial.number, "parameters": values, "objective": value,
                       "feasible": all(v <= 0 for v in viol.values()),
                       "figures": figures, "counts": counts})
        (out / "report.json").write_text(json.dumps(_report(spec, out, trials),
                                                    indent=1, default=float))
        return value if math.isfinite(value) else 1e9

    with warnings.catch_warnings():     # multivariate TPE is flagged experimental
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        # multivariate: the gains of neighbouring bands and the estimation parameters act
        # together, which independent per-parameter densities do not see
        sampler = optuna.samplers.TPESampler(seed=spec.seed, multivariate=True)
    study = optuna.create_study(direction="minimize", sampler=sampler)
    own = own_values(spec)
    if own is not None:
        study.enqueue_trial(own)
    study.optimize(objective, n_trials=spec.trials)
    report = _report(spec, out, trials)
    if report["best"] is not None:
        shutil.copyfile(out / "trials" / f"{report['best']['trial']:03d}" / "controller.yaml",
                        out / "best.yaml")
    (out / "report.json").write_text(json.dumps(report, indent=1, default=float))
    return report


def own_values(spec: TuneSpec) -> dict | None:
    """The searched parameters' values in the controller's own file (a parameter the file
    leaves out: its default), if every one lies in its range (the tune's first trial then
    scores the file as it is), else None."""
    from moto_brake_control.config import load_controller_config, to_parameters
    # the loaded file: its own values and the defaults of what it leaves out
    base = to_parameters(load_controller_config(spec.controller, validate=False))
    own = {}
    for p in spec.params:
        m = _INDEXED.match(p.name)
        v = base.get(p.name) if m is None else (base.get(m["name"]) or [])[int(m["i"])]
        if not isinstance(v, (int, float)) or not p.lo <= v <= p.hi:
            return None
        own[p.name] = float(v)
    return own


def _report(spec: TuneSpec, out: Path, trials: list) -> dict:
    feasible = [t for t in trials if t.get("feasible")]
    best = min(feasible, key=lambda t: (t["objective"], t["trial"])) if feasible else None
    return {"name": spec.name,
            "campaigns": {c.name: {"spec": c.source, "allow": c.allow} for c in spec.campaigns},
            "controller": spec.controller,
            "objective": [vars(t) for t in spec.terms], "trials": trials,
            "best": best, "best_file": str(out / "best.yaml") if best else None}
