"""Errors of the control library.

`ControllerConfigError` is a `ValueError` (and, when the simulator package is
importable, also its `ConfigError`) so that callers that catch configuration
errors of any package with one ``except`` keep working.
"""
from __future__ import annotations

try:  # the shared base lives in the sim package; the controller must not need it
    from moto_brake_sim.errors import ConfigError as _Base
except Exception:  # pragma: no cover - depends on what is installed
    _Base = ValueError


class ControllerConfigError(_Base):
    """A controller configuration breaks a rule; ``reasons`` lists every violation.

    Each reason names the field, the value and the rule, e.g.
    ``fs_sosm.front.V[1] = 800 violates (17): V_i > max(...) = 1234.5``.
    """

    def __init__(self, reasons, source: str = ""):
        if isinstance(reasons, str):
            reasons = [reasons]
        self.reasons = list(reasons)
        self.source = source
        head = f"{source}: " if source else ""
        super().__init__(head + "; ".join(self.reasons))
