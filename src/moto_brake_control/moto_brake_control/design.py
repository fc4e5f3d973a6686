"""Gain design from bounds (paper Sec. IV-A, eqs. (29)-(35), conditions (4), (17), (19)).

Design model: the slip dynamics (26) with the static load transfer (25) and the
steady-state tyre (21), no actuator and no relaxation (as in the paper: those are
left to simulation). With s = lambda - lambda* (29)::

    ds/dt   = h (T - Psi(lambda)) - dlambda*/dt,           h = r / (J v)       (30)-(31)
    d2s/dt2 = phi + h dT/dt

and, writing a = dv/dt and lambda' = dlambda/dt, differentiating (26) gives phi (32) as::

    phi_i = -(2 a / v) lambda'_i - h_i r_i Fz_i mu'(lambda_i) lambda'_i
            - h_i r_i mu(lambda_i) dFz_i/dt + (1 - lambda_i) (da/dt) / v - d2lambda*_i/dt2

    m da/dt (1 + (h/l)(mu_r - mu_f)) = -(Fz_f mu'_f lambda'_f + Fz_r mu'_r lambda'_r)
    dFz_f/dt = -(m h / l) da/dt,   dFz_r/dt = +(m h / l) da/dt

(the jerk bound (34) and the wheel-acceleration bound (35) appear through da/dt and
lambda'). phi vanishes at rest (all lambda' = 0) and is linear in (lambda'_f, lambda'_r),
so on the envelope ``|lambda'_i| <= D`` (the inner regions bound the state, (7), (11))

    |phi_i| <= D (|c_ii| + |c_ij|) + setpoint_accel = F_i.

The envelope of region i (the controller file's ``design_envelope``,
`config.DesignEnvelope`): speeds of its band, both slips in [slip_min, slip_max], the
roads named; a and Fz follow from the slips via (25)-(26) (rear lift clipped).
G1_i = r/(J v_hi), G2_i = r/(J v_lo) bound g = h over the band. The bounds are always
the model's (`region_bounds`); bounds a file states must hold for the model
(`stated_bound_violations`, a refusal), and `certify` says per region whether the
configured alpha*, V satisfy the condition and up to which D (a report, not a refusal:
docs/control.md, "What the bounds certify").
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

from .config import (CONDITION_EQ, NAMESPACE, WHEELS, ControllerConfig, DesignEnvelope,
                     OuterConfig, node_name)
from .config import envelope_violations as _envelope_violations
from .errors import ControllerConfigError
from .partition import SpeedBands
from .schema import specs
from .sosm import best_alpha, v_min

# the grid phi's coefficients are maximised over: speeds per band, slips per wheel
N_SPEED = 6
N_SLIP = 26


def envelope_violations(env: DesignEnvelope, name=lambda field: field,
                        n_regions: int = 1) -> list[str]:
    """Every reason `env` cannot bound anything: a field's own rule (finite, in range) and
    the rules between fields (`config.envelope_violations`). ``name`` maps a field name
    to the name shown."""
    r = [reason for spec in specs(DesignEnvelope)
         for reason in spec.violations(getattr(env, spec.name), name(spec.name))]
    return r or _envelope_violations(env, n_regions, name)


@dataclass(frozen=True)
class RegionBounds:
    region: int
    v_lo: float
    v_hi: float
    G1: float
    G2: float
    F: float
    K_own: float     # max |c_ii|: d phi / d lambda'_i
    K_cross: float   # max |c_ij|


def _wheel_params(vehicle, wheel: str) -> tuple[float, float]:
    return (vehicle.r_f, vehicle.J_f) if wheel == "front" else (vehicle.r_r, vehicle.J_r)


def phi_coefficients(vehicle, road, v: float, lam_f: float, lam_r: float):
    """(c_ff, c_fr, c_rf, c_rr): phi_i = c_if lambda'_f + c_ir lambda'_r at (v, lambda_f, lambda_r)."""
    m, l, hc, g = vehicle.mass, vehicle.wheelbase, vehicle.h, vehicle.g
    Wf, Wr = m * g * vehicle.l_r / l, m * g * vehicle.l_f / l
    mu_f, mu_r = road.mu(lam_f), road.mu(lam_r)
    dmu_f, dmu_r = road.dmu(lam_f), road.dmu(lam_r)
    # third eq. of (26): m a = -(Fz_f mu_f + Fz_r mu_r) with (25)
    a = -(Wf * mu_f + Wr * mu_r) / (m - m * hc / l * (mu_f - mu_r))
    dF = m * hc / l * a
    Fz_f, Fz_r = Wf - dF, Wr + dF
    lifted = Fz_r <= 0.0
    if lifted:  # rear unloaded: the front carries the weight, load no longer transfers
        Fz_f, Fz_r = m * g, 0.0
        a = -g * mu_f
        A_f, A_r = -g * dmu_f, 0.0
        kz = 0.0
    else:
        den = m * (1.0 + hc / l * (mu_r - mu_f))
        A_f, A_r = -Fz_f * dmu_f / den, -Fz_r * dmu_r / den
        kz = m * hc / l
    out = []
    for wheel, lam, Fz, mu, dmu, sgn in (("front", lam_f, Fz_f, mu_f, dmu_f, -1.0),
                                         ("rear", lam_r, Fz_r, mu_r, dmu_r, 1.0)):
        r, J = _wheel_params(vehicle, wheel)
        h = r / (J * v)
        k_a = (1.0 - lam) / v - h * r * mu * sgn * kz   # coefficient of da/dt
        own = -2.0 * a / v - h * r * Fz * dmu
        if wheel == "front":
            out += [own + k_a * A_f, k_a * A_r]
        else:
            out += [k_a * A_f, own + k_a * A_r]
    return tuple(out)


def _linspace(lo: float, hi: float, n: int):
    if n <= 1 or hi <= lo:
        return [lo]
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)]


@lru_cache(maxsize=512)
def _coefficient_bounds(vehicle, roads: tuple, wheel: str, v_lo: float, v_hi: float,
                        slip_min: float, slip_max: float) -> tuple[float, float]:
    """(max |c_ii|, max |c_ij|) of `phi_coefficients` over the grid (a fact of the model
    and the envelope, cached: every check of a file asks for the same few)."""
    k_own = k_cross = 0.0
    idx = (0, 1) if wheel == "front" else (3, 2)
    slips = _linspace(slip_min, slip_max, N_SLIP)
    for road in roads:
        for v in _linspace(v_lo, v_hi, N_SPEED):
            for lf in slips:
                for lr in slips:
                    c = phi_coefficients(vehicle, road, v, lf, lr)
                    k_own = max(k_own, abs(c[idx[0]]))
                    k_cross = max(k_cross, abs(c[idx[1]]))
    return k_own, k_cross


def band_bounds(vehicle, roads, wheel: str, v_lo: float, v_hi: float, env: DesignEnvelope,
                region: int = 0) -> RegionBounds:
    """G1, G2, F of one wheel over speeds [v_lo, v_hi] and the envelope `env` (its D of
    `region`): G1 = r/(J v_hi), G2 = r/(J v_lo) (31), F = D (|c_ii| + |c_ij|) +
    setpoint_accel (32)."""
    r, J = _wheel_params(vehicle, wheel)
    k_own, k_cross = _coefficient_bounds(vehicle, tuple(roads), wheel, float(v_lo),
                                         float(v_hi), env.slip_min, env.slip_max)
    F = env.slip_rate_of(region) * (k_own + k_cross) + env.setpoint_accel
    return RegionBounds(region, v_lo, v_hi, r / (J * v_hi), r / (J * v_lo), F, k_own, k_cross)


def _regions(cfg: ControllerConfig) -> list[int]:
    """The regions the design covers (sosm: the fastest band, as the paper's protocol)."""
    return [0] if cfg.controller == "sosm" else list(range(SpeedBands(cfg.speed_bands).n_regions))


def region_bounds(vehicle, roads, cfg: ControllerConfig, wheel: str,
                  env: DesignEnvelope | None = None) -> list[RegionBounds]:
    """Bounds per region of `cfg` (speed bands) over ``env`` (default: the file's)."""
    env = env or cfg.design_envelope
    bands = SpeedBands(cfg.speed_bands)
    out = []
    for i in _regions(cfg):
        lo, hi = bands.speed_range(i, cfg.v_min_design, cfg.v_max_design)
        out.append(band_bounds(vehicle, roads, wheel, lo, hi, env, i))
    return out


def outer_bounds(vehicle, roads, cfg: ControllerConfig, wheel: str,
                 env: DesignEnvelope | None = None, base: OuterConfig | None = None
                 ) -> OuterConfig:
    """Z1 bounds (8) over all speeds: G11, G21 and F1(z) = F1_0 + F1_z2 |z2|."""
    env = env or cfg.design_envelope
    b = band_bounds(vehicle, roads, wheel, cfg.v_min_design, cfg.v_max_design, env)
    base = base or OuterConfig()
    return dataclasses.replace(base, G11=b.G1, G21=b.G2,
                               F1=(round(b.K_cross * env.outer_slip_rate + env.setpoint_accel, 3),
                                   0.0, round(b.K_own, 3)))


def envelope_roads(cfg: ControllerConfig, all_roads) -> tuple[list, list[str]]:
    """(the roads `cfg`'s envelope names, one reason per name ``all_roads`` lacks)."""
    names = cfg.design_envelope.road_names
    missing = [n for n in names if n not in all_roads]
    reasons = [f"design_envelope.roads: {n!r} is not a road of the model (known: "
               f"{', '.join(all_roads)})" for n in missing]
    return [all_roads[n] for n in names if n in all_roads], reasons


def _per_region(values: tuple, i: int) -> float:
    return values[i] if len(values) > 1 else values[0]


def stated_bound_violations(vehicle, all_roads, cfg: ControllerConfig) -> list[str]:
    """Why the bounds `cfg` states contradict the model over its envelope, one line each:
    a road the model does not have, or a stated G1 above, G2 below or F below what the
    model gives (`region_bounds`). Bounds not stated are the model's: nothing to check."""
    from .names import BASELINES
    if cfg.controller in BASELINES:
        return []
    roads, reasons = envelope_roads(cfg, all_roads)
    if reasons:
        return reasons
    for wheel in WHEELS:
        w = cfg.wheel(wheel)
        if not (w.G1 or w.G2 or w.F):
            continue
        for b in region_bounds(vehicle, roads, cfg, wheel):
            i = b.region
            for fld, model, holds, side in (("G1", b.G1, lambda x, m: x <= m, "above"),
                                            ("G2", b.G2, lambda x, m: x >= m, "below"),
                                            ("F", b.F, lambda x, m: x >= m, "below")):
                stated = getattr(w, fld)
                if len(stated) not in (1, cfg.n_regions):
                    continue    # a shape validate_controller_config refuses
                # a bound written with 6 significant digits (config_yaml) still holds
                slack = 1e-5 if side == "above" else -1e-5
                if not holds(_per_region(stated, i), model * (1 + slack)):
                    idx = i if len(stated) > 1 else 0
                    reasons.append(
                        f"{cfg.controller}.{wheel}.{fld}[{idx}] = {_per_region(stated, i):g} "
                        f"is {side} the model's bound {model:.6g} over the design envelope "
                        f"(region {i}: {b.v_lo:g}-{b.v_hi:g} m/s, {envelope_text(cfg, i)}): "
                        f"a stated bound must hold for the model; leave {fld} out to use "
                        "the model's")
    return list(dict.fromkeys(reasons))


def check_stated_bounds(vehicle, all_roads, cfg: ControllerConfig,
                        source: str = "") -> ControllerConfig:
    """Raise `ControllerConfigError` with `stated_bound_violations`, or return `cfg`."""
    reasons = stated_bound_violations(vehicle, all_roads, cfg)
    if reasons:
        raise ControllerConfigError(reasons, source=source)
    return cfg


def envelope_text(cfg: ControllerConfig, region: int | None = None) -> str:
    """The envelope in words: roads, slips, D (of ``region``, or all), d2lambda*/dt2."""
    env = cfg.design_envelope
    rates = "/".join(f"{d:g}" for d in env.slip_rate) if region is None else \
        f"{env.slip_rate_of(region):g}"
    text = (f"roads {','.join(env.road_names)}, slips [{env.slip_min:g}, {env.slip_max:g}], "
            f"|dlambda/dt| <= {rates} 1/s")
    return text + (f", |d2lambda*/dt2| <= {env.setpoint_accel:g} 1/s^2"
                   if env.setpoint_accel else "")


def _largest_d(V: float, per_f: float, b: RegionBounds, setpoint_accel: float) -> float:
    """The largest D with V > per_f F, F = D (K_own + K_cross) + setpoint_accel."""
    k = b.K_own + b.K_cross
    return max(0.0, (V / per_f - setpoint_accel) / k) if k > 0 else math.inf


@dataclass(frozen=True)
class Certificate:
    """(4)/(17)/(19) for one wheel's region over the model's bounds on the envelope."""
    wheel: str
    bounds: RegionBounds
    alpha_star: float
    V: float
    V_min: float      # what the condition asks of V at the envelope's D (inf: alpha* out)
    D: float          # the envelope's slip-rate bound for this region
    D_max: float      # the largest D this region's alpha*, V are certified for (0: none)

    @property
    def certified(self) -> bool:
        return self.V > self.V_min


def certify(vehicle, roads, cfg: ControllerConfig) -> list[Certificate]:
    """Per wheel and region: do the configured alpha*_i, V_i satisfy (4) (sosm), (19)
    (gs_sosm, band by band) or (17) (fs_sosm, with V_i > V_Max = max_j F_j/(alpha*_j
    G1_j)) for the model's bounds over `cfg`'s envelope, and up to which slip-rate bound
    D would they. F = D K + setpoint_accel with K = |c_ii| + |c_ij| (phi is linear in the
    slip rates), so D_max solves V_i = V_min(F) for D (fs_sosm: one D for all bands)."""
    env = cfg.design_envelope
    out = []
    for wheel in WHEELS:
        w = cfg.wheel(wheel)
        bounds = region_bounds(vehicle, roads, cfg, wheel)
        n = len(bounds)
        alphas = list(w.alpha_star) if len(w.alpha_star) == n else [w.alpha_star[0]] * n
        inside = [0 < a <= 1 and a < 3 * b.G1 / b.G2 for a, b in zip(alphas, bounds)]
        # V_min per unit F: the own condition, and (fs_sosm) V_Max's terms per band
        per_f = [v_min(a, b.G1, b.G2, 1.0) if ok else math.inf
                 for a, b, ok in zip(alphas, bounds, inside)]
        vmax_terms = [1.0 / (a * b.G1) for a, b in zip(alphas, bounds)]
        vmax = (max(t * b.F for t, b in zip(vmax_terms, bounds))
                if cfg.controller == "fs_sosm" else 0.0)
        for i, (a, b) in enumerate(zip(alphas, bounds)):
            V = w.V[i]
            d_max = 0.0
            if inside[i]:
                d_max = _largest_d(V, per_f[i], b, env.setpoint_accel)
                if cfg.controller == "fs_sosm":
                    d_max = min([d_max] + [_largest_d(V, t, bj, env.setpoint_accel)
                                           for t, bj in zip(vmax_terms, bounds)])
            out.append(Certificate(wheel, b, a, V, max(per_f[i] * b.F, vmax),
                                   env.slip_rate_of(b.region), d_max))
    return out


def certification_lines(cfg: ControllerConfig, certs: list[Certificate]) -> list[str]:
    """What the design theory certifies for `cfg`: one summary line, then one line per
    region it does not certify, naming the field and the rule."""
    eq = CONDITION_EQ[cfg.controller]
    ok = {w: [str(c.bounds.region) for c in certs if c.wheel == w and c.certified]
          for w in WHEELS}
    bad = {w: [str(c.bounds.region) for c in certs if c.wheel == w and not c.certified]
           for w in WHEELS}
    lines = [f"{cfg.controller}: {eq} over the design envelope ({envelope_text(cfg)}): "
             "certified " + "; ".join(f"{w} regions {', '.join(ok[w]) or 'none'}" for w in WHEELS)
             + ("; not certified " + "; ".join(f"{w} regions {', '.join(bad[w])}"
                                                 for w in WHEELS if bad[w])
                if any(bad.values()) else "")]
    for c in certs:
        if c.certified:
            continue
        b, i = c.bounds, c.bounds.region
        pre = f"{cfg.controller}.{c.wheel}"
        if math.isinf(c.V_min):
            lines.append(f"{pre}.alpha_star[{i}] = {c.alpha_star:g} not certified: {eq} needs "
                         f"alpha* < 3 G1/G2 = {3 * b.G1 / b.G2:.6g} (region {i}, "
                         f"{b.v_lo:g}-{b.v_hi:g} m/s), for any D")
        else:
            lines.append(f"{pre}.V[{i}] = {c.V:g} not certified: {eq} needs V > {c.V_min:.6g} "
                         f"at D = {c.D:g} 1/s (region {i}, {b.v_lo:g}-{b.v_hi:g} m/s: "
                         f"G1 = {b.G1:.6g}, G2 = {b.G2:.6g}, F = {b.F:.6g}); certified up to "
                         f"D = {c.D_max:.3g} 1/s")
    return lines


@dataclass(frozen=True)
class Proposal:
    region: int
    alpha_star: float
    V_min: float
    V: float        # the configured V (or the proposal when none configured)
    ok: bool
    reason: str


def propose(bounds: list[RegionBounds], kind: str, V=None, alpha=None,
            margin: float = 1.25) -> list[Proposal]:
    """alpha*_i, V_i against (4)/(17)/(19); configured V/alpha are checked, missing ones proposed."""
    n = len(bounds)
    if alpha is None:
        if kind == "gs_sosm":  # one alpha* for all regions: the best of the worst region
            a = min(best_alpha(b.G1, b.G2) for b in bounds)
            alphas = [math.floor(a * 100) / 100] * n
        else:
            alphas = [math.floor(best_alpha(b.G1, b.G2) * 100) / 100 for b in bounds]
    else:
        alphas = list(alpha) if len(alpha) == n else [alpha[0]] * n
    vmins = [v_min(a, b.G1, b.G2, b.F) if 0 < a < 3 * b.G1 / b.G2 and a <= 1 else math.inf
             for a, b in zip(alphas, bounds)]
    vmax = max(b.F / (a * b.G1) for a, b in zip(alphas, bounds)) if kind == "fs_sosm" else 0.0
    out = []
    for i, (a, b, vm) in enumerate(zip(alphas, bounds, vmins)):
        need = max(vm, vmax)
        Vi = V[i] if V is not None else math.ceil(margin * need / 10.0) * 10.0
        ok = Vi > need
        eq = {"sosm": "(4)", "gs_sosm": "(19)", "fs_sosm": "(17)"}[kind]
        out.append(Proposal(b.region, a, need, Vi, ok, "" if ok else
                            f"V = {Vi:g} violates {eq}: V > {need:.6g}"))
    return out


def design_config(vehicle, roads, cfg: ControllerConfig, keep_gains: bool = True
                  ) -> ControllerConfig:
    """`cfg` with the bounds left to the model (stated G1, G2, F dropped), the outer
    region's bounds (8) from the model, and alpha*, V proposed where missing or
    ``keep_gains`` is false (`propose`)."""
    new = cfg
    for wheel in WHEELS:
        w = cfg.wheel(wheel)
        bounds = region_bounds(vehicle, roads, cfg, wheel)
        n = len(bounds)
        has = keep_gains and len(w.V) == n
        props = propose(bounds, cfg.controller, V=list(w.V) if has else None,
                        alpha=list(w.alpha_star) if has else None)
        new = new.replace_wheel(
            wheel, G1=(), G2=(), F=(),
            V=tuple(p.V for p in props),
            alpha_star=tuple(p.alpha_star for p in props) if not (
                cfg.controller == "gs_sosm" and has and len(w.alpha_star) == 1) else w.alpha_star,
            outer=outer_bounds(vehicle, roads, cfg, wheel, base=w.outer))
    return new


def certificate_rows(certs: list[Certificate]) -> list[dict]:
    """The table `moto-brake design-gains` prints (report.DESIGN_COLUMNS)."""
    return [dict(wheel=c.wheel, region=c.bounds.region, v_lo=c.bounds.v_lo,
                 v_hi=c.bounds.v_hi, G1=c.bounds.G1, G2=c.bounds.G2, F=c.bounds.F,
                 alpha_star=c.alpha_star, V_min=c.V_min, V=c.V, ok=c.certified,
                 D_max=c.D_max) for c in certs]


def config_yaml(cfg: ControllerConfig, header: str = "") -> str:
    """The parameters file of `cfg` (loadable by `load_controller_config`, and by the nodes
    through ``--params-file``): shared parameters under ``/**``, each wheel's under its node.
    Bounds G1, G2, F not stated (the model's) are left out."""
    import yaml
    from .config import parameters_tree
    tree = parameters_tree(cfg)
    for wheel in WHEELS:
        own = tree[f"{NAMESPACE}/{node_name(wheel)}"]["ros__parameters"]
        for fld in ("G1", "G2", "F"):
            if not getattr(cfg.wheel(wheel), fld):
                own.pop(fld, None)
    body = yaml.safe_dump(tree, sort_keys=False, default_flow_style=None, width=100)
    lines = [f"# {line}".rstrip() for line in header.strip().splitlines()] if header else []
    return "\n".join(lines + [body])
