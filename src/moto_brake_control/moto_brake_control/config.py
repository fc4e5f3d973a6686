"""Controller configuration: schema, YAML loading, validation, and the design envelope.

Files in ``config/controllers/*.yaml`` use the ROS 2 parameter-file format, what both
wheels share under ``/**`` and each wheel's own under its node::

    /**:
      ros__parameters:
        controller: fs_sosm
        speed_bands: [10.0, 18.0, 25.0]
        differentiator: {L: 400.0}
        design_envelope: {roads: dry_asphalt, slip_rate: [1.0], ...}
    /moto/slip_controller_front:
      ros__parameters: {V: [...], alpha_star: [...], T_max: 2000.0, ...}

Nested keys flatten to dotted ROS parameter names (``front.V``, ``differentiator.L``),
all scalars or homogeneous arrays, so a ``slip_controller`` node with a ``wheel``
parameter can declare every entry of `PARAMETERS` and build the same
`ControllerConfig` through `config_from_parameters`.

Per-region lists are ordered like the regions: index 0 = outermost region = the
fastest speed band (v > 25 m/s), matching ``SlipControllerState.region``.

`validate_controller_config` is pure (no I/O): it returns every reason a config is
refused, so the node can answer a ``set_parameters`` request with them. The bounds of
the design inequalities come from the model over ``design_envelope`` (`design`).
"""
from __future__ import annotations

import dataclasses
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from . import baseline_config, schema
from .errors import ControllerConfigError
from .names import BASELINES, CONTROLLERS, WHEELS
from .partition import box_violations, speed_band_violations
from .schema import ParamSpec, param

# equation that states the (alpha*, V) conditions of each controller kind (design.certify)
CONDITION_EQ = {"sosm": "(4)", "gs_sosm": "(19)", "fs_sosm": "(17)"}
PARTITIONS = ("speed", "box")
CUTOUT_MODES = ("hold", "release")


REGIONS = "one per region (index 0 = outermost / fastest band)"


@dataclass(frozen=True)
class OuterConfig:
    """Outer region Z1 bounds and law parameters, (8), (13)-(15)."""
    G11: float = param(0.005, "lower bound of g in Z1, (8)", lo=1e-9, hi=1e3)
    G21: float = param(0.2, "upper bound of g in Z1, (8); >= G11", lo=1e-9, hi=1e3)
    F1: tuple = param((20.0, 0.0, 40.0), "F1(z) = F1[0] + F1[1]|z1| + F1[2]|z2|, (8)",
                      lo=0.0, size=3)
    nu: float = param(1.0, "nu of (13)", lo=1e-9, hi=1e9)
    eta: float = param(1.0, "eta of (15)", lo=1e-9, hi=1e9)
    pi: float = param(1.2, "pi > 1 of (15)", lo=1.0, hi=1e3, lo_open=True)


@dataclass(frozen=True)
class WheelConfig:
    """Per-wheel parameters; V, alpha_star and the bounds G1, G2, F are per region."""
    T_max: float = param(2000.0, "torque limit of the clamped integrator", "N m", lo=1.0, hi=1e5)
    V: tuple = param((3000.0,), "gain V_i per region, (3)/(16)/(18)", "N m/s", lo=0.0, hi=1e7,
                     lo_open=True, length=REGIONS)
    # (0, 1] is the law's own range (3); below 3 G1/G2 is part of (4)/(17)/(19), which
    # design.certify checks with the bounds of the model over the design envelope
    alpha_star: tuple = param((0.5,), "modulation alpha*_i per region, (3); certified when "
                              "below 3 G1_i/G2_i, (4)", lo=0.0, hi=1.0, lo_open=True,
                              length=REGIONS + "; gs_sosm: one for all")
    # optional: the bounds are computed from the model over `design_envelope`; stated
    # ones must hold for the model there (design.stated_bound_violations)
    G1: tuple = param((), "lower bound of h = r/(J v) per region; none: from the model",
                      "1/(N m s)", lo=0.0, lo_open=True, empty=True,
                      length=REGIONS + " or 1 for all")
    G2: tuple = param((), "upper bound of h per region; none: from the model", "1/(N m s)",
                      lo=0.0, lo_open=True, empty=True, length=REGIONS + " or 1 for all")
    F: tuple = param((), "bound of phi (32) per region; none: from the model", "1/s^2",
                     lo=0.0, empty=True, length=REGIONS + " or 1 for all")
    outer: OuterConfig = field(default_factory=OuterConfig)


# D of the design envelope: the slip moved by a 0.05 step of the paper's set-point protocol
# (Sec. V) within 50 ms, i.e. the rate of the set-point tracking the law is there for; the
# physical limit of any braking state, h (T_max + r Fz mu) by (26)/(35), is 10-1000 1/s
DEFAULT_SLIP_RATE = 1.0


@dataclass(frozen=True)
class DesignEnvelope:
    """The operating envelope over which `design` bounds g = h (31) and f = phi (32) of
    each region from the model (vehicle file, roads) and checks (4)/(17)/(19): the
    region's speed band within [v_min_design, v_max_design], both slips in [slip_min,
    slip_max], |dlambda/dt| <= slip_rate (the inner regions bound the state, (7), (11)),
    the roads named. What it certifies: docs/control.md, "What the bounds certify"."""
    roads: str = param("dry_asphalt", "roads (names in roads.yaml, comma-separated) the "
                       "envelope covers")
    slip_min: float = param(0.0, "smallest slip of the envelope", lo=0.0, hi=1.0, hi_open=True)
    slip_max: float = param(0.25, "largest slip of the envelope", lo=0.0, hi=1.0,
                            lo_open=True)
    slip_rate: tuple = param((DEFAULT_SLIP_RATE,), "D: |dlambda/dt| bound in the inner "
                             "regions", "1/s", lo=0.0, hi=1e6, lo_open=True,
                             length=REGIONS + " or 1 for all")
    outer_slip_rate: float = param(10.0, "|dlambda/dt| of the other wheel in Z1 (F1_0 term)",
                                   "1/s", lo=0.0, hi=1e6)
    setpoint_accel: float = param(0.0, "bound of |d2 lambda*/dt2|; 0: piecewise-constant "
                                  "set-points", "1/s^2", lo=0.0, hi=1e6)

    @property
    def road_names(self) -> tuple[str, ...]:
        return tuple(n.strip() for n in self.roads.split(",") if n.strip())

    def slip_rate_of(self, region: int) -> float:
        """D of ``region`` (one value: all regions)."""
        return self.slip_rate[region] if len(self.slip_rate) > 1 else self.slip_rate[0]


def envelope_violations(env: DesignEnvelope, n_regions: int = 1,
                        name=lambda field: field) -> list[str]:
    """The rules tying the envelope's fields together (each field's own: `schema`):
    slip_min < slip_max, slip_rate one value or one per region, a road named. ``name``
    maps a field name to the name shown."""
    r = []
    if not env.slip_min < env.slip_max:
        r.append(f"{name('slip_min')} = {env.slip_min:g} must be below "
                 f"{name('slip_max')} = {env.slip_max:g}")
    if len(env.slip_rate) not in (1, n_regions):
        r.append(f"{name('slip_rate')} has {len(env.slip_rate)} values, needs 1 or "
                 f"{n_regions} (one per region)")
    if not env.road_names:
        r.append(f"{name('roads')} = {env.roads!r} must name at least one road")
    return r


@dataclass(frozen=True)
class DifferentiatorConfig:
    """Levant differentiator (12); g0 = g1 = 0 select 1.5 sqrt(L) and 1.1 L."""
    L: float = param(400.0, "Lipschitz bound of ds/dt, (12)", "1/s^2", lo=1e-6, hi=1e9)
    g0: float = param(0.0, "gamma0 of (12); 0 = 1.5 sqrt(L)", lo=0.0, hi=1e9)
    g1: float = param(0.0, "gamma1 of (12); 0 = 1.1 L", lo=0.0, hi=1e9)


@dataclass(frozen=True)
class ControllerConfig:
    controller: str = param("sosm", "the law", choices=CONTROLLERS + BASELINES, read_only=True)
    dt: float = param(1e-3, "control period; equals the scenario's", "s", lo=1e-5, hi=0.1,
                      read_only=True)
    partition: str = param("speed", "how regions are chosen", choices=PARTITIONS,
                           read_only=True)
    speed_bands: tuple = param((10.0, 18.0, 25.0), "speed thresholds, strictly increasing, "
                               "above cutout_speed (Sec. V)", "m/s", lo=0.0, hi=200.0,
                               lo_open=True, empty=True,
                               length="n values make n + 1 regions")
    speed_band_hysteresis: float = param(0.0, "band kept this far beyond its edge", "m/s",
                                         lo=0.0, hi=10.0)
    boxes_z1: tuple = param((), "box partition (7): |z1| limits, nested", lo=0.0, lo_open=True,
                            empty=True, length="as many as boxes_z2")
    boxes_z2: tuple = param((), "box partition (7): |z2| limits, nested", "1/s", lo=0.0,
                            lo_open=True, empty=True, length="as many as boxes_z1")
    outer_box_z1: float = param(0.0, "|s| beyond which Z1's law (13)-(15) runs; 0 = off",
                                lo=0.0, hi=1.0)
    outer_box_z2: float = param(0.0, "|ds/dt| beyond which Z1's law runs; 0 = off", "1/s",
                                lo=0.0, hi=1e3)
    cutout_speed: float = param(3.0, "ABS cut-out speed", "m/s", lo=0.5, hi=20.0)
    cutout_hysteresis: float = param(1.0, "re-activation above cutout + hysteresis", "m/s",
                                     lo=0.0, hi=10.0)
    cutout_mode: str = param("hold", "torque below the cut-out speed", choices=CUTOUT_MODES)
    release_rate: float = param(4000.0, "torque ramp to 0 (cutout_mode release, fail-safe)",
                                "N m/s", lo=1.0, hi=1e6)
    handback_time: float = param(0.1, "hold: the cut-out hands back the torque mean over "
                                 "about this time", "s", lo=0.0, hi=10.0)
    handback_margin: float = param(0.0, "hold: the torque handed back is the recent mean "
                                   "reduced by this fraction (the mean of slip control is "
                                   "about the road's limit: held, any excess locks)",
                                   lo=0.0, hi=0.9)
    handback_slip: float = param(1.0, "hold: while the slip exceeds this below the cut-out, "
                                 "the held torque falls with time constant handback_time "
                                 "(the wheel heads for a lock); 1 = off", lo=0.0, hi=1.0,
                                 lo_open=True)
    setpoint_step: float = param(0.005, "|set-point change| per sample treated as a step",
                                 lo=0.0, hi=1.0)
    invalid_hold_time: float = param(0.05, "hold time on invalid input before the fail-safe "
                                     "ramp", "s", lo=0.0, hi=10.0)
    v_min_design: float = param(3.0, "design envelope lower speed (design_envelope)", "m/s",
                                lo=0.1, hi=100.0)
    v_max_design: float = param(40.0, "design envelope upper speed (design_envelope)", "m/s",
                                lo=0.1, hi=200.0)
    differentiator: DifferentiatorConfig = field(default_factory=DifferentiatorConfig)
    design_envelope: DesignEnvelope = field(default_factory=DesignEnvelope)
    front: WheelConfig = field(default_factory=WheelConfig)
    rear: WheelConfig = field(default_factory=WheelConfig)
    # estimation_config.EstimationConfig of the `estimation.*` parameters, None without
    estimation: Any = None
    # baseline_config settings of a `rule_abs` / `pi` controller (None: the defaults)
    baseline: Any = None

    def wheel(self, name: str) -> WheelConfig:
        if name not in WHEELS:
            raise ValueError(f"wheel = {name!r} must be one of {WHEELS}")
        return self.front if name == "front" else self.rear

    @property
    def n_regions(self) -> int:
        if self.controller == "sosm":
            return 1
        if self.partition == "box":
            return len(self.boxes_z1) + 1
        return len(self.speed_bands) + 1

    def replace(self, **changes) -> "ControllerConfig":
        return dataclasses.replace(self, **changes)

    def replace_wheel(self, name: str, **changes) -> "ControllerConfig":
        w = dataclasses.replace(self.wheel(name), **changes)
        wheels: dict[str, Any] = {name: w}
        return dataclasses.replace(self, **wheels)


# ---------------------------------------------------------------- flat ROS parameters

def optional_blocks() -> dict[str, Any]:
    """The optional blocks of a controller file: field of `ControllerConfig` (None when the
    file has no such block; its parameters are ``<field>.<name>``) -> the module that owns
    the block's schema, with ``to_parameters(block)``, ``from_parameters(flat, base) ->
    (block, reasons)`` and ``validate(block) -> reasons`` (see `estimation_config`, built on
    :mod:`.schema`). A new block is a field here and an entry in this table."""
    from . import estimation_config
    return {"estimation": estimation_config}


# every flat parameter of both wheels (`front.V`, `rear.V`, ...) and the shared ones
PARAMETERS: tuple[ParamSpec, ...] = tuple(schema.specs(ControllerConfig))
_SPEC = {p.name: p for p in PARAMETERS}


def to_parameters(cfg: ControllerConfig) -> dict[str, Any]:
    """Flat ``{dotted name: scalar | list}`` of a config (what a node declares)."""
    out = schema.to_flat(cfg)
    for name, block in optional_blocks().items():
        if getattr(cfg, name) is not None:
            out.update(block.to_parameters(getattr(cfg, name)))
    if cfg.controller in BASELINES:
        out.update(baseline_config.to_parameters(cfg.controller, cfg.baseline))
    return out


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in tree.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping):
            out.update(flatten(v, name + "."))
        else:
            out[name] = v
    return out


def config_from_parameters(params: Mapping[str, Any], base: ControllerConfig | None = None,
                           ignore_unknown: bool = False) -> ControllerConfig:
    """Build a config from flat dotted parameters, on top of `base` (defaults).

    Raises `ControllerConfigError` for unknown names (unless ``ignore_unknown``) and
    for values of the wrong type; it does *not* check ranges or the inequalities - call
    `validate_controller_config` for that.
    """
    cfg = base or ControllerConfig()
    blocks = optional_blocks()
    own = {name: {k: v for k, v in params.items() if k.startswith(name + ".")}
           for name in blocks}
    # a baseline's settings are `<kind>.<name>` (baseline_config)
    base_block = {k: {n: v for n, v in params.items() if n.startswith(k + ".")}
                  for k in BASELINES}
    taken = {k for entries in (*own.values(), *base_block.values()) for k in entries}
    cfg, reasons, rest = schema.from_flat(
        cfg, {k: v for k, v in params.items() if k not in taken})
    if not ignore_unknown:
        reasons += [f"{name}: unknown parameter" for name in rest]
    for name, block in blocks.items():
        if own[name]:
            value, why = block.from_parameters(own[name], getattr(cfg, name))
            reasons += why
            cfg = dataclasses.replace(cfg, **{name: value})
    for kind, entries in base_block.items():
        if entries and kind != cfg.controller:
            reasons += [f"{n}: a {kind} parameter for a {cfg.controller} controller"
                        for n in entries]
        elif entries:
            value, why = baseline_config.from_parameters(kind, entries, cfg.baseline)
            reasons += why
            cfg = dataclasses.replace(cfg, baseline=value)
    if reasons:
        raise ControllerConfigError(reasons)
    return cfg


# ---------------------------------------------------------------- YAML files

CONFIG_DIR_ENV = "MOTO_BRAKE_CONFIG_DIR"
PACKAGE = "moto_brake_control"


def config_dirs() -> list[Path]:
    """Where controller YAML files are looked up by name: ``$MOTO_BRAKE_CONFIG_DIR/controllers``
    if set, this package's ``config/controllers`` in the source tree, then its installed
    share directory (``share/moto_brake_control/config/controllers`` under ``sys.prefix`` or
    an ``AMENT_PREFIX_PATH`` prefix)."""
    dirs = []
    env = os.environ.get(CONFIG_DIR_ENV)
    if env:
        dirs.append(Path(env) / "controllers")
    dirs.append(Path(__file__).resolve().parents[1] / "config" / "controllers")
    prefixes = [sys.prefix] + [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)
                               if p]
    dirs += [Path(p) / "share" / PACKAGE / "config" / "controllers" for p in prefixes]
    return [d for d in dict.fromkeys(dirs) if d.is_dir()]


def resolve_config_path(name_or_path: str | os.PathLike) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists():
        if p.is_file():
            return p
        raise ControllerConfigError(["is not a file" if p.exists() else "does not exist"],
                                    source=str(p))
    for d in config_dirs():
        cand = d / f"{p.name}.yaml"
        if cand.exists():
            return cand
    raise ControllerConfigError([f"controller config {name_or_path!r} not found in "
                                 f"{[str(d) for d in config_dirs()]}"])


def config_label(name_or_path: str | os.PathLike | None, config: ControllerConfig) -> str:
    """What a run's controller is called in its record, its bag and the tables: the name it
    was loaded by (``abs``), a file's stem, else (a configuration given as an object, or
    none) its law's name, ``config.controller`` (``abs`` runs the ``fs_sosm`` law)."""
    if name_or_path is None or not str(name_or_path):
        return config.controller
    return Path(name_or_path).stem


def read_yaml(path: Path) -> Any:
    """The YAML document of ``path``; unreadable, binary or malformed: one reason."""
    import yaml
    try:
        return yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        why = f"cannot read file: {exc.strerror or exc}"
    except UnicodeDecodeError:
        why = "not a text (UTF-8) file"
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        why = f"malformed YAML{where}: {getattr(exc, 'problem', None) or exc}"
    raise ControllerConfigError([why], source=str(path))


NAMESPACE = "/moto"


def node_name(wheel: str) -> str:
    """The name of ``wheel``'s controller node: its section in a parameters file."""
    return f"slip_controller_{wheel}"


def node_parameter_name(wheel: str, name: str) -> str | None:
    """The ROS name of parameter ``name`` (dotted, as in `PARAMETERS`) on ``wheel``'s node:
    the wheel's own without the wheel (``front.V`` -> ``V``), the shared ones as they are,
    None for the other wheel's (a node declares only its own wheel's parameters)."""
    head, _, rest = name.partition(".")
    if head not in WHEELS:
        return name
    return rest if head == wheel else None


def old_name_refusal(wheel: str, given: Iterable[str]) -> str:
    """Why ``wheel``'s node refuses parameters ``given`` by the names of a node that held
    both wheels' (``front.V``), naming the one each has now; '' if none is such a name."""
    old = sorted(n for n in given if n.partition(".")[0] in WHEELS)
    if not old:
        return ""
    head, _, rest = old[0].partition(".")
    where = f"{rest} on this node" if head == wheel else \
        f"{rest} on the {head} wheel's node ({node_name(head)})"
    return (f"parameter {old[0]}: a controller node has its own wheel's parameters only, "
            f"by their short names: {where}")


def _section_wheel(key: str) -> str | None:
    """The wheel a parameters-file section is for (``/moto/slip_controller_front``), or None
    for the sections every node reads (``/**``)."""
    last = str(key).rstrip("/").rsplit("/", 1)[-1]
    for wheel in WHEELS:
        if last == node_name(wheel):
            return wheel
    return None


def parameters_from_yaml(text_or_tree: str | Mapping) -> dict[str, Any]:
    """Flat parameters (the dotted names of `PARAMETERS`) of a ROS 2 parameters file, or of
    a plain mapping of them.

    The file has what both controllers share under ``/**`` and each wheel's own parameters
    under its node, ``/moto/slip_controller_front`` (``V``, ``alpha_star``, ...), as
    ``ros2 run --params-file`` hands them to the nodes. A wheel's parameter under ``/**``
    (``front.V``, the old layout) is refused with the name it has now."""
    import yaml
    if isinstance(text_or_tree, str):
        try:
            tree = yaml.safe_load(text_or_tree)
        except yaml.YAMLError as exc:
            raise ControllerConfigError([f"malformed YAML: {exc}"]) from None
    else:
        tree = text_or_tree
    if not isinstance(tree, Mapping):
        raise ControllerConfigError(["controller YAML must be a mapping"])
    sections = {k: v["ros__parameters"] for k, v in tree.items()
                if isinstance(v, Mapping) and "ros__parameters" in v}
    if not sections:
        return flatten(tree)
    out: dict[str, Any] = {}
    reasons = []
    for key, section in sections.items():
        wheel = _section_wheel(key)
        if section is not None and not isinstance(section, Mapping):
            reasons.append(f"{key}: ros__parameters must be a mapping")
            continue
        for name, value in flatten(section or {}).items():
            head, _, rest = name.partition(".")
            if head in WHEELS:
                reasons.append(f"{key}: {name}: a wheel's parameters are in its node's section "
                               f"now: {rest} under {NAMESPACE}/{node_name(head)}")
                continue
            out[f"{wheel}.{name}" if wheel and name not in _SPEC else name] = value
    if reasons:
        raise ControllerConfigError(reasons)
    return out


def unflatten(flat: Mapping[str, Any]) -> dict[str, Any]:
    """Nested mappings of dotted names (the inverse of `flatten`)."""
    tree: dict[str, Any] = {}
    for name, value in flat.items():
        node = tree
        parts = name.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        node[parts[-1]] = value
    return tree


def parameters_tree(cfg: ControllerConfig) -> dict[str, Any]:
    """The parameters file of `cfg` (see `parameters_from_yaml`): the shared parameters under
    ``/**``, each wheel's under its node."""
    flat = to_parameters(cfg)
    tree = {"/**": {"ros__parameters": unflatten(
        {k: v for k, v in flat.items() if k.partition(".")[0] not in WHEELS})}}
    for wheel in WHEELS:
        own = {k[len(wheel) + 1:]: v for k, v in flat.items() if k.startswith(wheel + ".")}
        tree[f"{NAMESPACE}/{node_name(wheel)}"] = {"ros__parameters": unflatten(own)}
    return tree


def load_controller_config(name_or_path: str | os.PathLike, validate: bool = True,
                           overrides: Mapping[str, Any] | None = None) -> ControllerConfig:
    """Load ``sosm`` / ``gs_sosm`` / ``fs_sosm`` (by name) or a YAML path; refuse bad gains."""
    path = resolve_config_path(name_or_path)
    try:
        params = parameters_from_yaml(read_yaml(path))
        if overrides:
            params.update(overrides)
        cfg = config_from_parameters(params)
    except ControllerConfigError as exc:
        raise ControllerConfigError(exc.reasons, source=str(path)) from None
    if validate:
        check_controller_config(cfg, source=str(path))
    return cfg


# ---------------------------------------------------------------- validation

def validate_controller_config(cfg: ControllerConfig, wheels: tuple[str, ...] = WHEELS
                               ) -> list[str]:
    """Every reason `cfg` must be refused (empty list: accepted). Pure function.
    ``wheels``: the wheels whose parameters are checked (a wheel's node: its own).

    Every field's own rule (finite, range, choices: `schema.violations`), the partition
    rules (`partition.speed_band_violations`, `partition.box_violations`), the design
    envelope's (`envelope_violations`) and the shapes the laws need (V per region, alpha*
    per region or, gs_sosm, one; stated bounds G1, G2, F none, one or one per region).

    The sliding-mode conditions (4)/(17)/(19) are *not* refusals: they hold or not for
    the bounds of the model over the envelope, which `design.certify` reports (a gain the
    theory cannot certify may still be the tested one); a file whose stated bounds
    contradict the model is refused by `design.stated_bound_violations`, which needs
    the model. docs/control.md, "What the bounds certify".
    """
    kind = cfg.controller
    if kind not in CONTROLLERS + BASELINES:
        return [f"controller = {kind!r} must be one of {', '.join(CONTROLLERS + BASELINES)}"]
    others = tuple(w for w in WHEELS if w not in wheels)
    r = schema.violations(cfg, skip=others)
    bad = {x.partition(" ")[0].partition("[")[0] for x in r}  # the fields refused already
    th = cfg.speed_bands
    if "speed_bands" not in bad:
        r += speed_band_violations(th)
        if th and "cutout_speed" not in bad and not th[0] > cfg.cutout_speed:
            r.append(f"speed_bands[0] = {th[0]:g} must exceed cutout_speed = "
                     f"{cfg.cutout_speed:g}")
    if kind != "sosm" and cfg.partition == "speed" and not th:
        r.append("speed_bands must not be empty for a switched controller")
    if cfg.partition == "box" and kind != "sosm":
        r += box_violations(cfg.boxes_z1, cfg.boxes_z2)
    if not bad & {"v_min_design", "v_max_design"} and not cfg.v_min_design < cfg.v_max_design:
        r.append(f"v_min_design = {cfg.v_min_design:g} must be below v_max_design = "
                 f"{cfg.v_max_design:g}")
    if kind in BASELINES:   # no S-SOSM inequalities: the baseline's own settings
        r += baseline_config.validate(kind, cfg.baseline)
    else:
        if not any(x.startswith("design_envelope.") for x in bad):
            r += envelope_violations(cfg.design_envelope, cfg.n_regions,
                                     lambda f: f"design_envelope.{f}")
        for wh in wheels:
            if not any(x.startswith(f"{wh}.") for x in bad):
                r += _validate_wheel(cfg, wh)
    for name, block in optional_blocks().items():
        if getattr(cfg, name) is not None:
            r += block.validate(getattr(cfg, name))
    return list(dict.fromkeys(r))


def _validate_wheel(cfg: ControllerConfig, wh: str) -> list[str]:
    r: list[str] = []
    kind = cfg.controller
    w = cfg.wheel(wh)
    pre = f"{kind}.{wh}"
    n = cfg.n_regions
    if len(w.V) != n:
        r.append(f"{pre}.V has {len(w.V)} values, needs {n} (one per region)")
    if len(w.alpha_star) not in (1, n) if kind == "gs_sosm" else len(w.alpha_star) != n:
        r.append(f"{pre}.alpha_star has {len(w.alpha_star)} values, needs {n}"
                 + (" or 1" if kind == "gs_sosm" else ""))
    elif kind == "gs_sosm" and len(set(w.alpha_star)) != 1:
        r.append(f"{pre}.alpha_star = {list(w.alpha_star)} must be one value for all regions "
                 "(GS-SOSM switches V only, (18))")
    for fld in ("G1", "G2", "F"):
        if len(getattr(w, fld)) not in (0, 1, n):
            r.append(f"{pre}.{fld} has {len(getattr(w, fld))} values, needs none (from the "
                     f"model), 1 or {n} (one per region)")
    o = w.outer
    if not o.G11 <= o.G21:
        r.append(f"{pre}.outer: need G11 <= G21 (8), got G11 = {o.G11:g}, G21 = {o.G21:g}")
    return r


def period_violations(cfg: ControllerConfig, scenario_dt: float) -> list[str]:
    """The controller's ``dt`` must be the scenario's control period: the law integrates
    with it (torque_{k+1} = torque_k + v dt) and the differentiator (12) runs at it, so a
    controller at 10 ms in a 1 ms loop would answer with ten times its gain."""
    if math.isclose(cfg.dt, scenario_dt, rel_tol=1e-9, abs_tol=0.0):
        return []
    return [f"dt = {cfg.dt:g} s must equal the scenario's control period dt = "
            f"{scenario_dt:g} s"]


def check_period(cfg: ControllerConfig, scenario_dt: float, source: str = "") -> None:
    """Raise `ControllerConfigError` if `period_violations` has a reason."""
    reasons = period_violations(cfg, scenario_dt)
    if reasons:
        raise ControllerConfigError(reasons, source=source)


def check_controller_config(cfg: ControllerConfig, source: str = "",
                            wheels: tuple[str, ...] = WHEELS) -> ControllerConfig:
    """Raise `ControllerConfigError` with every reason, or return `cfg`."""
    reasons = validate_controller_config(cfg, wheels)
    if reasons:
        raise ControllerConfigError(reasons, source=source)
    return cfg
