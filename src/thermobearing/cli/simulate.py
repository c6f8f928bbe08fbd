"""``thermobearing simulate``: one run of the dynamic model to a NetCDF file (and a plot)."""
from __future__ import annotations

import os
import time

from thermobearing.model.config import load_toml
from thermobearing.io.outputs import check_distinct, check_figure, check_netcdf_name, check_writable, write_netcdf
from thermobearing.model.params import PRESETS, preset, with_overrides
from thermobearing.renames import add_alias

#: command-line option -> parameter key of :func:`thermobearing.model.params.with_overrides`
OPTIONS = {
    "defect": "defect", "temperature_K": "temperature_K", "speed_rpm": "speed_rpm", "load_N": "load_N",
    "duration_s": "duration_s", "spin_mode": "spin_mode", "time_step_s": "time_step_s",
    "output_rate_Hz": "output_rate_Hz", "snr_dB": "snr_dB", "noise_seed": "noise_seed",
}


EXAMPLES = """examples:
  thermobearing simulate --defect outer --temperature-K 600 --output-rate-Hz 10000 --out outer600.nc --plot outer600.png
  thermobearing simulate --config run.toml --set model.traction_coefficient=0.01 --out run.nc
  thermobearing diagnose outer600.nc                  # the simulated pedestal acceleration, diagnosed
"""


def register(sub):
    p = preset("paper2021")

    def default(value, unit=""):
        shown = f"{value:g}{unit}" if isinstance(value, float) else str(value)
        return f"(default {shown} in paper2021, or --config's)"

    ap = sub.add_parser("simulate", help="simulate one run and write a NetCDF file",
                        description="Simulate the fault dynamic model (docs/model.rst) for one operating point. "
                                    "Options override the preset or the --config file; every other parameter "
                                    "is reachable with --set (`thermobearing config` lists them all).")
    src = ap.add_mutually_exclusive_group()
    src.add_argument("--preset", default="paper2021", choices=PRESETS, help="parameter preset (default paper2021)")
    src.add_argument("--config", metavar="TOML", help="configuration file (see `thermobearing config`)")
    ap.add_argument("--defect", metavar="KIND",
                    help="localized defect: inner, outer, ball, none, or several joined by + (e.g. inner+ball) "
                         f"{default(p.defect.location)}")
    ap.add_argument("--temperature-K", dest="temperature_K", type=float, metavar="K",
                    help=f"operating temperature, K {default(p.operating.temperature_K, ' K')}")
    ap.add_argument("--speed-rpm", dest="speed_rpm", type=float, metavar="RPM",
                    help=f"shaft speed, rpm {default(p.operating.speed_rpm, ' rpm')}")
    ap.add_argument("--load-N", dest="load_N", type=float, metavar="N",
                    help=f"radial load on the inner ring, N {default(p.operating.load_N, ' N')}")
    ap.add_argument("--duration-s", dest="duration_s", type=float, metavar="S",
                    help=f"simulated time, s {default(p.numerics.duration_s, ' s')}")
    ap.add_argument("--spin-mode", dest="spin_mode", choices=("dynamic", "prescribed", "fixed"),
                    help="outer-ring spin: the paper's dynamic equations, the prescribed temperature law, or "
                         f"none (docs/model.rst §10) {default(p.model.spin_mode)}")
    ap.add_argument("--time-step-s", dest="time_step_s", type=float, metavar="S",
                    help=f"integrator time step, s {default(p.numerics.time_step_s, ' s')}")
    ap.add_argument("--output-rate-Hz", dest="output_rate_Hz", type=float, metavar="HZ",
                    help=f"sampling rate of the stored signals, Hz {default(p.numerics.output_rate_Hz, ' Hz')}")
    ap.add_argument("--snr-dB", dest="snr_dB", type=float, metavar="DB",
                    help="add white sensor noise to the acceleration at this SNR, dB (default: no noise)")
    ap.add_argument("--noise-seed", dest="noise_seed", type=int, metavar="SEED",
                    help=f"seed of the sensor noise, sensor.noise_seed (default: {p.sensor.noise_seed})")
    add_alias(ap, "--seed", "--noise-seed", type=int)  # the key is noise_seed: one spelling
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="any other parameter, e.g. --set model.traction_coefficient=0.01 (repeatable)")
    ap.add_argument("--out", default="run.nc", help="output NetCDF file (default run.nc)")
    ap.add_argument("--plot", metavar="PNG", help="also write a time-series figure (PNG, PDF, SVG by suffix)")
    ap.add_argument("--overwrite", action="store_true", help="replace existing output files")
    ap.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    # a refused value is named as the option typed (--load-N), not as the parameter it sets
    ap.set_defaults(func=run, _keyword_dests={"defect.location": "defect", **{
        f"{section}.{key}": opt for opt, key in OPTIONS.items() for section in ("operating", "numerics", "sensor", "model")}})


#: Memory a run needs per row of its internal record (``duration_s * record_rate_Hz`` rows),
#: bytes: the record, the accelerations and the decimation (measured: 353 B), plus 8 per ball
#: with ``store_ball_forces``.
BYTES_PER_ROW, BYTES_PER_BALL_ROW = 360, 8


def memory_estimate_bytes(p) -> float:
    """Peak memory of ``simulate(p)``, bytes (see :data:`BYTES_PER_ROW`)."""
    n = p.numerics
    rows = n.duration_s * n.record_rate_Hz
    return rows * (BYTES_PER_ROW + (BYTES_PER_BALL_ROW * p.bearing.n_balls if n.store_ball_forces else 0))


def memory_limit_bytes() -> float:
    """Half the physical memory of this machine (16 GiB where it cannot be read)."""
    try:
        return 0.5 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 16 * 1024.0**3


def check_memory(p) -> None:
    """Refuse, before it starts, a run that would need more than :func:`memory_limit_bytes`."""
    from thermobearing.errors import InputError

    need, limit = memory_estimate_bytes(p), memory_limit_bytes()
    if need > limit:
        n = p.numerics
        raise InputError(f"this run would need about {need / 1e9:.3g} GB of memory ({n.duration_s:g} s x "
                         f"{n.record_rate_Hz:g} Hz internal record x {need / (n.duration_s * n.record_rate_Hz):.0f} B): "
                         f"at most {limit / 1e9:.3g} GB (half this machine's memory) are allowed; shorten "
                         "--duration-s or lower numerics.record_rate_Hz")


def parse_set(items) -> dict:
    """``KEY=VALUE`` strings to a dict, values parsed as TOML scalars (numbers, true/false, strings)."""
    import tomllib

    from thermobearing.errors import InputError

    out = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--set {item!r} is not allowed: write KEY=VALUE")
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw.strip()
        if key.strip() in out and out[key.strip()] != value:  # the last would silently win
            raise InputError(f"--set {key.strip()} is given twice ({out[key.strip()]!r} and {value!r}): give it once")
        out[key.strip()] = value
    return out


def _settle_message(args, base, options, sets) -> str:
    """The run no longer than its settling time, said with the options that set each (the model's
    own message names only numerics.settle_time_s, though --duration-s is what was typed)."""
    source = f"--config {args.config}" if args.config is not None else f"preset {args.preset}"

    def said(short, flag=None):
        if flag is not None and short in options:
            return f"{flag} {options[short]:g}", float(options[short])
        for k in (f"numerics.{short}", short):
            if k in sets:
                return f"--set {k}={sets[k]}", float(sets[k])
        value = getattr(base.numerics, short)
        return f"numerics.{short} = {value:g} ({source})", float(value)

    duration, _ = said("duration_s", "--duration-s")
    settle, settle_s = said("settle_time_s")
    how = (f"give --duration-s more than {settle_s:g}, or a shorter settling time with "
           "--set numerics.settle_time_s=...")
    if settle.startswith("--") and not duration.startswith("--"):
        return (f"{settle} is not allowed with {duration}: the settling time (the initial transient, excluded from "
                f"the spectra) must be shorter than the run; {how}")
    return (f"{duration} is not allowed with {settle}: the run must be longer than its settling time (the initial "
            f"transient, excluded from the spectra); {how}")


def run(args) -> int:
    from thermobearing.errors import InputError
    from thermobearing.model.simulate import simulate

    # `--config "$UNSET"` is a mistake, not a request for the preset
    base = load_toml(args.config) if args.config is not None else preset(args.preset)
    options = {key: getattr(args, opt) for opt, key in OPTIONS.items() if getattr(args, opt) is not None}
    sets = parse_set(args.set)
    for key in set(options) & set(sets):
        if options[key] != sets[key]:
            flag = "--" + next(opt for opt, k in OPTIONS.items() if k == key).replace("_", "-")
            raise InputError(f"{flag} {options[key]!r} and --set {key}={sets[key]!r} set the same parameter: "
                             "give it once")
    # a list of pairs, not a merged dict: with_overrides refuses two spellings of one parameter
    # (--temperature-K 300 with --set operating.temperature_K=400), which a dict would keep both of
    try:
        p = with_overrides(base, dict(options), **{k: v for k, v in sets.items() if k not in options})
    except InputError as exc:
        if not str(exc).startswith("numerics.settle_time_s = "):
            raise
        raise InputError(_settle_message(args, base, options, sets)) from None
    check_memory(p)
    check_writable(args.out, args.overwrite)
    check_netcdf_name(args.out)
    if args.plot is not None:
        check_figure(args.plot, args.overwrite)
    check_distinct({"--out": args.out, "--plot": args.plot}, {"--config": args.config})
    t0 = time.perf_counter()
    ds = simulate(p, progress=False if args.quiet else None)
    wall = time.perf_counter() - t0
    write_netcdf(ds, args.out, args.overwrite)
    if args.plot is not None:
        from thermobearing.model.plots import plot_run

        plot_run(ds, args.plot, args.overwrite)
    if not args.quiet:
        a = ds.attrs
        print(f"wrote {args.out}: {p.defect.location} defect, T = {p.operating.temperature_K:g} K, "
              f"{p.numerics.duration_s:g} s in {wall:.1f} s wall; mean omega_o = {a['mean_omega_o_rpm']:.2f} rpm, "
              f"f_I = {a['f_inner_defect_Hz']:.2f} Hz, f_O = {a['f_outer_defect_Hz']:.2f} Hz, "
              f"2 x BSF = {a['f_ball_defect_Hz']:.2f} Hz, "
              f"impacts {a['n_impacts_inner'] + a['n_impacts_outer'] + a['n_impacts_ball']}")
        if args.plot is not None:
            print(f"plot: {args.plot}")
    return 0
