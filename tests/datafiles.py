"""Where the tests find the recorded data (CWRU, MFPT, IMS), and what they do without them.

Looked for in this order: the folder ``THERMOBEARING_DATA`` names; ``../shared/data`` beside the
checkout (the developers' copy); the cache of ``thermobearing data fetch``. A test whose record is
missing is skipped with the instruction to fetch it, or fails when ``THERMOBEARING_REQUIRE_DATA=1``
(CI sets it: there, missing data is a broken set-up, not a reason to test less).
Labels and rates come from the package's registry, which is the manifests' content: the tests can
be collected, and skip cleanly, on a clone that has no data at all.
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from thermobearing import datasets

REQUIRE = os.environ.get("THERMOBEARING_REQUIRE_DATA", "") == "1"
_BESIDE = Path(__file__).resolve().parents[1].parent / "shared" / "data"


def _root() -> Path:
    if os.environ.get(datasets.ENV_DATA):
        return Path(os.environ[datasets.ENV_DATA]).expanduser()
    if _BESIDE.is_dir():
        return _BESIDE
    return datasets.cache_dir()


DATA = _root()


def missing(what) -> None:
    """Skip (or, with THERMOBEARING_REQUIRE_DATA=1, fail) for a missing record."""
    msg = f"recorded data missing: {what} (looked in {DATA}); {datasets.FETCH_HINT}"
    if REQUIRE:
        pytest.fail(msg)
    pytest.skip(msg)


def need(path) -> Path:
    """``path`` (absolute, or ``<dataset>/<file>`` under DATA) if it is there; else :func:`missing`."""
    path = Path(path)
    path = path if path.is_absolute() else DATA / path
    if not path.is_file():
        missing(path)
    return path


def manifest(dataset: str) -> dict:
    """The manifest of a dataset (from the registry: collection never needs the data)."""
    return datasets.registry()[dataset]


def need_all() -> None:
    """Every registered record is under DATA; else :func:`missing`."""
    names = datasets.records()
    absent = [n for n in names if not (DATA / n).is_file()]
    if absent:
        missing(f"{len(absent)} of {len(names)} records, e.g. {absent[0]}")
