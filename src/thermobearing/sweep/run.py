"""Parameter sweeps: many runs of :func:`~thermobearing.model.simulate.simulate` into one resumable store.

A sweep is a base configuration and a list of points, each a dict of parameter overrides (flat
or dotted keys of :func:`~thermobearing.model.params.with_overrides`). :func:`load_spec` reads them
from a TOML spec, as a full grid or as seeded Latin-hypercube samples::

    [base]
    preset = "paper2021"
    duration_s = 0.3
    [grid]                          # full product of the axes, in the order written
    temperature_K = [100, 300, 600]
    defect = ["inner", "outer"]

    [random]                        # or: seeded Latin hypercube (scipy.stats.qmc)
    samples = 64
    seed = 1
    temperature_K = [100, 600]      # numeric axis: a [low, high] range
    load_N = {range = [50, 500], scale = "log"}
    defect = ["inner", "outer"]     # categorical axis: a list of choices (not two numbers)
    noise_seed = {values = [1, 2]}  # categorical numeric axis

:func:`run_sweep` runs the points on a local process pool (default), in this process
(``workers=0``) or on a Dask cluster (``client=``), with the same tasks in every case: a batch of
points that share a shape, run by the batched integrator (:func:`run_batch`), or a single point
(:func:`run_point`); the results are bit-identical either way. Each worker writes its point's dataset atomically into the store
(:mod:`thermobearing.sweep.store`); the calling process records each finished point in the
index. Running the same sweep again on the same store completes only the missing points; a
store is bound to its points, so a spec change that alters them is refused with an error (use a
new store). Failed points (invalid parameters, divergence) are recorded with their error and are
not retried unless ``retry_failed``.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd
import xarray as xr

from thermobearing._version import __version__, source_hash
from thermobearing.model.config import to_toml
from thermobearing.errors import InputError, did_you_mean
from thermobearing.model.params import FIELD_INDEX, RunParams, with_overrides
from thermobearing.sweep.executors import DaskExecutor, LocalExecutor, progress_bar
from thermobearing.sweep.spec import SweepSpec, grid_points, lhs_points, load_spec, loads_spec
from thermobearing.sweep.store import FORMAT, Store, open_point, open_sweep, point_id, read_features

__all__ = ["SweepSpec", "SweepResult", "load_spec", "loads_spec", "grid_points", "lhs_points", "run_spec",
           "run_sweep", "run_point", "run_batch", "open_sweep", "open_point", "read_features", "point_id"]


# ------------------------------------------------------------------------------------------ task
def run_point(pid: str, params: RunParams, path: str | None) -> dict:
    """Simulate one point, compute its features and write its dataset; never raises.

    This is the task every executor runs (process pool, in-process, Dask).

    Parameters
    ----------
    pid : str
        The point's id (:func:`point_id`).
    params : RunParams
        Its validated parameters.
    path : str or None
        Where to write its NetCDF file (atomically, replacing a stale one); None: do not write.

    Returns
    -------
    dict
        ``id``, ``status`` (``"ok"`` or ``"failed"``), ``error`` (``"ExceptionType: message"``
        or None), ``wall_s`` and ``features`` (:func:`thermobearing.analysis.spectra.features`; if they
        cannot be computed, e.g. a run too short for the defect band, the run is still kept and
        ``features`` holds only ``features_error``).
    """
    from thermobearing.model.simulate import simulate

    t0 = time.perf_counter()
    try:
        ds = simulate(params, progress=False)
    except Exception as exc:  # a point's failure is data, not a crash of the sweep
        ds = exc
    return _finish(pid, ds, path, t0)


def _finish(pid: str, ds, path: str | None, t0: float) -> dict:
    """The record of a point from its dataset (or the exception its simulation raised)."""
    from thermobearing.analysis.spectra import features
    from thermobearing.io.outputs import write_netcdf

    try:
        if isinstance(ds, Exception):
            raise ds
        try:
            feats = features(ds)
        except ValueError as exc:  # e.g. a record too short for the defect band: keep the run
            feats = {"features_error": f"{type(exc).__name__}: {' '.join(str(exc).split())}"}
        if path is not None:
            write_netcdf(ds, path, overwrite=True)
        status, error = "ok", None
    except Exception as exc:  # a point's failure is data, not a crash of the sweep
        msg = " ".join(str(exc).split()) or repr(exc)
        status, error, feats = "failed", f"{type(exc).__name__}: {msg}", {}
    return {"id": pid, "status": status, "error": error, "wall_s": time.perf_counter() - t0,
            "features": feats}


def run_batch(items: list[tuple[str, RunParams, str | None]], threads: int | None = None) -> list[dict]:
    """Run points that share a shape with the batched integrator (:mod:`thermobearing.model.batch`).

    ``items`` are ``(pid, params, path)`` as for :func:`run_point`; each point's record is what
    :func:`run_point` would return (the results are bit-identical), with ``wall_s`` the point's
    share of the batch's wall time. ``threads`` caps the numba threads (default: all cores).
    Never raises for a point's failure.
    """
    import numba

    from thermobearing.model.batch import simulate_many

    t0 = time.perf_counter()
    out: list = [None] * len(items)

    def done(i, ds):
        pid, _, path = items[i]
        out[i] = _finish(pid, ds, path, time.perf_counter())

    old = numba.get_num_threads()
    numba.set_num_threads(max(1, min(threads or old, numba.config.NUMBA_NUM_THREADS)))
    try:
        simulate_many([rp for _, rp, _ in items], on_result=done)
    finally:
        numba.set_num_threads(old)
    share = (time.perf_counter() - t0) / max(1, len(items))
    for rec in out:
        rec["wall_s"] = share
    return out


# ---------------------------------------------------------------------------------------- result
@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    store : Path
        The store folder.
    features : pandas.DataFrame
        One row per point (in the order given): ``point``, ``point_id``, the override keys,
        ``status``, ``error``, ``wall_s`` and every feature.
    done, failed, skipped : int
        Points run successfully by this call, failed in this call (invalid or diverged), and
        found already finished in the store.
    wall_s : float
        Wall time of this call.
    """

    store: Path
    features: pd.DataFrame
    done: int = 0
    failed: int = 0
    skipped: int = 0
    wall_s: float = 0.0
    errors: dict[str, str] = field(default_factory=dict)

    @property
    def points_per_s(self) -> float:
        """Points finished (done or failed) by this call per second of wall time."""
        n = self.done + self.failed
        return n / self.wall_s if self.wall_s > 0 else math.nan

    def summary(self) -> str:
        """One line: done, failed, skipped, wall time, points per second."""
        return (f"{len(self.features)} points: {self.done} done, {self.failed} failed, {self.skipped} skipped "
                f"(already in the store); wall {self.wall_s:.1f} s, {self.points_per_s:.2f} points/s")

    def dataset(self, point) -> xr.Dataset:
        """The dataset of one point (position, id or overrides dict); see :func:`open_point`."""
        return open_point(self.store, point)

    def open(self, lazy: bool = False):
        """The whole store as one labelled dataset; see :func:`open_sweep`."""
        return open_sweep(self.store, lazy=lazy)


# ------------------------------------------------------------------------------------------- run
def run_sweep(points: list[dict[str, Any]], base: RunParams, store, workers: int | None = None,
              client=None, progress: bool | None = None, keep_datasets: bool = True,
              retry_failed: bool = False, kind: str = "points", axes: dict | None = None,
              label: str = "sweep", batch: bool | None = None, task=None,
              rerun_other_source: bool = False) -> SweepResult:
    """Run every point of a sweep into ``store``, skipping the points already finished there.

    Parameters
    ----------
    points : list of dict
        Overrides of each point, e.g. ``{"defect": "inner", "temperature_K": 300,
        "spin_mode": "prescribed", "keep_record": True}`` (keys of
        :func:`~thermobearing.model.params.with_overrides`). An unknown key raises
        :class:`InputError`; an invalid value makes that point fail (recorded, not raised).
    base : RunParams
        The configuration the overrides apply to.
    store : str or Path
        The store folder (created if needed). A store is bound to its points: calling again
        with the same points resumes; different points raise :class:`InputError`.
    workers : int, optional
        Local worker processes (default ``os.cpu_count()``); 0 runs in this process.
    client : distributed.Client, optional
        Run on this Dask cluster instead (``workers`` is then ignored). Its workers write the
        point files, so ``store`` must be on a file system they share.
    progress : bool, optional
        A tqdm progress bar with ETA on stderr; default: when stderr is a terminal.
    label : str
        What the progress bar says it is doing (``reproduce`` names its phases).
    keep_datasets : bool
        Write each point's dataset to ``store/points/<id>.nc``; False keeps only the features.
    retry_failed : bool
        Run again the points recorded as failed by an earlier call.
    rerun_other_source : bool
        Run again the finished points recorded by other package sources (each record carries
        the :func:`thermobearing._version.source_hash` of the code that ran it; records from
        before that have none), so that every result comes from this code. Default False: a
        store resumes across code changes, its records saying which code made each point.
    kind, axes : str, dict, optional
        How :func:`open_sweep` lays the points out: ``"grid"`` with ``axes`` (key -> values)
        gives one dimension per axis; ``"random"`` or ``"points"`` a ``point`` dimension.
    batch : bool, optional
        Send points that share a shape (:func:`thermobearing.model.batch.shape_key`) to the
        workers in batches run by the batched integrator (:func:`run_batch`) instead of one by
        one (:func:`run_point`); results are bit-identical. Default: batches wherever two or
        more points share a shape; False: every point alone.
    task : callable, optional
        What each worker runs, ``task(pid, params, path) -> record`` as :func:`run_point` (the
        default); :mod:`thermobearing.sweep.dataset` passes its labelled-record writer. A custom
        task runs every point alone (no batches).

    Returns
    -------
    SweepResult
    """
    t0 = time.perf_counter()
    if not isinstance(base, RunParams):
        raise InputError("base must be a RunParams, e.g. thermobearing.model.params.preset('paper2021')")
    if isinstance(points, (dict, str, bytes)) or not hasattr(points, "__iter__"):
        raise InputError(f"points = {str(points)[:60]!r} is not allowed: a list of dicts of overrides, e.g. "
                         "[{'temperature_K': 300}, {'temperature_K': 600}]")
    points = list(points)
    for i, p in enumerate(points):
        if not isinstance(p, dict):
            raise InputError(f"point {i} = {str(p)[:60]!r} is not allowed: a dict of overrides, e.g. "
                             "{'temperature_K': 300}")
    points = [dict(p) for p in points]
    for i, p in enumerate(points):
        for k in p:
            if k not in FIELD_INDEX:
                raise InputError(f"point {i}: unknown parameter {k!r}{did_you_mean(k, FIELD_INDEX)}: see "
                                 "`thermobearing config` for the keys")
    # Validate every point up front: invalid ones fail here and are never sent to a worker.
    resolved: list[tuple[str, RunParams | None, str | None]] = []
    vbar = progress_bar(len(points), progress) if len(points) >= 5000 else None
    if vbar is not None:
        vbar.set_description("validating")
    for p in points:
        if vbar is not None:
            vbar.update(1)
        try:
            rp = with_overrides(base, p)
            resolved.append((point_id(rp), rp, None))
        except InputError as exc:
            resolved.append((point_id(None, base, p), None, f"{type(exc).__name__}: {exc}"))
    if vbar is not None:
        vbar.close()
    manifest = {"format": FORMAT, "kind": kind, "axes": axes or {}, "thermobearing_version": __version__,
                "base_toml": to_toml(base, comments=False),
                "points": [{"id": pid, "overrides": p} for (pid, _, _), p in zip(resolved, points)]}
    st = Store(store)
    st.lock()
    try:
        st.create_or_check(manifest)
        st.clean_partial()
        records = st.read_index()
        st.drop_unlisted(records)  # written after a coordinator died, never indexed
        st.rewrite_index(records)  # drop a torn last line before appending
        if not retry_failed:
            finished = {pid for pid, r in records.items() if r["status"] in ("ok", "failed")}
        else:
            finished = {pid for pid, r in records.items() if r["status"] == "ok"}
        src = source_hash()
        if rerun_other_source:  # results of other code must not pass for this code's
            finished = {pid for pid in finished if records[pid].get("source_hash") == src}
        if keep_datasets:  # an ok point whose file went missing is run again
            finished = {pid for pid in finished
                        if records[pid]["status"] != "ok" or st.point_path(pid).is_file()}
        todo, seen = [], set()
        for pid, rp, err in resolved:
            if pid in finished or pid in seen:
                continue
            seen.add(pid)
            todo.append((pid, rp, err))
        unique = len({pid for pid, _, _ in resolved})
        skipped = unique - len(todo)
        res = _execute(st, manifest, records, todo, workers, client, progress, keep_datasets, label, batch, task,
                       src)
    finally:
        st.unlock()
    table = st.features_table(manifest, records)
    return SweepResult(store=st.root, features=table, done=res["done"], failed=res["failed"],
                       skipped=skipped, wall_s=time.perf_counter() - t0, errors=res["errors"])


def _execute(st: Store, manifest, records, todo, workers, client, progress, keep_datasets,
             label: str = "sweep", batch=None, task=None, src: str | None = None) -> dict:
    counts = {"done": 0, "failed": 0, "errors": {}}
    bar = progress_bar(len(todo), progress, label)
    last_csv, csv_every = [time.monotonic()], [2.0]

    def record(pid, rec):
        rec = {"id": pid, **{k: v for k, v in rec.items() if k != "id"}}
        rec["finished"] = time.strftime("%Y-%m-%dT%H:%M:%S")
        rec["source_hash"] = src  # which code made this result
        st.append_index(rec)  # last, after the point's file is in place
        records[pid] = rec
        if rec["status"] == "ok":
            counts["done"] += 1
        else:
            counts["failed"] += 1
            counts["errors"][pid] = rec["error"]
        if bar is not None:
            bar.update(1)
            bar.set_postfix_str(f"{counts['failed']} failed" if counts["failed"] else "", refresh=False)
        if time.monotonic() - last_csv[0] > csv_every[0]:
            t_csv = time.monotonic()
            st.write_features(manifest, records)
            last_csv[0] = time.monotonic()
            # Every 2 s, or less often when the table is large: at most ~5 % of the wall time.
            csv_every[0] = max(2.0, 20.0 * (last_csv[0] - t_csv))

    queue = []
    for pid, rp, err in todo:
        if rp is None:
            record(pid, {"status": "failed", "error": err, "wall_s": 0.0, "features": {}})
        else:
            queue.append((pid, rp))
    ex = None
    try:
        n = (os.cpu_count() or 1) if workers is None else int(workers)
        if n < 0:
            raise InputError(f"workers = {n} is not allowed: 0 (in this process) or more")
        if queue:
            if client is not None:
                ex = DaskExecutor(client)
            else:
                ex = LocalExecutor(min(n, len(queue)))
            _drive(ex, st, _tasks(queue, ex.slots, False if task is not None else batch), keep_datasets, record,
                   point_fn=run_point if task is None else task)
    finally:
        if ex is not None:
            ex.close()
        if bar is not None:
            bar.close()
        if counts["done"] + counts["failed"]:
            st.rewrite_index(records)  # compact: one line per point (a retried point appended twice)
        st.write_features(manifest, records)
    return counts


#: Most points of one shape in one batched task (bounded memory in a worker: see model.batch).
SWEEP_BATCH_SIZE = 16


def _tasks(queue, slots: int, batch: bool | None) -> list[list]:
    """The queue cut into tasks: points that share a shape go together, in batches small enough
    that every worker gets at least two tasks; the other points (and all with ``batch=False``)
    are tasks of one."""
    from thermobearing.model.batch import shape_key

    if batch is False:
        return [[item] for item in queue]
    groups: dict[tuple, list] = {}
    for pid, rp in queue:
        groups.setdefault(shape_key(rp), []).append((pid, rp))
    tasks = []
    for items in groups.values():
        size = max(1, min(SWEEP_BATCH_SIZE, math.ceil(len(items) / (2 * slots))))
        tasks.extend(items[i:i + size] for i in range(0, len(items), size))
    return tasks


def _submit(ex, st: Store, task, keep_datasets, point_fn=run_point):
    items = [(pid, rp, str(st.point_path(pid)) if keep_datasets else None) for pid, rp in task]
    if len(items) == 1:
        return ex.submit(point_fn, *items[0])
    return ex.submit(run_batch, items, 1)  # one thread: the workers already use the cores


def _drive(ex, st: Store, tasks, keep_datasets, record, point_fn=run_point) -> None:
    """Keep at most two tasks per worker in flight (bounded memory for any number of points).

    A task is one point (:func:`run_point`) or a batch of points that share a shape
    (:func:`run_batch`). If a local worker process dies (the pool breaks), the pool is restarted
    and the points that were in flight are run again, each on its own; a point in flight during
    two deaths is recorded as failed.
    """
    window = 2 * ex.slots
    pending = list(reversed(tasks))
    in_flight: dict[Any, list] = {}
    crashes: dict[str, int] = {}

    def lost(task):
        for pid, rp in task:
            crashes[pid] = crashes.get(pid, 0) + 1
            if crashes[pid] >= 2:
                record(pid, {"status": "failed", "wall_s": math.nan, "features": {},
                             "error": "WorkerDied: a worker process died twice while running this point"})
            else:
                pending.append([(pid, rp)])

    def finished(task, rec):
        recs = rec if isinstance(rec, list) else [rec] * len(task)
        for (pid, _), r in zip(task, recs):
            record(pid, r)

    while pending or in_flight:
        while pending and len(in_flight) < window:
            task = pending.pop()
            in_flight[_submit(ex, st, task, keep_datasets, point_fn)] = task
        broken = False
        for fut in ex.wait(in_flight):
            task = in_flight.pop(fut)
            rec, crashed = ex.result(fut)
            if crashed:
                broken = True
                lost(task)
            else:
                finished(task, rec)
        if broken:  # every task still in flight is lost with the pool
            ex.close()
            for fut, task in in_flight.items():
                rec, crashed = ex.result(fut)
                lost(task) if crashed else finished(task, rec)
            in_flight.clear()
            ex.restart()


def run_spec(spec: SweepSpec, store, **kw) -> SweepResult:
    """Run a parsed :class:`SweepSpec` into ``store``; keywords as :func:`run_sweep`."""
    return run_sweep(spec.points, spec.base, store, kind=spec.kind, axes=spec.axes, **kw)
