"""Results of a campaign in its directory: Parquet parts, one row per case.

Layout of ``DIR``:

* ``campaign.yaml`` - the spec as given; ``campaign.json`` - its digest, case count,
  columns and the resolved spec (`CampaignSpec.to_doc`: base scenario data, vehicle,
  controller YAML), so `stored_spec` rebuilds every case from the directory alone; a
  re-run with another spec into the same directory is refused;
* ``parts/part-NNNNN.parquet`` - finished rows, each part written to a hidden temporary
  file and renamed into place (atomic: a reader never sees half a part);
* ``journal.jsonl`` - rows finished since the last part, one JSON line each, appended
  and flushed as each case completes; folded into a part every ``batch`` rows and at
  the end. A kill loses at most the cases in flight (a torn last line is ignored).

`read_results` joins parts and journal, sorted by case id; a case stored twice counts
once, by its newest row: killed between writing a part and clearing the journal (the same
row twice), or a ``failed`` / ``timed-out`` case that a resumed run ran again (parts are
numbered in write order and the journal comes after them, so the retry's row wins).
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
from moto_brake_sim.errors import ConfigError

from .case import factor_cell, figure_types
from .spec import CampaignSpec

_ARROW = {float: pa.float64(), int: pa.int64(), bool: pa.bool_(), str: pa.string()}
BASE_COLUMNS = (("case_id", int), ("block", str), ("status", str), ("message", str),
                ("wall_time_s", float), ("sensor_seed", int))


def factor_types(spec: CampaignSpec) -> dict:
    """Column type of each factor: int when every value is a whole number (or an integer
    range), float when they are numbers, text otherwise (roads, controllers, policies)."""
    types: dict = {}
    for block in spec.blocks:
        for fac in block.factors:
            t: type
            if not fac.numeric or fac.name in ("road", "controller"):
                t = str
            elif fac.range is not None:
                t = int if fac.integer else float
            else:
                t = int if all(isinstance(v, int) for v in fac.values or ()) else float
            old = types.get(fac.name, t)
            types[fac.name] = t if old == t else (float if {old, t} == {int, float} else str)
    return types


def schema(spec: CampaignSpec) -> pa.Schema:
    cols = list(BASE_COLUMNS) + list(factor_types(spec).items()) + list(figure_types().items())
    return pa.schema([pa.field(name, _ARROW[t]) for name, t in cols])


def _cell(value, kind: pa.DataType):
    if value is None:
        return None
    if kind == pa.string():
        return value if isinstance(value, str) else factor_cell("", value)
    if kind == pa.float64():
        return float(value)
    if kind == pa.int64():
        return int(value)
    return bool(value)


def to_table(rows: list[dict], sch: pa.Schema) -> pa.Table:
    cols = {f.name: [_cell(r.get(f.name), f.type) for r in rows] for f in sch}
    return pa.table(cols, schema=sch)


class ResultStore:
    """Append rows of one campaign to ``DIR``; see the module docstring."""

    def __init__(self, out_dir: str | Path, spec: CampaignSpec, n_cases: int, batch: int = 50):
        self.dir = Path(out_dir)
        self.spec = spec
        self.schema = schema(spec)
        self.batch = max(1, int(batch))
        self.parts = self.dir / "parts"
        self.journal_path = self.dir / "journal.jsonl"
        meta_path = self.dir / "campaign.json"
        meta = {"name": spec.name, "digest": spec.digest, "cases": n_cases,
                "columns": self.schema.names, "spec": spec.to_doc()}
        if meta_path.is_file():
            old = json.loads(meta_path.read_text())
            if old.get("digest") != spec.digest:
                raise ConfigError(self.dir, None, None,
                                  f"holds results of another spec (digest {old.get('digest')}, "
                                  f"this spec {spec.digest}); give another --out")
        self.parts.mkdir(parents=True, exist_ok=True)
        _atomic_write(meta_path, json.dumps(meta, indent=1) + "\n")
        _atomic_write(self.dir / "campaign.yaml", spec.text or "")
        self._pending = len(_journal_rows(self.journal_path))
        # kept open for the store's life: one flushed line per finished case
        self._journal = open(self.journal_path, "a", encoding="utf-8")

    def stored_statuses(self) -> dict[int, str]:
        """Case id -> status of its stored row (the newest one where a case was run
        again: `read_results` keeps the last)."""
        table = read_results(self.dir)
        return dict(zip(table.column("case_id").to_pylist(),
                        table.column("status").to_pylist()))

    def add(self, row: dict) -> None:
        self._journal.write(json.dumps(row, allow_nan=True) + "\n")
        self._journal.flush()
        self._pending += 1
        if self._pending >= self.batch:
            self.compact()

    def compact(self) -> None:
        """Fold the journal into a new part (atomically), then clear it."""
        self._journal.flush()
        rows = _journal_rows(self.journal_path)
        if rows:
            n = len(list(self.parts.glob("part-*.parquet")))
            while (self.parts / f"part-{n:05d}.parquet").exists():
                n += 1
            tmp = self.parts / f".part-{n:05d}.parquet.tmp"
            pq.write_table(to_table(rows, self.schema), tmp)
            os.replace(tmp, self.parts / f"part-{n:05d}.parquet")
        self._journal.close()
        self._journal = open(self.journal_path, "w", encoding="utf-8")
        self._pending = 0

    def close(self) -> None:
        self.compact()
        self._journal.close()


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _journal_rows(path: Path) -> list[dict]:
    if not path.is_file():
        return []
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue  # a line torn by a kill: that case was in flight
    return rows


def read_results(out_dir: str | Path) -> pa.Table:
    """Every stored row of the campaign in ``out_dir`` (parts + journal), by case id."""
    d = Path(out_dir)
    meta_path = d / "campaign.json"
    if not meta_path.is_file():
        raise ConfigError(d, None, None, "no campaign results here (campaign.json missing)")
    tables = [pq.read_table(p) for p in sorted((d / "parts").glob("part-*.parquet"))]
    rows = _journal_rows(d / "journal.jsonl")
    if rows or not tables:
        tables.append(to_table(rows, schema(stored_spec(d))))
    table = pa.concat_tables(tables, promote_options="permissive")
    ids = table.column("case_id").to_pylist()
    last = {cid: i for i, cid in enumerate(ids)}
    keep = sorted(last.values(), key=lambda i: ids[i])
    return table.take(pa.array(keep, type=pa.int64()))


def stored_spec(out_dir: str | Path) -> CampaignSpec:
    """The spec of the campaign stored in ``out_dir``."""
    d = Path(out_dir)
    try:
        meta = json.loads((d / "campaign.json").read_text())
        text = (d / "campaign.yaml").read_text() if (d / "campaign.yaml").is_file() else ""
        return CampaignSpec.from_doc(meta["spec"], text)
    except (OSError, KeyError, TypeError, json.JSONDecodeError) as exc:
        raise ConfigError(d / "campaign.json", None, None,
                          f"not a readable campaign record ({exc})") from None


def comparable_rows(table: pa.Table) -> list[dict]:
    """The rows without the wall-clock columns, NaN as None: two runs of the same
    campaign (any engine, any workers) give equal lists."""
    from .case import TIMING_COLUMNS
    keep = [n for n in table.column_names if n not in TIMING_COLUMNS]
    return [{k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in table.select(keep).to_pylist()]
