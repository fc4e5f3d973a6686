"""Errors raised by the simulator core.

``ConfigError`` is the single error a bad configuration file produces: it names the
file, the field, the offending value and the rule, so the user can fix the YAML
without reading a traceback. ``ModelError`` means the physical state became invalid
(NaN/inf or a violated invariant) and carries the time and the state.
"""
from __future__ import annotations

from typing import Any, Mapping


class ConfigError(ValueError):
    """A configuration value broke a rule.

    ``str(err)`` reads ``<file>: <field> = <value>: <rule>``.
    """

    def __init__(self, file: Any, field: str | None, value: Any, rule: str):
        self.file = str(file) if file is not None else "<config>"
        self.field = field
        self.value = value
        self.rule = rule
        if field is None:
            msg = f"{self.file}: {rule}"
        else:
            msg = f"{self.file}: {field} = {value!r}: {rule}"
        super().__init__(msg)


class ModelError(RuntimeError):
    """The model state became invalid; ``t`` and ``state`` say when and what."""

    def __init__(self, message: str, t: float, state: Mapping[str, float]):
        self.t = t
        self.state = dict(state)
        shown = ", ".join(f"{k}={v!r}" for k, v in self.state.items())
        super().__init__(f"t = {t:.6f} s: {message} [{shown}]")
