"""Resolve requirements.in into the pinned requirements.txt (``make lock``).

pip's resolution report lists the distributions PyPI serves; ``pip freeze`` would also list
the metadata directories that ROS wheels install inside themselves, which PyPI does not serve.
"""
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        report = Path(tmp) / "report.json"
        subprocess.run([sys.executable, "-m", "pip", "install", "--dry-run", "--ignore-installed",
                        "--quiet", "--report", str(report), "-r", str(ROOT / "requirements.in")],
                       check=True)
        installs = json.loads(report.read_text())["install"]
    pins = {}
    for item in installs:
        meta = item["metadata"]
        extras = item.get("requested_extras") or []
        name = meta["name"] + (f"[{','.join(sorted(extras))}]" if extras else "")
        pins[name.lower()] = f"{name}=={meta['version']}"
    lines = ["# Pinned environment for moto-brake: `make lock` regenerates it from requirements.in.",
             "# Python 3.11 (the ABI of the ROS 2 Jazzy wheels)."]
    lines += sorted(pins.values(), key=str.lower)
    (ROOT / "requirements.txt").write_text("\n".join(lines) + "\n")
    print(f"requirements.txt: {len(pins)} pinned distributions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
