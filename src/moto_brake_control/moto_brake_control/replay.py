"""Replay recorded controller inputs into a fresh controller and compare its commands.

The regression check behind ``moto-brake replay-check``: a bag holds each controller's
effective configuration (``controller_config/<wheel>``, the document of
:func:`config_document`), the sensor samples and set-points it answered and the commands it
sent. Feeding the same inputs to a new :class:`SlipController` must give the same
commands, float for float, unless the controller code or a gain changed. A controller
that ran the estimators (:mod:`.node_estimation`) also documents its ``speed_source`` and
the estimators' ``vehicle``; its replay runs them on the recorded IMU and both wheel speeds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Mapping

import yaml

from .config import (ControllerConfig, check_controller_config, config_from_parameters,
                     to_parameters)
from .controller import SlipController

DOCUMENT_VERSION = 1


def config_document(config: ControllerConfig, wheel: str, wheel_radius: float,
                    speed_source: str = "measured", vehicle=None, name: str = "") -> str:
    """YAML of everything needed to rebuild one wheel's controller (``vehicle``: the
    estimators' `EstimatorVehicle`, for a controller that runs them), and what it is called
    (``name``, `config.config_label`; a bag's evaluation names its run so)."""
    doc = {"version": DOCUMENT_VERSION, "wheel": wheel, "wheel_radius": float(wheel_radius),
           "parameters": to_parameters(config)}
    if name:
        doc["name"] = name
    if vehicle is not None:
        doc["speed_source"] = speed_source
        doc["vehicle"] = {k: float(v) for k, v in vehicle._asdict().items()}
    return yaml.safe_dump(doc, sort_keys=True)


def name_from_document(text: str) -> str:
    """The controller's name a document gives ('' for one written before it did, or for
    text that is no such document)."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError:
        return ""
    name = doc.get("name", "") if isinstance(doc, dict) else ""
    return name if isinstance(name, str) else ""


def estimation_from_document(text: str):
    """``(speed_source, EstimatorVehicle)`` of a controller that ran the estimators, else
    None."""
    doc = yaml.safe_load(text)
    if not isinstance(doc, dict) or "vehicle" not in doc:
        return None
    from .node_estimation import EstimatorVehicle
    return str(doc.get("speed_source", "measured")), EstimatorVehicle(**doc["vehicle"])


def config_from_document(text: str, overrides: Mapping | None = None
                         ) -> tuple[ControllerConfig, str, float]:
    """Inverse of :func:`config_document`; ``overrides`` replace flat parameters, and the
    result is then refused (`ControllerConfigError`) unless it passes the validation."""
    doc = yaml.safe_load(text)
    if not isinstance(doc, dict) or doc.get("version") != DOCUMENT_VERSION:
        raise ValueError(f"controller configuration document: expected version "
                         f"{DOCUMENT_VERSION}, got {doc!r:.80}")
    params = dict(doc["parameters"])
    params.update(overrides or {})
    config, wheel = config_from_parameters(params), doc["wheel"]
    if overrides:  # a changed gain must still satisfy (4)/(17)/(19) and its own range
        check_controller_config(config, source="--set " + ", ".join(overrides),
                                wheels=(wheel,))
    return config, wheel, float(doc["wheel_radius"])


@dataclass(frozen=True)
class RecordedSample:
    """One answered sample: the inputs the controller saw and the torque it sent."""
    sample: int
    wheel_speed: float
    vehicle_speed: float
    slip_setpoint: float
    valid: bool
    torque: float
    # what a controller with estimators also saw (node_estimation.NodeEstimation.step)
    wheel_valid: bool = True
    other_wheel_speed: float = math.nan
    other_valid: bool = False
    imu: tuple | None = None
    vehicle_valid: bool = True
    # the rider's demand the controller applied [N m] (input_check.rider_for; NaN: none)
    rider: float = math.nan


@dataclass(frozen=True)
class Divergence:
    sample: int
    recorded: float
    replayed: float

    def __str__(self) -> str:
        return (f"sample {self.sample}: recorded torque {self.recorded!r} N m, replayed "
                f"{self.replayed!r} N m (difference {self.replayed - self.recorded:+.6g})")


def first_divergence(config: ControllerConfig, wheel: str, wheel_radius: float,
                     samples: Iterable[RecordedSample], validate: bool = False,
                     retunes: Mapping[int, ControllerConfig] | None = None,
                     estimation=None) -> tuple[Divergence | None, int]:
    """Replay ``samples`` in order; the first command that differs, and how many matched.

    ``retunes`` maps a sample index to a configuration taken (as a live ``set_parameters``
    would) just before that sample; ``estimation``: ``(speed_source, vehicle)`` of
    :func:`estimation_from_document` for a controller that ran the estimators.
    """
    controller = SlipController(config, wheel, wheel_radius=wheel_radius, validate=validate)
    estimators = None
    if estimation is not None:
        from .node_estimation import NodeEstimation
        estimators = NodeEstimation(config, wheel, estimation[1], estimation[0])
    pending = dict(retunes or {})
    matched = 0
    for s in samples:
        if pending:
            for k in sorted(k for k in pending if k <= s.sample):
                controller.retune(pending.pop(k))
        if estimators is None:
            out = controller.step(s.wheel_speed, s.vehicle_speed, s.slip_setpoint, s.valid,
                                  s.rider)
        else:
            out = estimators.step(controller, s.wheel_speed, s.wheel_valid,
                                  s.other_wheel_speed, s.other_valid, s.imu, s.vehicle_speed,
                                  s.vehicle_valid, s.slip_setpoint, s.rider).output
        same = out.torque == s.torque or (math.isnan(out.torque) and math.isnan(s.torque))
        if not same:
            return Divergence(s.sample, s.torque, out.torque), matched
        matched += 1
    return None, matched
