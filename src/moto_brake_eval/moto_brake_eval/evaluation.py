"""Offline evaluation of recorded runs: bag -> RunRecord -> figures, J_norm across runs.

Only the bag is read (no re-simulation): ground truth from ``vehicle_state``, the
controllers' internals from ``controller_state/<wheel>``, the scenario name and the run's
end from ``status``. The control period is the spacing of the sample stamps.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from moto_brake_control.controller import CONTROLLER_CODES
from moto_brake_control.replay import name_from_document
from moto_brake_eval.bag.errors import BagError
from moto_brake_eval.closed_loop import RunRecord
from moto_brake_eval.estimation_metrics import estimation_figures
from moto_brake_eval.metrics import evaluate, normalise
from moto_brake_eval.records import record_from_messages

CONTROLLER_NAMES = {code: name for name, code in CONTROLLER_CODES.items()}
DEFAULT_CUTOUT = 3.0


@dataclass
class BagRun:
    path: Path
    record: RunRecord
    figures: dict
    partial: tuple[str, ...] = ()  # why the bag is not a whole run ('' : it is)


def _topics(namespace: str) -> dict[str, str]:
    return {"truth": f"{namespace}/vehicle_state",
            "front": f"{namespace}/controller_state/front",
            "rear": f"{namespace}/controller_state/rear",
            "status": f"{namespace}/status"}


def refuse_partial(bag: Path | str, problems: list[str], partial: bool) -> tuple[str, ...]:
    """BagError unless ``partial`` was asked for; the reasons to state with the result."""
    if problems and not partial:
        raise BagError(f"{bag}: not a whole run: {'; '.join(problems)} (--partial uses "
                       "what is there, marked partial)")
    return tuple(problems)


def unfinished_run(info, statuses, namespace: str) -> list[str]:
    """Why the run in a bag (``info``: its :class:`~.bag.reader.BagInfo`) did not finish or
    lost samples (:mod:`moto_brake_eval.run_completeness`); damaged files are checked
    before."""
    from moto_brake_eval.run_completeness import run_problems

    return run_problems(statuses, {t.name: t.count for t in info.topics}, namespace)


def record_from_bag(bag: Path | str, namespace: str = "/moto",
                    partial: bool = False) -> tuple[RunRecord, tuple[str, ...]]:
    """The run recorded in ``bag`` as the record the offline loop would have produced,
    and why it is partial (empty for a whole run; a partial one is a BagError unless
    ``partial``)."""
    from moto_brake_eval.bag.reader import bag_info, read_messages

    topics = _topics(namespace)
    info = bag_info(bag, verify=True)
    reasons = refuse_partial(bag, list(info.problems), partial)
    present = {t.name for t in info.topics}
    if topics["truth"] not in present:
        raise BagError(f"{bag}: no {topics['truth']} topic: not a moto-brake run "
                       f"(topics: {', '.join(sorted(present)) or 'none'})")
    streams: dict[str, dict] = {key: {} for key in topics}
    wanted = {v: k for k, v in topics.items() if v in present}
    configs = {f"{namespace}/controller_config/{w}": w for w in ("front", "rear")}
    statuses: list[Any] = []
    names: dict[str, str] = {}  # wheel -> the controller's name its latest document gives
    for item in read_messages(bag, topics=list(wanted) + sorted(configs.keys() & present),
                              partial=True):
        message: Any = item.message
        if item.topic in configs:
            names[configs[item.topic]] = name_from_document(message.data)
            continue
        key = wanted[item.topic]
        if key == "status":
            statuses.append(message)
        else:
            streams[key][int(message.sample)] = message
    unfinished = unfinished_run(info, statuses, namespace)
    truth = streams["truth"]
    if len(truth) < 2:
        raise BagError(f"{bag}: {topics['truth']} holds {len(truth)} sample(s); need 2 or more")
    ks = sorted(truth)
    first, last = truth[ks[0]], truth[ks[-1]]
    span_ns = _ns(last.header.stamp) - _ns(first.header.stamp)
    dt_ns = round(span_ns / (ks[-1] - ks[0]))
    dt = dt_ns / 1e9
    if statuses and statuses[-1].mode == statuses[-1].MODE_LOCKSTEP:
        lost = _lost_samples(bag, topics, streams)
        if lost:
            unfinished.insert(0, lost)  # the samples named: the most telling reason first
    reasons += refuse_partial(bag, unfinished, partial)
    scenario = statuses[-1].scenario if statuses else ""
    # the name the controller's configuration gives (abs), else its law's (bags from
    # before the documents named it)
    controller = names.get("front") or names.get("rear") or ""
    for key in ("front", "rear"):
        if streams[key] and not controller:
            code = next(iter(streams[key].values())).controller
            controller = CONTROLLER_NAMES.get(int(code), str(code))
            break
    record = record_from_messages(truth, streams["front"], streams["rear"], dt,
                                  scenario=scenario, controller=controller,
                                  cutout_speed=_cutout_speed(scenario))
    return record, reasons


def _lost_samples(bag, topics: dict[str, str], streams: dict[str, dict]) -> str:
    """A lockstep run publishes every sample: where all its streams were recorded (a
    recording may start or stop mid-run), a missing sample is a message the recording lost
    (a subscriber slower than the run), and figures over the rest would be wrong."""
    present = {key: streams[key] for key in ("truth", "front", "rear") if streams[key]}
    lo = max(min(v) for v in present.values())
    hi = min(max(v) for v in present.values())
    for key, samples in present.items():
        missing = [k for k in range(lo, hi + 1) if k not in samples]
        if missing:
            return (f"{topics[key]} lacks {len(missing)} of the samples {lo}..{hi} of this "
                    f"lockstep run (first: {missing[:5]}): the recording lost messages; record "
                    f"with a subscriber that keeps up (moto-brake launch --record)")
    return ""


def _ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _wheelbase() -> float:
    # the bag does not say which vehicle ran: the default one's (as metrics take for g, h)
    from moto_brake_sim.params import load_vehicle

    return float(load_vehicle().wheelbase)


def _cutout_speed(scenario: str) -> float:
    # The cut-out speed only delimits "lock time above cut-out"; the scenario file names it.
    if not scenario:
        return DEFAULT_CUTOUT
    try:
        from moto_brake_sim.scenario import load_scenario

        return float(load_scenario(scenario).cutout_speed)
    except Exception:  # a bag from elsewhere: fall back to the default
        return DEFAULT_CUTOUT


def evaluate_bags(bags: list[Path | str], namespace: str = "/moto",
                  partial: bool = False) -> tuple[list[BagRun], dict]:
    """Figures per bag and J_norm (36) across them, keyed by a unique label per bag.
    A bag that is not a whole run is a BagError unless ``partial``; then its figures carry
    ``"partial": [reasons]``."""
    runs = []
    for bag in bags:
        record, reasons = record_from_bag(bag, namespace, partial)
        figures = evaluate(record)
        figures.update(estimation_figures(record, _wheelbase()))
        if reasons:
            figures["partial"] = list(reasons)
        runs.append(BagRun(Path(bag), record, figures, reasons))
    labels = run_labels(runs)
    jnorm = normalise({labels[i]: run.figures for i, run in enumerate(runs)})
    for i, run in enumerate(runs):
        run.figures["label"] = labels[i]
        run.figures["bag"] = str(run.path)
        run.figures["jnorm"] = jnorm[labels[i]]
    return runs, jnorm


def run_labels(runs: list[BagRun]) -> list[str]:
    """Controller names as labels; the bag's name is added where two runs share one."""
    names = [run.record.controller or run.path.name for run in runs]
    return [name if names.count(name) == 1 else f"{name} ({run.path.name})"
            for name, run in zip(names, runs)]
