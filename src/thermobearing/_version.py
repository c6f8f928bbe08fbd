"""The installed version, read once from the package metadata, and the hash of the sources that run."""
import hashlib
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

try:
    __version__ = version("thermobearing")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

#: The package folder whose files :func:`source_hash` reads (the one imported, not the installed one).
PACKAGE_DIR = Path(__file__).resolve().parent


def source_hash() -> str:
    """16 hex digits of SHA-256 over the package's own source and data files (path and bytes).

    Results written to disk carry it (``tables.json`` of ``thermobearing reproduce``, the records
    of a sweep store), so that a reader can tell numbers made by other code: the version alone
    does not change between commits, nor in an editable install. Computed afresh on every call
    (a few ms), so an edited tree is never read as the one it was.
    """
    h = hashlib.sha256()
    files = [p for p in PACKAGE_DIR.rglob("*") if p.suffix in (".py", ".json", ".toml") and p.is_file()
             and "__pycache__" not in p.parts]
    for p in sorted(files, key=lambda q: q.relative_to(PACKAGE_DIR).as_posix()):
        h.update(p.relative_to(PACKAGE_DIR).as_posix().encode() + b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]
