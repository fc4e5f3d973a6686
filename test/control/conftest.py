import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
for pkg in ("moto_brake_sim", "moto_brake_control", "moto_brake_eval"):
    p = str(ROOT / "src" / pkg)
    if p not in sys.path:
        sys.path.insert(0, p)
