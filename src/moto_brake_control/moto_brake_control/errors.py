"""Errors of the control library.

`ControllerConfigError` is a `ValueError`; when the simulator package is importable
it is also a `moto_brake_sim.errors.ConfigError`, so one ``except ConfigError``
catches bad configuration of any package.
"""
from __future__ import annotations

try:  # the shared base lives in the sim package; the controller must not need it
    from moto_brake_sim.errors import ConfigError as _Base
except Exception:  # pragma: no cover - depends on what is installed
    _Base = None


if _Base is not None:
    class _ConfigBase(_Base):
        def __init__(self, source: str, text: str):
            _Base.__init__(self, source or "<controller config>", None, None, text)
else:
    class _ConfigBase(ValueError):
        def __init__(self, source: str, text: str):
            ValueError.__init__(self, f"{source or '<controller config>'}: {text}")


class ControllerConfigError(_ConfigBase):
    """A controller configuration breaks a rule; ``reasons`` lists every violation.

    Each reason names the field, the value and the rule, e.g.
    ``fs_sosm.front.V[1] = 800 violates (17): V_i > max(...) = 1234.5``.
    """

    def __init__(self, reasons, source: str = ""):
        if isinstance(reasons, str):
            reasons = [reasons]
        self.reasons = list(reasons)
        self.source = source
        _ConfigBase.__init__(self, source, "; ".join(self.reasons))
