"""``thermobearing calibrate SPEC``: a spin-law constant, or open model parameters, fitted to a rig (docs/howto/calibrate.rst)."""
from __future__ import annotations

import json
import math

from thermobearing.renames import add_alias


def register(sub):
    ap = sub.add_parser("calibrate", help="fit a spin law or open model parameters to measurements",
                        description="kind = \"spin-law\": the constant c_s of n_o = -c_s n_i growth / d_0 from defect "
                                    "frequencies or recordings at known temperatures, with an interval and leave-one-out "
                                    "predictions (SPEC = table5: the paper's Table 5 experiment). kind = \"parameters\": "
                                    "open model parameters by differential evolution over simulations on the sweep "
                                    "machinery, resumable (docs/howto/calibrate.rst).")
    ap.add_argument("spec", metavar="SPEC", help="calibration spec (TOML; see examples/calibrate_*.toml) or table5")
    ap.add_argument("--out", metavar="FOLDER", help="kind parameters: folder of the evaluations and report.json "
                                                     "(created; reused to resume)")
    ap.add_argument("--spin-law-out", dest="spin_law_out", metavar="TOML",
                    help="kind spin-law: write the law for `thermometry --spin-law`")
    add_alias(ap, "--law-out", "--spin-law-out", metavar="TOML")
    ap.add_argument("--confidence-level", dest="confidence_level", type=float,
                    help="two-sided confidence level of the fit's interval (default 0.9)")
    add_alias(ap, "--level", "--confidence-level", type=float)
    ap.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: the CPUs)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="run the simulations on this Dask scheduler")
    ap.add_argument("--plot", metavar="PNG", help="write the fit (and convergence) figure")
    ap.add_argument("--overwrite", action="store_true", help="replace existing --spin-law-out / --plot files")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    ap.set_defaults(func=run)


def run(args) -> int:
    from thermobearing.calibrate.spec import ParameterSpec, load, run_spin_law
    from thermobearing.errors import InputError
    from thermobearing.io.outputs import atomic_path, check_distinct, check_figure, check_writable

    level_given = args.confidence_level is not None
    if args.confidence_level is None:
        args.confidence_level = 0.9
    if not 0 < args.confidence_level < 1:
        raise InputError(f"--confidence-level {args.confidence_level!r} is not allowed: a confidence level between 0 "
                         "and 1")
    if args.plot is not None:
        check_figure(args.plot, args.overwrite)
    spec_file = None if str(args.spec).strip().lower() == "table5" else args.spec
    # --spin-law-out or --plot naming the spec itself would replace it with --overwrite
    check_distinct({"--spin-law-out": args.spin_law_out, "--plot": args.plot}, {"SPEC": spec_file})
    spec = load(args.spec)
    if isinstance(spec, ParameterSpec):
        if args.spin_law_out is not None:
            raise InputError(f"--spin-law-out {args.spin_law_out!r} is not allowed with kind = \"parameters\": it writes "
                             "a spin law (kind = \"spin-law\"); the fitted parameters go to --out/report.json")
        if level_given:  # it was ignored: a parameter fit states no interval
            raise InputError(f"--confidence-level {args.confidence_level!r} is not allowed with kind = \"parameters\": "
                             "the parameter fit gives no interval (a spin-law fit does)")
        return _parameters(args, spec)
    if args.out is not None:
        raise InputError(f"--out {args.out!r} is not allowed with kind = \"spin-law\": it is the evaluation folder "
                         "of kind = \"parameters\"; write the law with --spin-law-out")
    for flag, value in (("--workers", args.workers), ("--scheduler", args.scheduler)):
        if value is not None:  # they were ignored: a spin-law fit runs no simulations
            raise InputError(f"{flag} {value!r} is not allowed with kind = \"spin-law\": it runs the simulations of "
                             "kind = \"parameters\"; a spin-law fit runs none")
    if spec != "table5":
        check_distinct({"--spin-law-out": args.spin_law_out, "--plot": args.plot},
                       {f"record {i + 1}": r[0] for i, r in enumerate(spec.record_points)})
    if args.spin_law_out is not None:
        check_writable(args.spin_law_out, args.overwrite)
    fit = run_spin_law(spec, confidence_level=args.confidence_level)
    if args.spin_law_out is not None and not (math.isfinite(fit.spin_law.coefficient) and fit.spin_law.coefficient > 0):
        # thermometry --spin-law refuses such a file (coefficient > 0): do not write one it cannot use
        raise InputError(f"fitted c_s = {fit.spin_law.coefficient:.4g} is not allowed in a law file (--spin-law-out "
                         f"{args.spin_law_out!r}): a spin law needs c_s > 0, frequencies that rise with temperature as the "
                         "outer ring creeps backward; check the points' temperatures and series (the fit is printed "
                         "without --spin-law-out)")
    if args.spin_law_out is not None:
        with atomic_path(args.spin_law_out, args.overwrite) as tmp:
            tmp.write_text(fit.spin_law.to_toml())
    if args.plot is not None:
        from thermobearing.calibrate.plots import plot_law_fit
        from thermobearing.model.params import preset

        plot_law_fit(fit, preset() if spec == "table5" else spec.params, args.plot, args.overwrite)
    if args.json:
        print(json.dumps(fit.to_dict()))
        return 0
    L = fit.spin_law
    bound = f", +-{L.bound:.2g} systematic bound added to each side" if L.bound else ""
    print(f"spin law {L.name}: c_s = {L.coefficient:.4g} +- {L.std:.2g} [{fit.low:.4g}, {fit.high:.4g}] "
          f"({100 * fit.confidence_level:g} %, {L.dof} degrees of freedom{bound}; {fit.n_points} points, {fit.n_parameters} unknowns)")
    print(f"  {L.source}")
    for s, a in fit.offsets.items():
        print(f"  zero-creep frequency, {s}: {a:.3f} Hz (fitted)")
    unit = "Hz" if fit.quantity == "frequency_Hz" else "rpm"
    for x in fit.loo:
        print(f"  leave-one-out {x.label} {x.temperature_K:g} K: measured {x.measured:.3f}, predicted {x.predicted:.3f} "
              f"[{x.low:.3f}, {x.high:.3f}] {unit}" + ("" if x.inside else "  <- outside"))
    if fit.loo:
        print(f"  {sum(x.inside for x in fit.loo)} of {len(fit.loo)} held-out points inside their prediction interval")
    if args.spin_law_out:
        print(f"law: {args.spin_law_out}")
    if args.plot is not None:
        print(f"plot: {args.plot}")
    return 0


def _parameters(args, spec) -> int:
    from pathlib import Path

    from thermobearing.calibrate.parameters import calibrate_parameters
    from thermobearing.errors import InputError
    from thermobearing.io.outputs import atomic_path

    if args.out is None:
        raise InputError("kind = \"parameters\" needs --out FOLDER (its evaluations are kept there to resume)")
    if args.workers is not None and args.workers < 0:
        raise InputError(f"--workers {args.workers} is not allowed: must be >= 0")
    client = None
    if args.scheduler is not None:
        from thermobearing.cli.sweep import connect_scheduler

        client = connect_scheduler(args.scheduler)
    try:
        res = calibrate_parameters(spec.base, spec.parameters, spec.target, args.out, generations=spec.generations,
                                   popsize=spec.popsize, seed=spec.seed, pattern_rounds=spec.pattern_rounds,
                                   workers=args.workers, client=client,
                                   progress=False if args.quiet else None)
    finally:
        if client is not None:
            client.close()
    report = Path(args.out) / "report.json"
    with atomic_path(report, overwrite=True) as tmp:
        tmp.write_text(json.dumps(res.to_dict(), indent=1))
    if args.plot is not None:
        from thermobearing.calibrate.plots import plot_parameter_fit

        plot_parameter_fit(res, args.plot, args.overwrite)
    if args.json:
        print(json.dumps(res.to_dict()))
        return 0
    print(f"calibration to {res.target}: {len(res.evaluations)} candidates, {res.n_simulations} simulations: "
          f"{res.n_run} run now, {res.n_read_back} read back from {args.out} ({res.wall_s:.0f} s wall)")
    print("  " + res.note)
    for k, v in res.best.items():
        s = res.sensitivity.get(k, {})
        el = s.get("rms_elasticity")
        print(f"  {k} = {v:.4g} (fitted); rms elasticity of the amplitudes {el:.3g} per {s.get('step_in')}"
              if el is not None and math.isfinite(el) else f"  {k} = {v:.4g} (fitted)")
    worst = sorted(((abs(math.log(r)), k, r) for k, r in res.best_ratios.items() if r), reverse=True)[:5]
    print("  largest mismatches: " + "; ".join(f"{k} x{r:.3g}" for _, k, r in worst))
    print(f"report: {report}")
    if args.plot is not None:
        print(f"plot: {args.plot}")
    return 0
