#!/usr/bin/env python3
"""Rewrite the generated blocks of README.md from a demo run and a campaign's results.

    source env.sh && python scripts/readme_report.py --demo bags/demo/latest/report.json
    python scripts/readme_report.py --campaign runs/suite      # after `moto-brake campaign run`

A block sits between ``<!-- generated: NAME -->`` and ``<!-- end generated -->``:
``demo`` is the table `make demo` prints (from its ``report.json``; the README's figures
of the paper come from the same run), ``campaign SPEC``
(the campaign's name, e.g. ``campaign suite``) the per-controller table of
``moto-brake campaign report DIR`` and, below it, where the S-SOSM controllers do not beat
a baseline and by how much (`moto_brake_campaign.report.baseline_notes`), with the commit
the code was at; its CDF plot goes to ``docs/figures/campaign_<name>_cdf.png``. Only the
blocks asked for are rewritten; the text around them is the README's own.
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
END = "<!-- end generated -->"


def replace_block(text: str, name: str, body: str) -> str:
    """``text`` with the block ``name`` holding ``body``; one line saying why if absent."""
    begin = f"<!-- generated: {name} -->"
    pattern = re.compile(re.escape(begin) + r"\n.*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise SystemExit(f"readme_report: README.md has no block {begin!r} ... {END!r}")
    return pattern.sub(lambda _: f"{begin}\n{body.rstrip()}\n{END}", text, count=1)


def demo_block(report: Path) -> str:
    """The demo's table from its ``report.json``; the run's plots that the README shows
    (``docs/figures/fig*.png``) are copied from its ``plots/`` beside it."""
    from moto_brake_eval.report import format_table

    data = json.loads(report.read_text())
    for shown in (ROOT / "docs" / "figures").glob("fig*.png"):
        plot = report.parent / "plots" / shown.name
        if plot.exists():
            shutil.copyfile(plot, shown)
    return "```\n" + format_table(data["runs"]) + "\n```"


def revision() -> str:
    """The commit the figures come from (``+`` for a tree with changes other than the
    files this script writes)."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout
    head = git("rev-parse", "--short", "HEAD").strip() or "unknown"
    return head + ("+" if git("status", "--porcelain", "--untracked-files=no", "--", ".",
                                     ":!README.md", ":!docs/figures").strip() else "")


def campaign_block(results: Path) -> tuple[str, str]:
    """The block of the campaign in ``results`` and its CDF figure
    (``docs/figures/campaign_<name>_cdf.png``)."""
    from moto_brake_campaign.report import (baseline_notes, missing_figures_note, summarise,
                                            summary_table, write_plots)
    from moto_brake_campaign.results import read_results

    name = json.loads((results / "campaign.json").read_text())["name"]
    table = read_results(results)
    summary = summarise(table, name)
    notes = baseline_notes(summary)
    body = "\n".join(summary_table(summary))
    for line in missing_figures_note(summary):
        body += "\n\n" + line
    if notes:
        body += "\n\nWhere S-SOSM does not beat a baseline:\n\n" + "\n".join(notes)
    body += f"\n\n(Written at commit {revision()} from a run of {summary['cases']} cases.)"
    with tempfile.TemporaryDirectory() as tmp:
        for plot in write_plots(table, tmp):
            if plot.name == "cdf_distance_ratio.png":
                shutil.copyfile(plot, ROOT / "docs" / "figures" / f"campaign_{name}_cdf.png")
    return f"campaign {name}", body


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--demo", type=Path, metavar="REPORT_JSON",
                    help="report.json of a `make demo` run")
    ap.add_argument("--campaign", type=Path, nargs="*", default=[], metavar="DIR",
                    help="results directories of `moto-brake campaign run`")
    ap.add_argument("--readme", type=Path, default=ROOT / "README.md")
    args = ap.parse_args(argv)
    text = args.readme.read_text()
    if args.demo:
        text = replace_block(text, "demo", demo_block(args.demo))
    for results in args.campaign:
        text = replace_block(text, *campaign_block(results))
    args.readme.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
