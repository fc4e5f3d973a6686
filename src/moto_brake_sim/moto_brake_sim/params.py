"""Typed, immutable parameters loaded from YAML: the vehicle and the roads.

``load_vehicle()`` reads ``config/vehicle.yaml`` (or a given path) into a frozen
:class:`VehicleParams`; ``load_roads()`` reads ``config/roads.yaml`` into a dict of
:class:`BurckhardtRoad` (eq. (24)). Every value is checked on load; a bad file gives
one :class:`ConfigError` naming the file, the field, the value and the rule.
Unknown keys are refused (typo protection).
"""
from __future__ import annotations

import bisect
import math
import re
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Iterator, Mapping

from . import yamlio
from .errors import ConfigError
from .paths import config_file
from .tyre import BurckhardtRoad

__all__ = ["VehicleParams", "BurckhardtRoad", "RoadProfile", "load_vehicle", "load_roads",
           "road_profile_from_spec", "static_loads"]


def _p(section: str, default: float, lo: float | None, hi: float | None = None,
       lo_open: bool = True, hi_open: bool = False, unit: str = "", doc: str = ""):
    return field(default=default, metadata=dict(section=section, lo=lo, hi=hi,
                                                lo_open=lo_open, hi_open=hi_open,
                                                unit=unit, doc=doc))


@dataclass(frozen=True)
class VehicleParams:
    """Vehicle parameters (SI units). Defaults: Cossalter, *Motorcycle Dynamics*,
    Table 7.2, sport-tourer with rider; the rest as documented in ``docs/model.md``.

    ``l_r`` / ``l_f`` are the horizontal distances from the centre of mass to the rear /
    front contact point, so the static front load is ``m g l_r / l`` (eq. (25)).
    """

    name: str = "vehicle"
    # chassis (eq. (20), (25))
    mass: float = _p("chassis", 270.0, 0.0, 2000.0, unit="kg")
    wheelbase: float = _p("chassis", 1.448, 0.5, 3.0, unit="m")
    l_f: float = _p("chassis", 0.760, 0.0, 3.0, unit="m", doc="CoG to front contact")
    l_r: float = _p("chassis", 0.688, 0.0, 3.0, unit="m", doc="CoG to rear contact")
    h: float = _p("chassis", 0.640, 0.0, 2.0, unit="m", doc="CoG height")
    g: float = _p("chassis", 9.81, 1.0, 30.0, unit="m/s^2")
    # wheels (eq. (20))
    J_f: float = _p("wheels", 0.600, 0.0, 10.0, unit="kg m^2")
    J_r: float = _p("wheels", 0.800, 0.0, 10.0, unit="kg m^2")
    r_f: float = _p("wheels", 0.294, 0.1, 0.6, unit="m")
    r_r: float = _p("wheels", 0.299, 0.1, 0.6, unit="m")
    # brakes and actuator (Sec. V: first-order, 10 Hz)
    T_max_f: float = _p("brakes", 2500.0, 0.0, 20000.0, unit="N m")
    T_max_r: float = _p("brakes", 1200.0, 0.0, 20000.0, unit="N m")
    actuator_bandwidth_hz: float = _p("brakes", 10.0, 0.0, 1000.0, unit="Hz")
    actuator_delay_s: float = _p("brakes", 0.0, 0.0, 0.5, lo_open=False, unit="s")
    # tyre relaxation lengths
    sigma_f: float = _p("tyres", 0.20, 0.0, 2.0, unit="m")
    sigma_r: float = _p("tyres", 0.20, 0.0, 2.0, unit="m")
    # pitch-heave suspension (vertical wheel rates)
    k_f: float = _p("suspension", 16000.0, 0.0, 1.0e6, unit="N/m")
    c_f: float = _p("suspension", 1400.0, 0.0, 1.0e5, lo_open=False, unit="N s/m")
    k_r: float = _p("suspension", 22000.0, 0.0, 1.0e6, unit="N/m")
    c_r: float = _p("suspension", 1800.0, 0.0, 1.0e5, lo_open=False, unit="N s/m")
    I_pitch: float = _p("suspension", 85.0, 0.0, 1000.0, unit="kg m^2")
    # aerodynamic drag (used when the model runs with drag=True)
    rho_air: float = _p("aero", 1.2, 0.0, 2.0, lo_open=False, unit="kg/m^3")
    CdA: float = _p("aero", 0.50, 0.0, 5.0, lo_open=False, unit="m^2")

    def __post_init__(self):
        _validate_vehicle({n: getattr(self, n) for n in _NAMES}, "<VehicleParams>")

    # Derived quantities used throughout (eq. (25)).
    @property
    def W_f(self) -> float:
        """Static front load ``m g l_r / l`` [N]."""
        return self.mass * self.g * self.l_r / self.wheelbase

    @property
    def W_r(self) -> float:
        """Static rear load ``m g l_f / l`` [N]."""
        return self.mass * self.g * self.l_f / self.wheelbase

    @property
    def actuator_tau(self) -> float:
        """Actuator time constant ``1 / (2 pi f_c)`` [s]."""
        return 1.0 / (2.0 * math.pi * self.actuator_bandwidth_hz)

    @property
    def drag_coefficient(self) -> float:
        """``0.5 rho CdA``: drag force = this * v^2 [N s^2/m^2]."""
        return 0.5 * self.rho_air * self.CdA

    @property
    def rear_lift_deceleration(self) -> float:
        """Deceleration magnitude at which the static rear load (25) reaches 0: g l_f / h."""
        return self.g * self.l_f / self.h

    def replace(self, **changes: Any) -> "VehicleParams":
        values = {n: getattr(self, n) for n in _NAMES}
        values.update(changes)
        return VehicleParams(**values)


def static_loads(vehicle: VehicleParams, a: float) -> tuple[float, float]:
    """Normal loads (25) at longitudinal acceleration ``a`` (< 0 braking), clipped at 0.

    With a wheel unloaded the other carries the whole weight (vertical balance).
    """
    dF = vehicle.mass * vehicle.h / vehicle.wheelbase * a
    Fz_f = vehicle.W_f - dF
    Fz_r = vehicle.W_r + dF
    if Fz_r < 0.0:
        return vehicle.mass * vehicle.g, 0.0
    if Fz_f < 0.0:
        return 0.0, vehicle.mass * vehicle.g
    return Fz_f, Fz_r


_SECTIONS: dict[str, list] = {}
for _f in fields(VehicleParams):
    if "section" in _f.metadata:
        _SECTIONS.setdefault(_f.metadata["section"], []).append(_f)
# the field names, and (name, file key, bounds) of each number field: taken from the
# fields once (a campaign case builds a vehicle; `fields()` costs more than a check)
_NAMES = tuple(f.name for f in fields(VehicleParams))
_CHECKS = tuple((f.name, f"{f.metadata['section']}.{f.name}", f.metadata["lo"],
                 f.metadata["hi"], f.metadata["lo_open"], f.metadata["hi_open"])
                for f in fields(VehicleParams) if "section" in f.metadata)


def _validate_vehicle(values: Mapping[str, Any], file: Any) -> None:
    for name, key, lo, hi, lo_open, hi_open in _CHECKS:
        yamlio.number(values[name], file, key, lo=lo, hi=hi, lo_open=lo_open,
                      hi_open=hi_open)
    l, lf, lr = values["wheelbase"], values["l_f"], values["l_r"]
    if abs(lf + lr - l) > 1e-6 * max(1.0, l):
        raise ConfigError(file, "chassis.wheelbase", l,
                          f"geometry inconsistent: l_f + l_r = {lf} + {lr} = {lf + lr:.6g} "
                          f"must equal the wheelbase")


def load_vehicle(path: Path | str | None = None) -> VehicleParams:
    """Read a vehicle YAML file (default ``config/vehicle.yaml``).

    Layout: optional ``name`` / ``description`` / ``sources`` and the sections
    ``chassis, wheels, brakes, tyres, suspension, aero`` whose keys are the
    :class:`VehicleParams` fields. Omitted fields keep their documented defaults.
    """
    path = Path(path) if path is not None else config_file("vehicle.yaml")
    data = yamlio.load_yaml(path)
    yamlio.check_keys(data, ["name", "description", "sources", *_SECTIONS], path, "")
    values: dict[str, Any] = {}
    if "name" in data:
        values["name"] = yamlio.string(data["name"], path, "name")
    for section, flist in _SECTIONS.items():
        if section not in data:
            continue
        sec = data[section]
        if sec is None:
            continue
        yamlio.check_keys(sec, [f.name for f in flist], path, section)
        for f in flist:
            if f.name in sec:
                md = f.metadata
                values[f.name] = yamlio.number(sec[f.name], path, f"{section}.{f.name}",
                                               lo=md["lo"], hi=md["hi"],
                                               lo_open=md["lo_open"], hi_open=md["hi_open"])
    merged: dict[str, Any] = {f.name: f.default for f in fields(VehicleParams)}
    merged.update(values)
    _validate_vehicle(merged, path)
    return VehicleParams(**merged)


_NAME_RE = re.compile(r"^[a-z][a-z0-9_]*$")


def wheel_radii(vehicle: VehicleParams) -> dict[str, float]:
    """Rolling radius [m] per wheel: the ``wheel_radius`` parameter of each slip controller."""
    return {"front": vehicle.r_f, "rear": vehicle.r_r}


def load_roads(path: Path | str | None = None) -> dict[str, BurckhardtRoad]:
    """Read the Burckhardt road table (default ``config/roads.yaml``).

    Layout: ``roads: {<name>: {theta1, theta2, theta3, description?}}``.
    Rules: theta1 > 0, theta2 > 0, theta3 >= 0, peak mu within (0, 2].
    """
    path = Path(path) if path is not None else config_file("roads.yaml")
    data = yamlio.load_yaml(path)
    yamlio.check_keys(data, ["roads", "description", "sources"], path, "", required=["roads"])
    table = data["roads"]
    if not isinstance(table, dict) or not table:
        raise ConfigError(path, "roads", table, "must be a non-empty mapping name -> parameters")
    roads: dict[str, BurckhardtRoad] = {}
    for name, spec in table.items():
        prefix = f"roads.{name}"
        if not isinstance(name, str) or not _NAME_RE.match(name):
            raise ConfigError(path, prefix, name, "road name must match [a-z][a-z0-9_]*")
        yamlio.check_keys(spec, ["theta1", "theta2", "theta3", "description"], path, prefix,
                          required=["theta1", "theta2", "theta3"])
        t1 = yamlio.number(spec["theta1"], path, prefix + ".theta1", lo=0.0, hi=5.0, lo_open=True)
        t2 = yamlio.number(spec["theta2"], path, prefix + ".theta2", lo=0.0, hi=1.0e4,
                           lo_open=True)
        t3 = yamlio.number(spec["theta3"], path, prefix + ".theta3", lo=0.0, hi=5.0)
        road = BurckhardtRoad(name, t1, t2, t3)
        if not 0.0 < road.peak_mu <= 2.0:
            raise ConfigError(path, prefix, dict(spec),
                              f"peak friction {road.peak_mu:.4g} must be within (0, 2]")
        roads[name] = road
    return roads


@dataclass(frozen=True)
class RoadProfile:
    """Road surface as a function of distance travelled.

    ``segments``: tuple of ``(x_start_m, BurckhardtRoad)``, strictly increasing, the
    first starting at 0; segment i holds for ``x_start_i <= x < x_start_{i+1}``.
    """

    segments: tuple

    def __post_init__(self):
        segs = tuple((float(x), r) for x, r in self.segments)
        if not segs:
            raise ConfigError("<RoadProfile>", "segments", segs, "needs at least one segment")
        if segs[0][0] != 0.0:
            raise ConfigError("<RoadProfile>", "segments[0].from_x", segs[0][0],
                              "the first segment must start at x = 0")
        for i in range(1, len(segs)):
            if not segs[i][0] > segs[i - 1][0]:
                raise ConfigError("<RoadProfile>", f"segments[{i}].from_x", segs[i][0],
                                  "segment starts must be strictly increasing")
        for i, (_, r) in enumerate(segs):
            if not isinstance(r, BurckhardtRoad):
                raise ConfigError("<RoadProfile>", f"segments[{i}].road", r,
                                  "must be a BurckhardtRoad")
        object.__setattr__(self, "segments", segs)

    @classmethod
    def uniform(cls, road: BurckhardtRoad) -> "RoadProfile":
        return cls(((0.0, road),))

    @property
    def starts(self) -> tuple[float, ...]:
        return tuple(x for x, _ in self.segments)

    def index_at(self, x: float) -> int:
        return max(0, bisect.bisect_right(self.starts, x) - 1)

    def road_at(self, x: float) -> BurckhardtRoad:
        return self.segments[self.index_at(x)][1]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(r.name for _, r in self.segments)


def road_profile_from_spec(spec: Any, roads: Mapping[str, BurckhardtRoad], file: Any,
                           field_name: str = "road") -> RoadProfile:
    """A road name, or a list of ``{from_x: <m>, road: <name>}`` segments."""
    def lookup(name: Any, fld: str) -> BurckhardtRoad:
        if not isinstance(name, str) or name not in roads:
            raise ConfigError(file, fld, name,
                              f"unknown road (known: {', '.join(sorted(roads))})")
        return roads[name]

    if isinstance(spec, str):
        return RoadProfile.uniform(lookup(spec, field_name))
    if not isinstance(spec, list) or not spec:
        raise ConfigError(file, field_name, spec,
                          "must be a road name or a non-empty list of {from_x, road} segments")
    segs = []
    last = None
    for i, seg in enumerate(spec):
        fld = f"{field_name}[{i}]"
        yamlio.check_keys(seg, ["from_x", "road"], file, fld, required=["from_x", "road"])
        x = yamlio.number(seg["from_x"], file, fld + ".from_x", lo=0.0)
        if i == 0 and x != 0.0:
            raise ConfigError(file, fld + ".from_x", seg["from_x"],
                              "the first segment must start at 0")
        if last is not None and not x > last:
            raise ConfigError(file, fld + ".from_x", seg["from_x"],
                              "segment starts must be strictly increasing")
        last = x
        segs.append((x, lookup(seg["road"], fld + ".road")))
    return RoadProfile(tuple(segs))


def iter_param_docs() -> Iterator[tuple[str, str, Any, str, str]]:
    """(section, name, default, unit, doc) of every numeric vehicle parameter, in the
    order and sections of vehicle.yaml."""
    for f in fields(VehicleParams):
        if "section" in f.metadata:
            yield f.metadata["section"], f.name, f.default, f.metadata["unit"], f.metadata["doc"]
