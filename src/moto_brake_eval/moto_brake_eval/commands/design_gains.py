"""``moto-brake design-gains CONTROLLER``: bounds G1, G2, F per region and what they certify.

From the vehicle model (config/vehicle.yaml, roads.yaml) the bounds of h = r/(J v)
(31) and of phi (32)-(35) are computed per speed band over the controller file's
``design_envelope`` (band speeds, both slips in [slip_min, slip_max], |dlambda/dt| <=
slip_rate D, the roads named; the options below replace its fields). The configured
alpha*_i, V_i are checked against (4) / (19) / (17): the table says per region whether
they are certified for the envelope and the largest D they are certified for. Bounds
the file states that contradict the model refuse it (exit 1); an uncertified region
is reported, not refused (exit 0; ``--require-certified``: exit 1). ``--propose``
replaces alpha*, V by proposals; ``--write FILE`` (or ``--in-place``) writes the YAML
with the envelope and the model's outer bounds; ``--markdown`` prints the certified-D
rows of docs/control.md.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys

from moto_brake_control.errors import ControllerConfigError
from moto_brake_control.names import CONTROLLERS


def _floats(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} must be numbers separated by commas") \
            from None


def _envelope(args, cfg):
    """The file's envelope with the options given on the command line."""
    changes = {k: v for k, v in (("roads", args.roads), ("slip_min", args.slip_min),
                                 ("slip_max", args.slip_max), ("slip_rate", args.slip_rate),
                                 ("outer_slip_rate", args.outer_slip_rate)) if v is not None}
    return dataclasses.replace(cfg.design_envelope, **changes)


def markdown_rows(cfg, certs, label: str) -> list[str]:
    """``| label wheel | D_0 | D_1 | ... |``: the certified D per region of each wheel."""
    from moto_brake_control.names import WHEELS
    return [f"| {label} {w} | " + " | ".join(f"{c.D_max:.3g}" for c in certs if c.wheel == w)
            + " |" for w in WHEELS]


# the controller files of docs/control.md's certified-D table
DOCS_TABLE = ("sosm", "gs_sosm", "fs_sosm", "abs")


def certified_table(names=DOCS_TABLE) -> str:
    """The certified-D table of docs/control.md: per shipped file and wheel, the largest
    slip-rate bound D (1/s) its alpha*, V are certified for by (4)/(19)/(17), over the
    model's bounds on the file's own envelope otherwise (roads, slips)."""
    from moto_brake_control import design
    from moto_brake_control.config import load_controller_config
    from moto_brake_sim.params import load_roads, load_vehicle
    vehicle, all_roads = load_vehicle(), load_roads()
    rows = ["| certified D [1/s] | region 0 (>25) | 1 (18-25) | 2 (10-18) | 3 (<=10) |",
            "|---|---|---|---|---|"]
    for name in names:
        cfg = load_controller_config(name)
        roads, unknown = design.envelope_roads(cfg, all_roads)
        if unknown:
            raise ControllerConfigError(unknown, source=name)
        rows += markdown_rows(cfg, design.certify(vehicle, roads, cfg), name)
    return "\n".join(rows)


def _handler(args) -> int:
    from moto_brake_control import design
    from moto_brake_control.config import (load_controller_config, resolve_config_path,
                                           validate_controller_config)
    from moto_brake_eval.report import DESIGN_COLUMNS, format_table
    from moto_brake_sim.params import load_roads, load_vehicle

    vehicle = load_vehicle(args.vehicle) if args.vehicle else load_vehicle()
    all_roads = load_roads()
    path = resolve_config_path(args.config or args.controller)
    cfg = load_controller_config(path, validate=False)
    if cfg.controller != args.controller:
        print(f"moto-brake design-gains: {path}: controller = {cfg.controller!r}, "
              f"not {args.controller!r}", file=sys.stderr)
        return 2
    env = _envelope(args, cfg)
    bad = design.envelope_violations(env, lambda field: "--" + field.replace("_", "-"),
                                     cfg.n_regions)
    if bad:
        print(f"moto-brake design-gains: {'; '.join(bad)}", file=sys.stderr)
        return 2
    cfg = cfg.replace(design_envelope=env)
    roads, unknown = design.envelope_roads(cfg, all_roads)
    if unknown:
        print(f"moto-brake design-gains: {'; '.join(unknown)}", file=sys.stderr)
        return 2
    reasons = validate_controller_config(cfg) or design.stated_bound_violations(
        vehicle, all_roads, cfg)
    if reasons:
        raise ControllerConfigError(reasons, source=str(path))
    new = design.design_config(vehicle, roads, cfg, keep_gains=not args.propose)
    certs = design.certify(vehicle, roads, new)
    if args.markdown:
        print("\n".join(markdown_rows(new, certs, path.stem)))
        return 0
    print(f"{cfg.controller}: speeds [{cfg.v_min_design:g}, {cfg.v_max_design:g}] m/s, "
          f"{design.envelope_text(new)}")
    print(format_table(design.certificate_rows(certs), DESIGN_COLUMNS))
    for line in design.certification_lines(new, certs):
        print(line)
    out = str(path) if args.in_place else args.write
    if out:
        header = (f"{cfg.controller} controller, ROS 2 parameters file: shared under /**, "
                  "each wheel's under its node.\n"
                  "Written by `moto-brake design-gains`: the bounds G1/G2/F are the model's "
                  "over design_envelope.\n"
                  "Region index 0 = fastest speed band (v > speed_bands[-1]). "
                  "See docs/control.md.")
        with open(out, "w") as fh:
            fh.write(design.config_yaml(new, header))
        print(f"wrote {out}")
    return 1 if args.require_certified and not all(c.certified for c in certs) else 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("design-gains",
                              help="bounds G1, G2, F per region from the model; what "
                                   "(4)/(17)/(19) certify", description=__doc__,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("controller", choices=CONTROLLERS)
    p.add_argument("--config", help="controller YAML (default config/controllers/CONTROLLER.yaml)")
    p.add_argument("--vehicle", help="vehicle YAML (default config/vehicle.yaml)")
    p.add_argument("--roads", help="comma-separated road names (default: the file's envelope)")
    p.add_argument("--slip-min", type=float)
    p.add_argument("--slip-max", type=float)
    p.add_argument("--slip-rate", type=_floats,
                   help="|dlambda/dt| bound D [1/s]: one, or one per region (comma-separated)")
    p.add_argument("--outer-slip-rate", type=float, help="other wheel's rate in Z1 [1/s]")
    p.add_argument("--propose", action="store_true", help="replace alpha*, V by proposals")
    p.add_argument("--require-certified", action="store_true",
                   help="exit 1 unless every region is certified for the envelope")
    p.add_argument("--markdown", action="store_true",
                   help="print the certified-D rows of docs/control.md only")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--write", metavar="FILE", help="write the YAML with the envelope")
    g.add_argument("--in-place", action="store_true", help="overwrite the controller YAML")
    p.set_defaults(func=_handler)
