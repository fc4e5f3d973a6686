"""Run the cases of a campaign that are not stored yet, serially or on Dask distributed.

Engine: by default a ``distributed.LocalCluster`` with one single-threaded worker process
per core, bound to 127.0.0.1 and without dashboard (the scheduler's small HTTP server for
health checks listens on 127.0.0.1 too), started and stopped here; with
``scheduler="tcp://HOST:PORT"`` an existing cluster (its workers need only the installed
packages: a case carries the resolved scenario, vehicle and controller YAML). ``serial``
runs in this process (tests, debugging). Rows go to the `ResultStore` as cases finish,
so a re-run resumes and a kill loses only the cases in flight. A resumed run skips the
cases stored ``ok`` and runs the ``failed`` and ``timed-out`` ones again (a kill, a lost
worker, an overloaded machine or a fixed bug may have caused them); their new rows replace
the stale ones.
"""
from __future__ import annotations

import logging
import os
import re
import sys
import warnings
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from moto_brake_sim.errors import ConfigError

from .case import base_row, case_data, road_spec, run_case
from .cases import Case, generate
from .results import ResultStore
from .spec import CampaignSpec

_ADDRESS = re.compile(r"^tcp://[^\s:/]+:\d{1,5}$")


@dataclass
class RunSummary:
    total: int
    skipped: int       # stored ok before this run
    ran: int
    statuses: dict
    retried: int = 0   # stored failed / timed-out before this run, run again


def check_scheduler(address: str) -> str:
    if not _ADDRESS.match(address or ""):
        raise ConfigError("--scheduler", "--scheduler", address, "must be tcp://HOST:PORT")
    return address


@contextmanager
def dask_client(scheduler: str | None = None, workers: int | None = None):
    """A ``distributed.Client``: to ``scheduler``, or to a LocalCluster started here."""
    from distributed import Client, LocalCluster
    if scheduler:
        client = Client(check_scheduler(scheduler), timeout="30s")
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or os.cpu_count() or 1
    with warnings.catch_warnings():
        # the scheduler's HTTP server (health/metrics, no dashboard) says so when 8787 is
        # taken, e.g. by a second campaign, and takes a free port on 127.0.0.1 instead
        warnings.filterwarnings("ignore", message=".*already in use.*")
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               silence_logs=logging.ERROR)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def _progress(total: int, initial: int, enabled: bool | None):
    from tqdm import tqdm
    quiet = not sys.stderr.isatty() if enabled is None else not enabled
    return tqdm(total=total, initial=initial, unit="case", disable=quiet, dynamic_ncols=True,
                smoothing=0.1)


def _lost_row(case: Case, exc: BaseException) -> dict:
    row = base_row(case)
    row["message"] = f"{type(exc).__name__}: {str(exc).strip().splitlines()[0] if str(exc).strip() else ''}"
    return row


def expected_cost(case: Case, roads: dict) -> float:
    """Simulated time a case will roughly need: its stop time at the lowest peak friction
    it can meet, ``v0 / (g min mu_peak)``, capped at ``t_max`` (0 if that cannot be told:
    such a case mostly fails at once). Used to hand out the long cases first, so no
    worker is left with a long one at the end (longest-processing-time-first)."""
    try:
        data, _ = case_data(case.spec, case.values, case.block_spec, case.sensor_seed)
        road = road_spec(data["road"])
        names = [road] if isinstance(road, str) else [seg["road"] for seg in road]
        mu = min(roads[n].peak_mu for n in names)
        return min(float(data.get("t_max", 10.0)), float(data["v0"]) / (9.81 * max(mu, 1e-3)))
    except Exception:
        return 0.0


def run_campaign(spec: CampaignSpec, out_dir: str | Path, scheduler: str | None = None,
                 workers: int | None = None, serial: bool = False,
                 progress: bool | None = None, batch: int | None = None,
                 run=run_case) -> RunSummary:
    """Run the missing cases of ``spec`` into ``out_dir``; returns counts by status."""
    cases = generate(spec)
    store = ResultStore(out_dir, spec, len(cases), batch=batch or 50)
    stored = store.stored_statuses()
    # resume: only an ok row is final; a failed / timed-out case runs again
    todo = [c for c in cases if stored.get(c.case_id) != "ok"]
    retried = sum(1 for c in todo if c.case_id in stored)
    statuses: dict = {}
    bar = _progress(len(cases), len(cases) - len(todo), progress)

    def keep(row: dict) -> None:
        store.add(row)
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
        bar.update(1)

    try:
        if not todo:
            pass
        elif serial:
            for case in todo:
                keep(run(case))
        else:
            from distributed import as_completed
            from moto_brake_sim.params import load_roads
            roads = load_roads()
            todo.sort(key=lambda c: (-expected_cost(c, roads), c.case_id))
            with dask_client(scheduler, workers) as client:
                futures = client.map(run, todo, pure=False,
                                     key=[f"case-{spec.digest}-{c.case_id}" for c in todo])
                by_key = {f.key: c for f, c in zip(futures, todo)}
                for fut in as_completed(futures):
                    try:
                        row = fut.result()
                    except Exception as exc:
                        row = _lost_row(by_key[fut.key], exc)
                    keep(row)
                    fut.release()
    finally:
        bar.close()
        store.close()
    return RunSummary(len(cases), len(cases) - len(todo), sum(statuses.values()), statuses,
                      retried)
