"""``thermobearing creep FILE``: the outer ring's creep speed from a recording (docs/howto/creep.rst)."""
from __future__ import annotations

import json
import math

from thermobearing.renames import add_alias


def add_record_options(ap):
    """Options shared by ``creep`` and ``thermometry``: the record, the bearing, the speed, the estimator."""
    ap.add_argument("file", metavar="FILE", help="recording: CWRU/MFPT .mat, WAV, CSV/TXT, NetCDF")
    ap.add_argument("--bearing", help="catalogue name or TOML file (default: the bearing the recording names: "
                                      "CWRU, MFPT, IMS, a simulation, a CSV sidecar); required when it names none")
    ap.add_argument("--speed-rpm", dest="speed_rpm", type=float,
                    help="shaft speed from a tachometer, rpm (default: measured on the record's 1x line, near the "
                         "speed the file states; required when the file states none)")
    add_alias(ap, "--rpm", "--speed-rpm", type=float)
    ap.add_argument("--speed-rpm-std", dest="speed_rpm_std", type=float,
                    help="standard uncertainty of --speed-rpm, rpm (default 0: exact; only with --speed-rpm)")
    add_alias(ap, "--rpm-std", "--speed-rpm-std", type=float)
    ap.add_argument("--defect", choices=("auto", "outer", "inner"), default="auto",
                    help="fault series to use (default: the stronger of BPFO and BPFI)")
    ap.add_argument("--confidence-level", dest="confidence_level", type=float,
                    help="two-sided confidence level of the intervals (default 0.9)")
    add_alias(ap, "--level", "--confidence-level", type=float)
    ap.add_argument("--slip", type=float,
                    help="kinematic uncertainty of the fault multiple, a fraction (default: 0 for a simulation of "
                         "this package, 0.01 for a recording)")
    ap.add_argument("--band", type=float, nargs=2, metavar=("LOW_HZ", "HIGH_HZ"),
                    help="demodulation band of the squared envelope (default: the whole band)")
    ap.add_argument("--channel", help="channel or variable (see `io.read_signal`)")
    ap.add_argument("--fs-Hz", dest="fs_Hz", type=float, help="sampling rate, Hz (default: from the file)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")


def register(sub):
    ap = sub.add_parser("creep", help="outer-ring creep speed from a vibration recording",
                        description="Outer-ring speed from the fault lines' ratio to the shaft line and, for an "
                                    "outer-race defect, from the load-zone sidebands; two independent estimates with "
                                    "intervals, the Cramer-Rao bound and a verdict: creeping, not creeping, cannot "
                                    "tell (docs/howto/creep.rst).")
    add_record_options(ap)
    ap.add_argument("--tolerance-rpm", dest="tolerance_rpm", type=float, default=1.0,
                    help="an interval within +-this means 'not creeping' (default 1 rpm)")
    ap.set_defaults(func=run)


def measure(args, tolerance_rpm=1.0):
    """Read the record named by ``args`` and estimate the creep: (CreepResult, signal, bearing, notes)."""
    from thermobearing.cli import check_fs_option, check_speed_option
    from thermobearing.diagnosis.creep import creep_from_file
    from thermobearing.errors import InputError

    check_fs_option(args.fs_Hz)
    check_speed_option(args.speed_rpm)
    if args.speed_rpm_std is not None and args.speed_rpm is None:
        # Without a tachometer speed the record's 1x line gives the speed and its own uncertainty:
        # an uncertainty given for no speed would be dropped silently.
        raise InputError(f"--speed-rpm-std {args.speed_rpm_std!r} is not allowed without --speed-rpm: it is the "
                         "uncertainty of the tachometer speed given with --speed-rpm")
    if args.speed_rpm_std is None:
        args.speed_rpm_std = 0.0
    if not (math.isfinite(args.speed_rpm_std) and args.speed_rpm_std >= 0):
        raise InputError(f"--speed-rpm-std {args.speed_rpm_std!r} is not allowed: a standard uncertainty >= 0 rpm")
    if args.confidence_level is None:
        args.confidence_level = 0.9
    if not 0 < args.confidence_level < 1:  # named by its option, as calibrate does
        raise InputError(f"--confidence-level {args.confidence_level!r} is not allowed: a confidence level between 0 "
                         "and 1")
    return creep_from_file(args.file, bearing=args.bearing, speed_rpm=args.speed_rpm, speed_rpm_std=args.speed_rpm_std,
                           defect=args.defect, confidence_level=args.confidence_level, tolerance_rpm=tolerance_rpm,
                           slip=args.slip,
                           band_Hz=None if args.band is None else tuple(args.band), channel=args.channel,
                           fs_Hz=args.fs_Hz)


def fmt_estimate(e, unit="rpm") -> str:
    if not e.available:
        return f"{e.method}: {e.verdict} ({e.reason})"
    kin = e.bound_rpm - e.interference_rpm
    parts = ([f"kinematic {kin:.3g}"] if kin > 1e-12 else []) + \
        ([f"neighbouring lines {e.interference_rpm:.3g}"] if e.interference_rpm > 1e-12 else [])
    extra = f", +-{e.bound_rpm:.3g} {unit} bound ({', '.join(parts)})" if parts else ""
    sign = f"; sign: {e.sign_source}" if e.sign_source else ""
    corr = f"; correlation of the lines' errors {e.correlation}" if e.correlation not in ("", "measured") else ""
    return (f"{e.method}: {e.outer_rpm:+.3f} {unit} [{e.low_rpm:+.3f}, {e.high_rpm:+.3f}] "
            f"(std {e.std_rpm:.3g}{extra}; Cramer-Rao bound {e.crb_rpm:.3g}{corr}) -> {e.verdict}{sign}")


def fmt_combined(res) -> str:
    """The combined estimate's line; without a sideband estimate it is the fault-line estimate itself,
    said so rather than printed a second time under that estimate's own name."""
    if res.combined.method != "combined":
        return f"combined: the {res.combined.method} estimate alone (no sideband estimate to combine) -> {res.combined.verdict}"
    return fmt_estimate(res.combined)


def run(args) -> int:
    from thermobearing.cli import channel_text

    res, sig, bearing, notes = measure(args, args.tolerance_rpm)
    if args.json:
        out = res.to_dict()
        out.update(file=str(args.file), channel=sig.channel, channel_source=sig.metadata.get("channel_source"), **notes)
        print(json.dumps(out))
        return 0
    print(f"{args.file}: {res.verdict}  (outer-ring creep, {100 * res.confidence_level:g} % intervals)")
    print(f"bearing {bearing.name} ({notes['bearing_source']}), channel {channel_text(sig, args.channel is not None)}; "
          f"{res.defect}-race series ({res.defect_source}) at "
          f"{res.fault_Hz:.4f} +- {res.fault_std_Hz:.2g} Hz; shaft {res.speed_rpm:.3f} +- {res.speed_rpm_std:.2g} rpm "
          f"({notes['speed_rpm_source']}); slip bound {notes['slip']:g} ({notes['slip_source']})")
    print("  " + fmt_estimate(res.ratio))
    print("  " + fmt_estimate(res.sidebands))
    print("  " + fmt_combined(res))
    if notes["simulated_mean_omega_o_rpm"] is not None:
        print(f"  (the simulation's own mean spin: {notes['simulated_mean_omega_o_rpm']:+.3f} rpm)")
    return 0
