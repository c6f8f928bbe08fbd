"""``thermobearing thermometry FILE --law LAW``: temperature from the outer ring's creep (docs/howto/thermometry.rst)."""
from __future__ import annotations

import json

from thermobearing.cli.creep import add_record_options, fmt_estimate, measure


def register(sub):
    ap = sub.add_parser("thermometry", help="bearing temperature from the outer ring's creep",
                        description="Creep speed (as `thermobearing creep`) -> clearance growth through a spin law -> "
                                    "temperature through the thermal fit model of the bearing's and housing's "
                                    "materials (docs/model.rst §2), with an interval that holds the law's own "
                                    "uncertainty (docs/howto/thermometry.rst).")
    add_record_options(ap)
    ap.add_argument("--law", required=True,
                    help="spin law: rolling, tables, table5, or a law file from `thermobearing calibrate`")
    ap.add_argument("--config", metavar="TOML",
                    help="run configuration giving the materials, pedestal and fit clearance (default: a "
                         "simulation's own, or the paper2021 preset for the paper's bearing)")
    ap.set_defaults(func=run)


def materials(args, sig, bearing):
    """RunParams holding the thermal fit model: (params, source). One-line refusal when unknown."""
    import dataclasses

    from thermobearing.errors import InputError
    from thermobearing.model.config import load_toml, loads_toml
    from thermobearing.model.params import preset

    if args.config is not None:
        p = load_toml(args.config)
        return dataclasses.replace(p, bearing=bearing), f"--config {args.config}"
    cfg = sig.metadata.get("attrs", {}).get("config_toml")
    if isinstance(cfg, str):
        return loads_toml(cfg), "the simulation's configuration"
    if bearing == preset().bearing:
        return preset(), "paper2021 preset (Si3N4 in steel, docs/model.rst §1)"
    raise InputError(f"bearing {bearing.name!r}: the materials of its rings and housing are unknown: pass --config "
                     "with bearing_material, pedestal_material and pedestal")


def run(args) -> int:
    from thermobearing.diagnosis.spinlaw import check_growth, get_law
    from thermobearing.diagnosis.thermometry import temperature_from_creep
    from thermobearing.errors import InputError
    from thermobearing.io.readers import read_signal
    from thermobearing.model.catalogue import get_bearing

    law = get_law(args.law)
    if args.bearing is not None:
        # Refuse a bearing without clearance growth before any signal processing.
        bearing = get_bearing(args.bearing)
        sig0 = read_signal(args.file, channel=args.channel, fs_Hz=args.fs_Hz)
        p, _ = materials(args, sig0, bearing)
        check_growth(p, f"bearing {bearing.name!r}")
    res, sig, bearing, notes = measure(args)
    p, psrc = materials(args, sig, bearing)
    est = res.combined if res.combined.available else res.ratio
    if not est.available:
        raise InputError("no creep estimate: " + est.reason)
    th = temperature_from_creep(est.outer_rpm, est.std_rpm, est.bound_rpm, res.shaft_rpm, res.shaft_std_rpm, law, p,
                                level=args.level)
    if args.json:
        out = {"thermometry": th.to_dict(), "creep": res.to_dict(), "materials_source": psrc, "file": str(args.file),
               "stated_temperature_K": sig.metadata.get("temperature_K"), **notes}
        print(json.dumps(out))
        return 0
    print(f"{args.file}: T = {th.temperature_K:.1f} K [{th.low_K:.1f}, {th.high_K:.1f}] ({100 * th.level:g} %)"
          + (" -- at or below the reference temperature" if th.below_reference else ""))
    print(f"  creep {fmt_estimate(est)}")
    print(f"  clearance growth {th.growth_um:.2f} um [{th.growth_low_um:.2f}, {th.growth_high_um:.2f}]; {th.note}")
    print(f"  materials: {p.bearing_material.name} in {p.pedestal_material.name} ({psrc})")
    stated = sig.metadata.get("temperature_K")
    if notes["simulated_mean_omega_o_rpm"] is not None and stated is not None:
        print(f"  (the simulation's own temperature: {stated:g} K)")
    return 0
