"""Where sweep tasks run: a local process pool (restarted when a worker dies) or a Dask client.

Both give :mod:`thermobearing.sweep.run` the same small interface (``slots``, ``submit``, ``wait``,
``result``, ``restart``, ``close``), so a sweep's bookkeeping is written once for both.
"""
from __future__ import annotations

import math
import os
import sys


# ------------------------------------------------------------------------------------ executors
class LocalExecutor:
    """ProcessPoolExecutor (or in-process for 0 workers), restarted if a worker process dies."""

    def __init__(self, workers: int):
        self.workers = workers
        self.pool = None
        if workers > 0:
            self._start()

    def _start(self):
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        methods = mp.get_all_start_methods()
        ctx = mp.get_context("forkserver" if "forkserver" in methods else "spawn")
        from thermobearing.sweep.lifeline import COORDINATOR_ENV, worker_init

        os.environ[COORDINATOR_ENV] = str(os.getpid())  # inherited by the forkserver (_forkserver_lifeline)

        if ctx.get_start_method() == "forkserver":
            # _forkserver_lifeline: the forkserver dies with this process, whatever kills it (lifeline)
            ctx.set_forkserver_preload(["thermobearing.sweep._forkserver_lifeline", "thermobearing.model.simulate",
                                        "thermobearing.model.batch", "thermobearing.analysis.spectra"])
        self.pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx, initializer=worker_init,
                                        initargs=(os.getpid(),))

    @property
    def slots(self):
        return max(1, self.workers)

    def submit(self, fn, *args):
        if self.pool is None:
            from concurrent.futures import Future
            fut = Future()
            fut.set_result(fn(*args))
            return fut
        return self.pool.submit(fn, *args)

    def wait(self, futures):
        from concurrent.futures import FIRST_COMPLETED, wait
        return wait(futures, return_when=FIRST_COMPLETED)[0]

    def result(self, fut):
        """(record, crashed): crashed is True when the pool broke under this task."""
        from concurrent.futures.process import BrokenProcessPool
        try:
            return fut.result(), False
        except BrokenProcessPool:
            return None, True

    def restart(self):
        self.close()
        if self.workers > 0:
            self._start()

    def close(self):
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None


class DaskExecutor:
    """A ``dask.distributed.Client``; the store path must be visible to its workers."""

    def __init__(self, client):
        self.client = client
        self.slots = max(1, sum(client.nthreads().values()))

    def submit(self, fn, *args):
        return self.client.submit(fn, *args, pure=False)

    def wait(self, futures):
        from distributed import wait
        return wait(list(futures), return_when="FIRST_COMPLETED").done

    def result(self, fut):
        try:
            return fut.result(), False
        except Exception as exc:  # KilledWorker and the like: the task could not run
            msg = " ".join(str(exc).split())
            return {"status": "failed", "error": f"{type(exc).__name__}: {msg}", "wall_s": math.nan,
                    "features": {}}, False

    def restart(self):  # pragma: no cover - Dask reschedules by itself
        pass

    def close(self):
        pass


def progress_bar(total: int, enabled: bool | None, label: str = "sweep"):
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled or total == 0:
        return None
    import shutil

    from tqdm import tqdm
    size = shutil.get_terminal_size((0, 0))  # a pty without a size (0 x 0) would hide the bar
    return tqdm(total=total, unit="pt", desc=label, file=sys.stderr, ncols=None if size.columns >= 40 else 100,
                nrows=None if size.lines > 0 else 24,
                bar_format="{l_bar}{bar}| {n}/{total} [{elapsed}<{remaining}, {rate_fmt}{postfix}]")
