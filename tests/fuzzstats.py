"""Counts of fuzz cases per target: tried, accepted, rejected cleanly, failures.

Every fuzz test calls :func:`record` once per generated case (``outcome`` one of ``accepted``,
``rejected``, ``failure``). ``tests/conftest.py`` prints :func:`table` at the end of the pytest
session; ``benchmarks/bench_fuzz.py`` runs the fuzzers with more examples and prints the same
table. A case that fails is recorded before its assertion fires, so failures are counted too.
"""
from __future__ import annotations

from collections import Counter, defaultdict

OUTCOMES = ("accepted", "rejected", "failure", "hang")
STATS: dict[str, Counter] = defaultdict(Counter)
#: Longest case seen per target, s.
SLOWEST: dict[str, float] = defaultdict(float)


def record(target: str, outcome: str, seconds: float | None = None) -> None:
    """Count one case of ``target``; ``outcome``: accepted, rejected (clean one-line error), failure
    or hang (over the case time limit)."""
    if outcome not in OUTCOMES:
        raise ValueError(f"outcome {outcome!r}: one of {OUTCOMES}")
    STATS[target]["tried"] += 1
    STATS[target][outcome] += 1
    if seconds is not None:
        SLOWEST[target] = max(SLOWEST[target], seconds)
    _save()


def _save() -> None:
    """Write the counts to ``THERMOBEARING_FUZZ_STATS`` (JSON) after every case, so that a run killed
    on a hang still reports what it did (``benchmarks/bench_fuzz.py``)."""
    path = os.environ.get("THERMOBEARING_FUZZ_STATS")
    if path:
        import json
        tmp = path + ".tmp"
        with open(tmp, "w") as fh:
            json.dump({"stats": {t: dict(c) for t, c in STATS.items()}, "slowest_s": dict(SLOWEST)}, fh)
        os.replace(tmp, path)


def reset() -> None:
    STATS.clear()


def rows(stats=None, slowest=None) -> list[tuple]:
    stats = STATS if stats is None else stats
    slowest = SLOWEST if slowest is None else slowest
    return [(t, c.get("tried", 0), c.get("accepted", 0), c.get("rejected", 0), c.get("failure", 0), c.get("hang", 0),
             slowest.get(t, 0.0)) for t, c in sorted(stats.items())]


def table(stats=None, slowest=None) -> str:
    """A plain-text table, one row per target plus a total."""
    r = rows(stats, slowest)
    if not r:
        return "no fuzz cases recorded"
    w = max(len("target"), *(len(x[0]) for x in r))
    head = (f"{'target':<{w}}  {'tried':>7}  {'accepted':>8}  {'rejected':>8}  {'failures':>8}  {'hangs':>5}  "
            f"{'slowest':>8}")
    lines = [head, "-" * len(head)]
    for t, n, a, rj, f, h, sl in r:
        lines.append(f"{t:<{w}}  {n:>7}  {a:>8}  {rj:>8}  {f:>8}  {h:>5}  {sl:>7.2f}s")
    tot = [sum(x[i] for x in r) for i in range(1, 6)]
    lines += ["-" * len(head), f"{'total':<{w}}  {tot[0]:>7}  {tot[1]:>8}  {tot[2]:>8}  {tot[3]:>8}  {tot[4]:>5}  "
                               f"{max(x[6] for x in r):>7.2f}s"]
    return "\n".join(lines)


# --- helpers for the fuzz tests --------------------------------------------------------------
import os  # noqa: E402
from contextlib import contextmanager  # noqa: E402

#: ``THERMOBEARING_FUZZ_SCALE=10`` multiplies every fuzz test's ``max_examples`` (bench_fuzz.py).
SCALE = float(os.environ.get("THERMOBEARING_FUZZ_SCALE", "1"))


def examples(n: int) -> int:
    """``n`` hypothesis examples, times the scale of the environment."""
    return max(1, int(round(n * SCALE)))


class Case:
    outcome = "accepted"

    def reject(self):
        self.outcome = "rejected"


#: ``THERMOBEARING_FUZZ_CASE_LIMIT_S``: a case running longer is a hang (0: no limit, the default
#: for the test suite). In Python code the case is interrupted (SIGALRM) and counted; stuck in C
#: code past twice the limit, the whole process writes its counts and exits with HARD_HANG_EXIT.
CASE_LIMIT_S = float(os.environ.get("THERMOBEARING_FUZZ_CASE_LIMIT_S", "0"))
HARD_HANG_EXIT = 70


class CaseTimeout(Exception):
    """A fuzz case ran past ``CASE_LIMIT_S``."""


_CURRENT: list = [None]  # (target, start time) of the case running now


def _watchdog() -> None:
    import sys
    import threading
    import time

    def loop():
        while True:
            time.sleep(1.0)
            cur = _CURRENT[0]
            if cur is not None and time.monotonic() - cur[1] > 2 * CASE_LIMIT_S + 5:
                record(cur[0], "hang", time.monotonic() - cur[1])
                print(f"\nfuzz case of {cur[0]!r} stuck for {time.monotonic() - cur[1]:.0f} s (in C code?): "
                      "stopping this run", file=sys.stderr, flush=True)
                import faulthandler
                faulthandler.dump_traceback(all_threads=True)
                os._exit(HARD_HANG_EXIT)
    threading.Thread(target=loop, name="fuzz-watchdog", daemon=True).start()


_WATCHDOG_STARTED = [False]


@contextmanager
def case(target: str):
    """Count one fuzz case: ``accepted`` unless ``c.reject()`` was called; any exception is a failure,
    a case over :data:`CASE_LIMIT_S` a hang.

    >>> with case("params") as c:
    ...     c.reject()
    """
    import signal
    import threading
    import time

    c = Case()
    t0 = time.monotonic()
    timed = CASE_LIMIT_S > 0 and threading.current_thread() is threading.main_thread() and hasattr(signal, "setitimer")
    if timed:
        if not _WATCHDOG_STARTED[0]:
            _WATCHDOG_STARTED[0] = True
            _watchdog()

        def on_alarm(signum, frame):
            raise CaseTimeout(f"{target}: case over the {CASE_LIMIT_S:g} s limit")
        old = signal.signal(signal.SIGALRM, on_alarm)
        signal.setitimer(signal.ITIMER_REAL, CASE_LIMIT_S)
        _CURRENT[0] = (target, t0)
    try:
        yield c
    except CaseTimeout:
        record(target, "hang", time.monotonic() - t0)
        raise
    except BaseException as exc:
        # hypothesis' own control flow (assume/reject) is not a failure of the target
        if type(exc).__module__.startswith("hypothesis"):
            raise
        record(target, "failure", time.monotonic() - t0)
        raise
    finally:
        if timed:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
            _CURRENT[0] = None
    record(target, c.outcome, time.monotonic() - t0)
