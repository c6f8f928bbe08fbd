"""``thermobearing creep FILE``: the outer ring's creep speed from a recording (docs/diagnosis.rst §6)."""
from __future__ import annotations

import json
import math


def add_record_options(ap):
    """Options shared by ``creep`` and ``thermometry``: the record, the bearing, the speed, the estimator."""
    ap.add_argument("file", metavar="FILE", help="recording: CWRU/MFPT .mat, WAV, CSV/TXT, NetCDF")
    ap.add_argument("--bearing", help="catalogue name or TOML file (default: the bearing the recording names, "
                                      "else paper2021)")
    ap.add_argument("--rpm", type=float, help="shaft speed from a tachometer, rpm (default: measured on the "
                                              "record's 1x line, near the speed the file states)")
    ap.add_argument("--rpm-std", dest="rpm_std", type=float, default=0.0,
                    help="standard uncertainty of --rpm, rpm (default 0: exact)")
    ap.add_argument("--defect", choices=("auto", "outer", "inner"), default="auto",
                    help="fault series to use (default: the stronger of BPFO and BPFI)")
    ap.add_argument("--level", type=float, default=0.9, help="two-sided confidence level (default 0.9)")
    ap.add_argument("--slip", type=float,
                    help="kinematic uncertainty of the fault multiple, a fraction (default: 0 for a simulation of "
                         "this package, 0.01 for a recording)")
    ap.add_argument("--band", type=float, nargs=2, metavar=("LOW_HZ", "HIGH_HZ"),
                    help="demodulation band of the squared envelope (default: the whole band)")
    ap.add_argument("--channel", help="channel or variable (see `io.read_signal`)")
    ap.add_argument("--fs", type=float, help="sampling rate, Hz (overrides the file)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")


def register(sub):
    ap = sub.add_parser("creep", help="outer-ring creep speed from a vibration recording",
                        description="Outer-ring speed from the fault lines' ratio to the shaft line and, for an "
                                    "outer-race defect, from the load-zone sidebands; two independent estimates with "
                                    "intervals, the Cramer-Rao bound and a verdict: creeping, not creeping, cannot "
                                    "tell (docs/diagnosis.rst §6).")
    add_record_options(ap)
    ap.add_argument("--tolerance-rpm", dest="tolerance_rpm", type=float, default=1.0,
                    help="an interval within +-this means 'not creeping' (default 1 rpm)")
    ap.set_defaults(func=run)


def measure(args, tolerance_rpm=1.0):
    """Read the record named by ``args`` and estimate the creep: (CreepResult, signal, bearing, notes)."""
    from thermobearing.diagnosis.creep import DEFAULT_SLIP, estimate_creep
    from thermobearing.errors import InputError
    from thermobearing.io.readers import read_signal
    from thermobearing.model.catalogue import get_bearing, recording_bearing

    if args.fs is not None and not args.fs > 0:
        raise InputError(f"--fs {args.fs!r} is not allowed: the sampling rate must be > 0 Hz")
    if args.rpm is not None and not (math.isfinite(args.rpm) and args.rpm > 0):
        raise InputError(f"--rpm {args.rpm!r} is not allowed: the shaft speed must be > 0")
    if not (math.isfinite(args.rpm_std) and args.rpm_std >= 0):
        raise InputError(f"--rpm-std {args.rpm_std!r} is not allowed: a standard uncertainty >= 0 rpm")
    bearing = None if args.bearing is None else get_bearing(args.bearing)
    sig = read_signal(args.file, channel=args.channel, fs_Hz=args.fs)
    simulated = sig.metadata.get("attrs", {}).get("title") == "thermobearing simulation"
    if bearing is not None:
        bsrc = "--bearing"
    else:
        named = recording_bearing(sig.metadata, sig.channel)
        bearing, bsrc = named if named else (get_bearing("paper2021"), "default; pass --bearing")
    if args.rpm is not None:
        rpm, source = args.rpm, "tachometer"
    elif simulated:
        # A simulation's speed is imposed exactly; its pedestal signal may carry no 1x line.
        rpm, source = sig.rpm, "tachometer"
    else:
        rpm, source = sig.rpm, "file"
    slip = args.slip if args.slip is not None else (0.0 if simulated else DEFAULT_SLIP)
    res = estimate_creep(sig.samples, sig.fs_Hz, bearing=bearing, rpm=rpm, rpm_std=args.rpm_std,
                         rpm_source=source, defect=args.defect, level=args.level,
                         tolerance_rpm=tolerance_rpm, slip=slip,
                         band=None if args.band is None else tuple(args.band))
    shaft = ("--rpm" if args.rpm is not None else "the simulation (imposed)" if simulated
             else res.shaft_source if res.shaft_source != "file" else "the file's stated speed (no 1x line found)")
    notes = dict(bearing=bearing.name, bearing_source=bsrc, shaft_source=shaft, slip=slip,
                 slip_source="--slip" if args.slip is not None else
                 ("simulation: pure rolling" if simulated else "default for a recording"),
                 simulated_mean_omega_o_rpm=sig.metadata.get("mean_omega_o_rpm") if simulated else None)
    return res, sig, bearing, notes


def fmt_estimate(e, unit="rpm") -> str:
    if not e.available:
        return f"{e.method}: {e.verdict} ({e.reason})"
    extra = f", +-{e.bound_rpm:.3g} {unit} kinematic bound" if e.bound_rpm else ""
    sign = f"; sign: {e.sign_source}" if e.sign_source else ""
    return (f"{e.method}: {e.outer_rpm:+.3f} {unit} [{e.low_rpm:+.3f}, {e.high_rpm:+.3f}] "
            f"(std {e.std_rpm:.3g}{extra}; Cramer-Rao bound {e.crb_rpm:.3g}) -> {e.verdict}{sign}")


def run(args) -> int:
    res, sig, bearing, notes = measure(args, args.tolerance_rpm)
    if args.json:
        out = res.to_dict()
        out.update(file=str(args.file), channel=sig.channel, **notes)
        print(json.dumps(out))
        return 0
    print(f"{args.file}: {res.verdict}  (outer-ring creep, {100 * res.level:g} % intervals)")
    print(f"bearing {bearing.name} ({notes['bearing_source']}); {res.defect}-race series ({res.defect_source}) at "
          f"{res.fault_Hz:.4f} +- {res.fault_std_Hz:.2g} Hz; shaft {res.shaft_rpm:.3f} +- {res.shaft_std_rpm:.2g} rpm "
          f"({notes['shaft_source']}); slip bound {notes['slip']:g} ({notes['slip_source']})")
    for e in (res.ratio, res.sidebands, res.combined):
        print("  " + fmt_estimate(e))
    if notes["simulated_mean_omega_o_rpm"] is not None:
        print(f"  (the simulation's own mean spin: {notes['simulated_mean_omega_o_rpm']:+.3f} rpm)")
    return 0
