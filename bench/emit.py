"""The benchmarks' one output rule: the report as indented JSON on stdout, and to a file
if asked (``--json FILE``)."""
from __future__ import annotations

import json
from pathlib import Path


def emit(report: dict, json_path: Path | None) -> None:
    text = json.dumps(report, indent=2)
    print(text)
    if json_path:
        json_path.write_text(text + "\n")
