"""Errors of the control library.

`ControllerConfigError` is a `ValueError` naming every rule a controller configuration
breaks; the command line and the nodes report it in one line, like the simulator's
``ConfigError`` (also a `ValueError`).
"""
from __future__ import annotations


class ControllerConfigError(ValueError):
    """A controller configuration breaks a rule; ``reasons`` lists every violation.

    Each reason names the field, the value and the rule, e.g.
    ``front.alpha_star[1] = 1.5 must be in (0, 1]``.
    """

    def __init__(self, reasons, source: str = ""):
        if isinstance(reasons, str):
            reasons = [reasons]
        self.reasons = list(reasons)
        self.source = source
        ValueError.__init__(self, f"{source or '<controller config>'}: " + "; ".join(self.reasons))
