"""Where numba caches the compiled dynamics: beside the sources when writable, else the user's
cache folder (numba's own choices), else a private folder under the system temporary folder,
announced in one line on stderr. Without this, a read-only installation and home folder make
``@njit(cache=True)`` raise ``RuntimeError: cannot cache function`` at import."""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
        return True
    except OSError:
        return False


def _numba_finds_a_folder(py_file: str) -> bool | None:
    """Whether one of numba's own cache locators accepts ``py_file`` (None: cannot tell)."""
    try:
        from numba.core.caching import _CacheImpl

        def probe():
            pass
        return any(cls.from_function(probe, py_file) is not None for cls in _CacheImpl._locator_classes)
    except Exception:  # noqa: BLE001 - numba internals changed: fall back to looking at the folders
        return None


def ensure_cache_dir() -> str | None:
    """Set ``NUMBA_CACHE_DIR`` when numba would find no writable cache folder; returns it (or None)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return None
    in_tree = Path(__file__).resolve().parent / "__pycache__"
    user = Path(os.environ.get("XDG_CACHE_HOME") or Path("~").expanduser() / ".cache") / "numba"
    found = _numba_finds_a_folder(str(Path(__file__).resolve().parent / "dynamics.py"))
    if found or (found is None and (_writable(in_tree) or _writable(user))):
        return None
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    fallback = Path(tempfile.gettempdir()) / f"thermobearing-numba-cache-{uid}"
    os.environ["NUMBA_CACHE_DIR"] = str(fallback)
    if "numba" in sys.modules:  # numba read its configuration at import: tell it too
        import numba.core.config as cfg
        cfg.CACHE_DIR = str(fallback)
    print(f"note: {in_tree} and {user} are not writable: compiled functions are cached in {fallback}",
          file=sys.stderr)
    return str(fallback)


ensure_cache_dir()


def depends_on(dispatcher, *modules) -> None:
    """Make the on-disk cache of ``dispatcher`` stale when the source of any of ``modules`` changes.

    numba checks only the file that defines a cached function, but the batched kernels compile the
    dynamics into themselves: after an edit of dynamics.py (or a merge) their cached code would still
    run the old right-hand side, silently. Their cache stamp therefore also carries the modules'
    file stamps. Uses numba internals; if those change, caching of ``dispatcher`` is turned off
    rather than risk stale code.
    """
    try:
        cache_file = dispatcher._cache._cache_file
        stamps = [cache_file._source_stamp]
        for mod in modules:
            st = os.stat(mod.__file__)
            stamps.append((st.st_mtime, st.st_size))
        cache_file._source_stamp = tuple(stamps)
    except (AttributeError, OSError):
        try:
            from numba.core.caching import NullCache

            dispatcher._cache = NullCache()
        except ImportError:  # pragma: no cover - numba without its cache classes
            pass
