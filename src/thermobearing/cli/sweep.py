"""``thermobearing sweep``: run a parameter sweep (grid or Latin hypercube) into a resumable store.

Runs on a local process pool by default, on a local Dask cluster with ``--dask-local N``, or on
a running Dask scheduler with ``--scheduler tcp://HOST:PORT`` (its workers must see the store's
folder). Running the same command again completes only the missing points; exit code 0 when
every point succeeded, 1 when some failed (they are recorded in ``STORE/features.csv``), 2 for
an input error.
"""
from __future__ import annotations

import os
import sys


EXAMPLES = """examples:
  thermobearing sweep examples/sweep_small.toml --out small.sweep          # again: resumes, runs only what is missing
  thermobearing sweep spec.toml --out big.sweep --dask-local 4              # needs pip install 'thermobearing[dask]'
"""


def register(sub):
    """Add the ``sweep`` sub-command to ``sub`` (an argparse sub-parsers object)."""
    ap = sub.add_parser(
        "sweep", help="run a parameter sweep into a resumable store",
        description="Run every point of a sweep spec (TOML: [base] plus [grid] or [random]) and write one "
                    "NetCDF file per point, an index and STORE/features.csv. Re-running the same command "
                    "completes only the missing points; a store is bound to its points, so a spec whose "
                    "points differ (a changed axis or base value) is refused: use a new --out folder.")
    ap.add_argument("spec", metavar="SPEC.toml", help="sweep spec (see examples/sweep_small.toml)")
    ap.add_argument("--out", required=True, metavar="STORE", help="store folder (created; reused to resume)")
    add_executor_arguments(ap)
    ap.add_argument("--retry-failed", action="store_true", help="run again the points recorded as failed")
    ap.add_argument("--no-datasets", action="store_true",
                    help="keep only the features table, not each point's NetCDF file")
    ap.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    ap.set_defaults(func=run)


def _check_count(name, value, minimum):
    """One-line :class:`InputError` for a count option below ``minimum``."""
    from thermobearing.errors import InputError

    if value is not None and value < minimum:
        raise InputError(f"{name} {value} is not allowed: must be >= {minimum}")


def run(args) -> int:
    """Run the sweep of ``args.spec`` into ``args.out``.

    Returns
    -------
    int
        0 when every point succeeded, 1 when some are recorded as failed.
    """
    from thermobearing.sweep.run import load_spec, run_spec

    from thermobearing.io.outputs import check_distinct, check_folder

    _check_count("--workers", args.workers, 0)
    _check_count("--dask-local", args.dask_local, 1)
    check_folder(args.out, "--out")
    check_distinct({"--out": args.out}, {"SPEC.toml": args.spec})
    spec = load_spec(args.spec)
    progress = False if args.quiet else None
    kw = dict(progress=progress, keep_datasets=not args.no_datasets, retry_failed=args.retry_failed)
    result, where = run_on_executor(args, run_spec, spec, args.out, **kw)
    if not args.quiet:
        print(f"sweep {args.out} on {where}: {result.summary()}")
        for pid, err in list(result.errors.items())[:5]:
            print(f"  failed {pid}: {err}")
        if len(result.errors) > 5:
            print(f"  ... and {len(result.errors) - 5} more (see {args.out}/features.csv)")
        print(f"features: {args.out}/features.csv; open with thermobearing.sweep.run.open_sweep({args.out!r})")
    failed = (result.features["status"] == "failed").any()
    if failed and not args.quiet and not result.errors:
        print("some points failed in an earlier run (see features.csv; --retry-failed runs them again)",
              file=sys.stderr)
    return 1 if failed else 0


def add_executor_arguments(ap, folder: str = "STORE") -> None:
    """``--workers``, ``--dask-local``, ``--scheduler``: where :func:`run_on_executor` runs the points."""
    ap.add_argument("--workers", type=int, metavar="N",
                    help="local worker processes (default: the number of CPUs; 0: in this process)")
    dask = ap.add_mutually_exclusive_group()
    dask.add_argument("--dask-local", type=int, metavar="N", dest="dask_local",
                      help="run on a dask.distributed.LocalCluster of N single-threaded workers (the [dask] extra)")
    dask.add_argument("--scheduler", metavar="ADDRESS",
                      help=f"run on the Dask scheduler at ADDRESS, e.g. tcp://HOST:8786 (the [dask] extra; its "
                           f"workers must see {folder})")


def connect_scheduler(address):
    """A ``distributed.Client`` of the scheduler at ``address``, or a one-line :class:`InputError`.

    A Client that fails to connect has already made itself dask's default scheduler (the dask
    configuration and distributed's default client); both are undone here, or every later dask
    computation in this process (xarray writing a NetCDF file, the next command of a notebook or
    a test session) would try to reach the scheduler that is not there.
    """
    import contextlib
    import copy

    import dask

    from thermobearing.errors import InputError, require

    if not str(address).strip():
        raise InputError(f"--scheduler {address!r} is not allowed: give the scheduler's address, e.g. tcp://HOST:8786")
    distributed = require("distributed", "dask", "--scheduler (a Dask cluster)")
    saved = copy.deepcopy(dask.config.config)
    registry = getattr(distributed.client, "_global_clients", {})
    before = set(registry)
    try:
        return distributed.Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        dask.config.config.clear()
        dask.config.config.update(saved)
        for key in set(registry) - before:
            half = registry.pop(key, None)
            with contextlib.suppress(Exception):  # closed now, so that its finaliser has nothing to report
                half.close(timeout=1)
        msg = " ".join(str(exc).split())
        raise InputError(f"cannot connect to the Dask scheduler at {address!r}: {msg}") from None


def run_on_executor(args, fn, *fn_args, **kw):
    """``fn(*fn_args, **kw)`` on a local process pool (``--workers``) or a Dask cluster
    (``--dask-local N`` or ``--scheduler ADDRESS``), closed afterwards: (result, where in words)."""
    if not args.dask_local and args.scheduler is None:
        result = fn(*fn_args, workers=args.workers, **kw)
        n = args.workers if args.workers is not None else os.cpu_count()
        return result, "this process" if n == 0 else f"{n} local worker process(es)"
    import logging

    from thermobearing.errors import require

    distributed = require("distributed", "dask", "--dask-local / --scheduler (a Dask cluster)")
    cluster = None
    if args.dask_local:
        cluster = distributed.LocalCluster(n_workers=args.dask_local, threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR)
        client = distributed.Client(cluster)
    else:
        client = connect_scheduler(args.scheduler)
    try:
        result = fn(*fn_args, client=client, **kw)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return result, f"Dask ({args.scheduler or f'local cluster, {args.dask_local} workers'})"
