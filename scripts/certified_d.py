#!/usr/bin/env python3
"""Rewrite the certified-D table of docs/control.md from the shipped controller files.

    source env.sh && python scripts/certified_d.py

The block ``<!-- generated: certified D -->`` holds, per file and wheel, the largest
slip-rate bound D each region's alpha*, V are certified for by (4)/(19)/(17) over the
model's bounds (`moto_brake_eval.commands.design_gains.certified_table`); run it after a
change of the gains, the vehicle file or an envelope.
"""
from __future__ import annotations

from pathlib import Path

from readme_report import replace_block

from moto_brake_eval.commands.design_gains import certified_table

DOC = Path(__file__).resolve().parents[1] / "docs" / "control.md"

if __name__ == "__main__":
    DOC.write_text(replace_block(DOC.read_text(), "certified D", certified_table()))
    print(f"wrote {DOC}")
