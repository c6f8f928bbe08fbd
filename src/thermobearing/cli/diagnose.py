"""``thermobearing diagnose FILE``: automatic bearing diagnosis of a recorded signal (docs/diagnosis.rst §2-3)."""
from __future__ import annotations

import json
import math

from thermobearing.renames import add_alias


EXAMPLES = """examples:
  thermobearing data fetch cwru/130.mat && thermobearing diagnose "$(thermobearing data path cwru/130.mat)"
  thermobearing diagnose recording.csv --fs-Hz 20000 --speed-rpm 1800 --bearing 6205-2RS --json
  thermobearing diagnose run.nc --plot diagnosis.png     # a simulation (simulate --output-rate-Hz 10000): bearing, speed, temperature from the file
"""


def register(sub):
    ap = sub.add_parser("diagnose", help="diagnose a bearing from a vibration recording",
                        description="Squared envelope spectra by Smith & Randall's three methods (raw, "
                                    "cepstral pre-whitening, DRS + fast kurtogram), fault-family evidence "
                                    "and a verdict: healthy, inner, outer, ball or not diagnosable.")
    ap.add_argument("file", metavar="FILE", help="recording: CWRU/MFPT .mat, WAV, CSV/TXT, NetCDF")
    ap.add_argument("--bearing", help="catalogue name or TOML file (default: the bearing the recording names: "
                                      "CWRU drive-end/fan-end channel, MFPT, IMS, a simulation, a CSV sidecar); "
                                      "required when the recording names none")
    ap.add_argument("--speed-rpm", dest="speed_rpm", type=float, help="shaft speed, rpm (default: from the file)")
    add_alias(ap, "--rpm", "--speed-rpm", type=float)
    ap.add_argument("--temperature-K", dest="temperature_K", type=float,
                    help="operating temperature, K: outer-ring spin from the spin law (default: the "
                         "temperature a simulation file or a CSV sidecar states, else none: outer ring fixed)")
    ap.add_argument("--spin-law", dest="spin_law", metavar="LAW",
                    help="named outer-ring spin law used with the temperature (docs/model.rst §10): rolling, "
                         "tables, tables-2pi or experiment (default: a simulation file's own spin: its prescribed law, "
                         "or the mean spin of a dynamic or fixed-ring run; else rolling)")
    ap.add_argument("--outer-rpm", dest="outer_rpm", type=float, help="known outer-ring speed, rpm, signed (negative: backward); default: from --temperature-K, "
                         "else 0 (fixed)")
    ap.add_argument("--channel", help="channel or variable: DE, FE, BA (CWRU), a column name or number, a NetCDF variable "
                         "(default: the file's main channel; see `io.read_signal`)")
    ap.add_argument("--fs-Hz", dest="fs_Hz", type=float, help="sampling rate, Hz (default: from the file)")
    ap.add_argument("--sensitivity", type=float, help="physical units per count / full scale (WAV; default: 1)")
    ap.add_argument("--resolution-Hz", dest="resolution_Hz", type=float,
                    help="coarsest SES resolution accepted, Hz: it sets the shortest record and the least "
                         "block length, and a finer one is used where the blocks allow (JSON methods.*.bin_Hz) "
                         "(default: smallest sideband spacing / 4)")
    ap.add_argument("--set", dest="set", action="append", default=[], metavar="KEY=VALUE",
                    help="change one diagnosis threshold of diagnosis.Settings (repeatable), e.g. "
                         "threshold_dB=12 or drs=false; the defaults are the ones documented")
    add_alias(ap, "--setting", "--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    ap.add_argument("--plot", metavar="PNG", help="also write the SES and kurtogram figure (PNG, PDF, SVG by suffix)")
    ap.add_argument("--overwrite", action="store_true", help="replace an existing --plot file")
    ap.set_defaults(func=run)


def run(args) -> int:
    from thermobearing.cli import channel_text, check_fs_option, check_speed_option
    from thermobearing.model.catalogue import get_bearing, recording_bearing
    from thermobearing.diagnosis.verdict import Settings, check_temperature, diagnose, stated_temperature
    from thermobearing.errors import InputError
    from thermobearing.io.readers import read_signal
    from thermobearing.io.outputs import check_distinct, check_figure

    check_fs_option(args.fs_Hz)
    check_speed_option(args.speed_rpm)
    if args.temperature_K is not None and args.outer_rpm is not None:
        raise InputError("--temperature-K and --outer-rpm are not allowed together: the outer-ring spin comes "
                         "from one of them (the spin law at that temperature, or the speed given)")
    check_temperature(args.temperature_K, "--temperature-K")
    settings = Settings.from_strings(args.set)
    bearing = None if args.bearing is None else get_bearing(args.bearing)
    if args.plot is not None:
        check_figure(args.plot, args.overwrite)
        check_distinct({"--plot": args.plot}, {"FILE": args.file})
    sig = read_signal(args.file, channel=args.channel, fs_Hz=args.fs_Hz, sensitivity=args.sensitivity,
                      speed_rpm=args.speed_rpm)
    if sig.speed_rpm is None:
        raise InputError(f"{args.file}: the file gives no shaft speed: pass --speed-rpm")
    speed_source = _speed_source(args, sig)
    if bearing is not None:
        bearing_source = "--bearing"
    else:
        named = recording_bearing(sig.metadata, sig.channel)
        if not named:
            # A guessed geometry gives confident verdicts at the wrong frequencies: refuse instead.
            raise InputError(f"{args.file}: the recording names no bearing: pass --bearing (a catalogue name "
                             "such as 6205-2RS, or a TOML file with a [bearing] table)")
        bearing, bearing_source = named
    temperature_K, temperature_source = args.temperature_K, "--temperature-K"
    stated = stated_temperature(sig) if temperature_K is None and args.outer_rpm is None else None
    if stated is not None:
        temperature_K, temperature_source = stated, "file"
    elif temperature_K is None:
        temperature_source = None
    if args.outer_rpm is not None:
        # Rings turning (nearly) together are refused by diagnose() itself, for every caller.
        if not (math.isfinite(args.outer_rpm) and abs(args.outer_rpm) < 1e5):
            raise InputError(f"--outer-rpm {args.outer_rpm!r} is not allowed: a finite speed below 1e5 rpm in "
                             "magnitude")
    if args.spin_law is not None and temperature_K is None and args.outer_rpm is None:
        # As frequencies: a law without a temperature gives no spin, and the law would be dropped unsaid.
        raise InputError(f"--spin-law {args.spin_law} needs --temperature-K: the spin follows from the temperature "
                         "(the file states none)")
    spin_law, spin = _spin_law(args, sig, bearing, temperature_K)
    d = diagnose(sig.samples, sig.fs_Hz, bearing=bearing, speed_rpm=sig.speed_rpm, temperature_K=temperature_K,
                 outer_rpm=args.outer_rpm, resolution_Hz=args.resolution_Hz, settings=settings,
                 spin_law=spin_law)
    if spin is not None:
        # at the speed used (measured on the record where it could be), as the search was
        spin = {**spin, "outer_rpm": 60.0 * d.frequencies["outer_Hz"]}
    if args.plot is not None:
        d.plot(args.plot, overwrite=args.overwrite)
    if args.json:
        out = d.to_dict()
        out["file"] = str(args.file)
        out["channel"] = sig.channel
        out["channel_source"] = sig.metadata.get("channel_source")
        out["unit"] = sig.unit
        out["bearing"] = bearing.name
        out["bearing_source"] = bearing_source
        # speed_rpm is the speed used: the record's own where the given one is off it (speed_measurement)
        out["speed_rpm_source"] = "measured on the record" if d.speed_measured_used else speed_source
        out["speed_rpm_given_source"] = speed_source
        out["temperature_source"] = temperature_source
        out["spin_law"] = spin
        print(json.dumps(out))
    else:
        print(f"{args.file}: {d.verdict}  ({d.reason})")
        temp = "" if temperature_K is None else f", {temperature_K:g} K ({temperature_source})"
        chan = channel_text(sig, args.channel is not None)
        print(f"bearing {bearing.name} ({bearing_source}), channel {chan}, {sig.speed_rpm:g} rpm given ({speed_source}), "
              f"fs {sig.fs_Hz:g} Hz{temp}")
        print(f"shaft speed {d.speed_note}")
        if spin is not None:
            print(f"spin law {spin['name']}: {spin['outer_rpm']:+.2f} rpm at {temperature_K:g} K; {spin['reason']}")
        elif args.outer_rpm is not None:
            print(f"outer ring {args.outer_rpm:+g} rpm (--outer-rpm)")
        else:
            # The search assumes a fixed outer ring: say so, a creeping ring moves every fault line.
            print("outer ring fixed (assumed: no --temperature-K, --outer-rpm or spin stated by the file)")
        print("scores: " + ", ".join(f"{k} {v:.1f}" for k, v in d.scores.items()))
        kg = d.kurtogram
        print(f"kurtogram band {kg.band_Hz[0]:.0f}-{kg.band_Hz[1]:.0f} Hz (level {kg.level:.1f}, "
              f"excess kurtosis {kg.kurtosis_max:.2f}); search tolerance +-{100 * d.tolerance:.1f} %")
        if d.apparent_slip is not None:
            # a ball named on its cage comb: the ratio is the cage's slip, no outer-ring spin (None)
            spin = "" if d.apparent_outer_rpm is None else f", or an outer-ring spin of {d.apparent_outer_rpm:.1f} rpm"
            print(f"measured/kinematic ratio {d.ratio:.4f}: apparent slip {100 * d.apparent_slip:.2f} %{spin}")
        if args.plot is not None:
            print(f"plot: {args.plot}")
    return 0


def _spin_law(args, sig, bearing, temperature_K):
    """The spin law for diagnose() and its account for the output: (law or callable, dict or None)
    (:func:`thermobearing.diagnosis.spin_source.recording_spin_law`)."""
    from thermobearing.diagnosis.spin_source import recording_spin_law
    from thermobearing.errors import InputError

    if args.spin_law is not None and args.outer_rpm is not None:
        raise InputError("--spin-law and --outer-rpm are not allowed together: the outer-ring spin comes "
                         "from one of them")
    if args.outer_rpm is not None:
        return None, None
    try:
        return recording_spin_law(sig.metadata, bearing, sig.speed_rpm, temperature_K, args.spin_law)
    except InputError as exc:
        raise InputError(str(exc).replace("spin law ", "--spin-law ", 1)) from None


def _speed_source(args, sig) -> str:
    """Where the shaft speed came from, for the output (``speed_rpm_source``, as ``creep`` says it)."""
    if args.speed_rpm is not None:
        return "--speed-rpm"
    variable = sig.metadata.get("rpm_variable")
    return f"file variable {variable}" if variable else "file"
