"""``thermobearing dataset``: build a labelled dataset of simulated records (resumable).

The spec is a sweep spec (``[base]`` plus ``[grid]`` or ``[random]``, see examples/dataset_cwru_like.toml);
every point becomes one NetCDF record (pedestal acceleration, tachometer, shaft speed, labels) and
one row of ``DIR/labels.csv`` (and ``labels.parquet`` with pyarrow). Running the same command again
completes only the missing records. Exit code 0 when every record was written, 1 when some failed
(listed in labels.csv), 2 for an input error.
"""
from __future__ import annotations

import sys

from thermobearing.cli.sweep import add_executor_arguments


def register(sub):
    """Add the ``dataset`` sub-command to ``sub`` (an argparse sub-parsers object)."""
    ap = sub.add_parser(
        "dataset", help="build a labelled dataset of simulated records (resumable)",
        description="Simulate every point of a spec (TOML: [base] plus [grid] or [random], as for `sweep`) and "
                    "write one NetCDF record per point (pedestal acceleration, tachometer, shaft speed; labels "
                    "fault type, size, position, temperature, speed, load, SNR in its attributes) plus "
                    "DIR/labels.csv (and labels.parquet when pyarrow is installed). The same command resumes a "
                    "killed build.")
    ap.add_argument("spec", metavar="SPEC.toml", help="dataset spec (see examples/dataset_cwru_like.toml)")
    ap.add_argument("--out", required=True, metavar="DIR", help="dataset folder (created; reused to resume)")
    add_executor_arguments(ap, "DIR")
    ap.add_argument("--retry-failed", action="store_true", help="run again the records recorded as failed")
    ap.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    ap.set_defaults(func=run)


def run(args) -> int:
    """Build the dataset of ``args.spec`` in ``args.out``; 0 when every record is written, else 1."""
    from thermobearing.cli.sweep import _check_count, run_on_executor
    from thermobearing.sweep.dataset import build_dataset
    from thermobearing.sweep.run import load_spec

    from thermobearing.io.outputs import check_distinct, check_folder

    _check_count("--workers", args.workers, 0)
    _check_count("--dask-local", args.dask_local, 1)
    check_folder(args.out, "--out")  # as sweep: --out "" was the current folder
    check_distinct({"--out": args.out}, {"SPEC.toml": args.spec})
    spec = load_spec(args.spec)
    kw = dict(progress=False if args.quiet else None, retry_failed=args.retry_failed)
    result, where = run_on_executor(args, build_dataset, spec, args.out, **kw)
    failed = (result.features["status"] == "failed").any()
    if not args.quiet:
        print(f"dataset {args.out} on {where}: {result.summary().replace('points', 'records')}")
        for pid, err in list(result.errors.items())[:5]:
            print(f"  failed {pid}: {err}")
        print(f"labels: {args.out}/labels.csv; records: {args.out}/points/<id>.nc")
    if failed and not args.quiet and not result.errors:  # exit 1 after "0 failed": say why
        print("some records failed in an earlier run (see labels.csv; --retry-failed runs them again)",
              file=sys.stderr)
    return 1 if failed else 0
