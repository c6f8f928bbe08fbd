"""Counts of fuzz cases per target: tried, accepted, rejected cleanly, failures.

Every fuzz test calls :func:`record` once per generated case (``outcome`` one of ``accepted``,
``rejected``, ``failure``). ``tests/conftest.py`` prints :func:`table` at the end of the pytest
session; ``benchmarks/bench_fuzz.py`` runs the fuzzers with more examples and prints the same
table. A case that fails is recorded before its assertion fires, so failures are counted too.
"""
from __future__ import annotations

from collections import Counter, defaultdict

OUTCOMES = ("accepted", "rejected", "failure")
STATS: dict[str, Counter] = defaultdict(Counter)


def record(target: str, outcome: str) -> None:
    """Count one case of ``target``; ``outcome``: accepted, rejected (clean one-line error) or failure."""
    if outcome not in OUTCOMES:
        raise ValueError(f"outcome {outcome!r}: one of {OUTCOMES}")
    STATS[target]["tried"] += 1
    STATS[target][outcome] += 1


def reset() -> None:
    STATS.clear()


def rows() -> list[tuple[str, int, int, int, int]]:
    return [(t, c["tried"], c["accepted"], c["rejected"], c["failure"]) for t, c in sorted(STATS.items())]


def table() -> str:
    """A plain-text table, one row per target plus a total."""
    r = rows()
    if not r:
        return "no fuzz cases recorded"
    w = max(len("target"), *(len(x[0]) for x in r))
    head = f"{'target':<{w}}  {'tried':>7}  {'accepted':>8}  {'rejected':>8}  {'failures':>8}"
    lines = [head, "-" * len(head)]
    for t, n, a, rj, f in r:
        lines.append(f"{t:<{w}}  {n:>7}  {a:>8}  {rj:>8}  {f:>8}")
    tot = [sum(x[i] for x in r) for i in range(1, 5)]
    lines += ["-" * len(head), f"{'total':<{w}}  {tot[0]:>7}  {tot[1]:>8}  {tot[2]:>8}  {tot[3]:>8}"]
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


@contextmanager
def case(target: str):
    """Count one fuzz case: ``accepted`` unless ``c.reject()`` was called; any exception is a failure.

    >>> with case("params") as c:
    ...     c.reject()
    """
    c = Case()
    try:
        yield c
    except BaseException as exc:
        # hypothesis' own control flow (assume/reject) is not a failure of the target
        if type(exc).__module__.startswith("hypothesis"):
            raise
        record(target, "failure")
        raise
    record(target, c.outcome)
