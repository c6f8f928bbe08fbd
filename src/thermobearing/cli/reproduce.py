"""``thermobearing reproduce``: the paper's temperature study, tables, report and figures."""
from __future__ import annotations


EXAMPLES = """examples:
  thermobearing reproduce                          # about 30 s on 2 cores; writes reproduction/report.md
  thermobearing reproduce --duration-s 0.5 --temperatures-K 100 600 --out quick
"""


def register(sub):
    ap = sub.add_parser("reproduce", help="reproduce the paper's Tables 3-5 and Figures 6-9",
                        description="Run the paper's case set (inner and outer defect, 100-600 K, 2400 rpm, 100 N) "
                                    "in parallel and write tables.json, report.md and PNG figures.")
    ap.add_argument("--out", default="reproduction", help="output folder (default reproduction/)")
    ap.add_argument("--spin-mode", choices=("prescribed", "dynamic", "both"), default="both",
                    help="outer-ring spin closure: the prescribed law, the paper's dynamic equations, or both "
                         "(docs/model.rst §10)")
    ap.add_argument("--spin-law", dest="spin_laws", nargs="+", default=None, metavar="LAW",
                    help="spin laws of the prescribed mode, one run set each (default: tables tables-2pi "
                         "experiment rolling; docs/model.rst §10)")
    ap.add_argument("--phases-deg", dest="phases_deg", type=float, nargs="+", default=None, metavar="DEG",
                    help="unbalance phases of every case; spreads are over them (default 0 120 240)")
    ap.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    ap.add_argument("--duration-s", type=float, default=None, help="run length, s; shorter for a quick look (default: 1.0, the paper's)")
    ap.add_argument("--temperatures-K", type=float, nargs="+", default=None, help="a subset of the paper's temperatures, K (default: 100 200 300 400 500 600)")
    ap.add_argument("--no-amplitude-study", action="store_true", help="skip the amplitude parameter study")
    ap.add_argument("--overwrite", action="store_true",
                    help="replace the tables, report and figures of an earlier reproduction in --out")
    ap.add_argument("--quiet", action="store_true", help="no progress bars, no summary")
    ap.set_defaults(_keyword_dests={"numerics.duration_s": "duration_s"}, func=run)


def run(args) -> int:
    from thermobearing.errors import InputError
    from thermobearing.reproduce.run import (PHASES_DEG, PRESCRIBED_LAWS, SPIN_MODES, TEMPERATURES_K, acceptance,
                                             reproduce)
    from thermobearing.reproduce.summary import count_words

    if args.workers is not None and args.workers < 1:
        raise InputError(f"--workers {args.workers} is not allowed: at least 1")
    modes = SPIN_MODES if args.spin_mode == "both" else (args.spin_mode,)
    temps = tuple(args.temperatures_K) if args.temperatures_K else TEMPERATURES_K
    for t in temps:
        if t not in TEMPERATURES_K:
            raise InputError(f"--temperatures-K {t:g} is not allowed: the paper's cases are 100, 200, ..., 600")
    if len(set(temps)) != len(temps):
        raise InputError(f"--temperatures-K {' '.join(f'{t:g}' for t in temps)} is not allowed: each at most once")
    if args.duration_s is not None:
        import math

        from thermobearing.model.params import preset

        settle = preset().numerics.settle_time_s
        if not math.isfinite(args.duration_s) or args.duration_s <= settle + 0.2:
            raise InputError(f"--duration-s {args.duration_s:g} is not allowed: must be longer than {settle + 0.2:g} s "
                             f"(the {settle:g} s settling time plus more than 0.2 s analysed; the paper's analysis "
                             "uses 1.0)")
    if args.spin_laws and args.spin_mode == "dynamic":
        raise InputError(f"--spin-law {' '.join(args.spin_laws)} is not allowed with --spin-mode dynamic: the laws are "
                         "those of the prescribed mode (--spin-mode prescribed or both)")
    laws = tuple(law.strip().lower() for law in args.spin_laws) if args.spin_laws else PRESCRIBED_LAWS
    from thermobearing.model.spin import LAW_NAMES

    for law in laws:
        if law not in LAW_NAMES:  # here, naming the option, rather than in reproduce() naming its keyword
            raise InputError(f"--spin-law {law!r} is not allowed: one of " + ", ".join(LAW_NAMES))
    phases = tuple(args.phases_deg) if args.phases_deg else PHASES_DEG
    for ph in phases:
        if not -360.0 <= ph <= 360.0:
            raise InputError(f"--phases-deg {ph:g} is not allowed: between -360 and 360")
    r = reproduce(args.out, spin_modes=modes, workers=args.workers, progress=False if args.quiet else None,
                  temperatures=temps, duration_s=args.duration_s, amplitude_study=not args.no_amplitude_study,
                  overwrite=args.overwrite, laws=laws, phases=phases)
    acc = acceptance(r.tables)
    if not args.quiet:
        for run in r.tables["runs"]:
            for d in ("inner", "outer"):
                e, lab = run[d], run["label"]
                f = ", ".join("–" if x is None else f"{x:.2f}" for x in e["defect_frequency_Hz"])
                c = acc[f"{lab}.{d}.counts"][1]
                print(f"{lab:>22} {d}: defect frequency {f} Hz; rise {acc[f'{lab}.{d}.rise_percent'][1]:.2f} %; "
                      f"paper's bins: envelope {count_words(c['envelope'])}; raw FFT {count_words(c['raw'])}")
        print(f"wrote {r.out_dir}/report.md, tables.json and {sum(1 for f in r.files if f.suffix == '.png')} "
              f"figures in {r.wall_s:.1f} s")
    return 0
