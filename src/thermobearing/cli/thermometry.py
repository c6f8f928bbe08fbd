"""``thermobearing thermometry FILE --spin-law LAW``: temperature from the outer ring's creep (docs/howto/thermometry.rst)."""
from __future__ import annotations

import json

from thermobearing.cli.creep import add_record_options, fmt_estimate, measure
from thermobearing.renames import add_alias


def register(sub):
    ap = sub.add_parser("thermometry", help="bearing temperature from the outer ring's creep",
                        description="Creep speed (as `thermobearing creep`) -> clearance growth through a spin law -> "
                                    "temperature through the thermal fit model of the bearing's and housing's "
                                    "materials (docs/model.rst §2), with an interval that holds the law's own "
                                    "uncertainty (docs/howto/thermometry.rst).")
    add_record_options(ap)
    ap.add_argument("--spin-law", dest="spin_law", metavar="LAW",
                    help="spin law (required): rolling, tables, tables-2pi, experiment (docs/model.rst §10), or a law "
                         "file from `thermobearing calibrate --spin-law-out`")
    add_alias(ap, "--law", "--spin-law", metavar="LAW")
    ap.add_argument("--config", metavar="TOML",
                    help="run configuration giving the materials, pedestal and fit clearance (default: a "
                         "simulation's own, or the catalogue bearing's materials with the paper's housing)")
    ap.set_defaults(func=run)


def thermal_fit(args, sig, bearing):
    """The bearing's thermal fit model (materials, housing, fit): from --config, a simulation's own
    configuration, or the catalogue's materials; one-line refusal when unknown."""
    from thermobearing.diagnosis.thermometry import thermal_fit_for

    return thermal_fit_for(bearing, sig, args.config, bearing_given=args.bearing is not None)


def run(args) -> int:
    from thermobearing.cli import channel_text
    from thermobearing.diagnosis.spinlaw import law_constant
    from thermobearing.diagnosis.thermometry import check_fit, temperature_from_creep
    from thermobearing.errors import InputError
    from thermobearing.model.catalogue import get_bearing

    if args.spin_law is None:
        raise InputError("--spin-law is required: a named spin law (rolling, tables, tables-2pi, experiment) or a "
                         "law file from `thermobearing calibrate --spin-law-out`")
    law = law_constant(args.spin_law)
    if args.config is not None:
        from thermobearing.model.config import load_toml

        load_toml(args.config)  # a bad --config is refused before the record is processed, not after
    if args.bearing is not None:
        # Refuse a bearing without known materials or without clearance growth before any signal processing.
        bearing = get_bearing(args.bearing)
        check_fit(thermal_fit(args, None, bearing), f"bearing {bearing.name!r}")
    res, sig, bearing, notes = measure(args)
    fit = thermal_fit(args, sig, bearing)
    check_fit(fit, f"bearing {bearing.name!r}")
    est = res.combined if res.combined.available else res.ratio
    if not est.available:
        raise InputError("no creep estimate: " + est.reason)
    th = temperature_from_creep(est.outer_rpm, est.std_rpm, est.bound_rpm, res.speed_rpm, res.speed_rpm_std, law, fit,
                                confidence_level=args.confidence_level)
    if args.json:
        out = {"thermometry": th.to_dict(), "creep": res.to_dict(), "materials_source": fit.source,
               "file": str(args.file), "channel": sig.channel, "channel_source": sig.metadata.get("channel_source"),
               "stated_temperature_K": sig.metadata.get("temperature_K"), **notes}
        print(json.dumps(out))
        return 0
    print(f"{args.file}: T = {th.temperature_K:.1f} K [{th.low_K:.1f}, {th.high_K:.1f}] ({100 * th.confidence_level:g} %)"
          + (" -- at or below the reference temperature" if th.below_reference else ""))
    print(f"  creep {fmt_estimate(est)}")
    print(f"  bearing {bearing.name} ({notes['bearing_source']}), channel {channel_text(sig, args.channel is not None)}")
    print(f"  clearance growth {th.growth_um:.2f} um [{th.growth_low_um:.2f}, {th.growth_high_um:.2f}]; {th.note}")
    print(f"  materials: {fit.materials} ({fit.source})")
    stated = sig.metadata.get("temperature_K")
    if notes["simulated_mean_omega_o_rpm"] is not None and stated is not None:
        print(f"  (the simulation's own temperature: {stated:g} K)")
    return 0
