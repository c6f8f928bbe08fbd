"""Safe output files: never overwrite without consent, never leave a half-written file.

Results are written to a temporary file in the destination folder and renamed into place, so
that a crash leaves either the old file or the complete new one.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from thermobearing.errors import InputError, OutputExistsError, ThermobearingError

# The process umask, read once (os.umask can only be read by setting it).
_UMASK = os.umask(0)
os.umask(_UMASK)


def _check_name(path, what: str, kind: str = "file") -> None:
    from thermobearing.io.inputs import path_problem
    if not str(path).strip():
        raise InputError(f"{what} {str(path)!r} is not allowed: give a {kind} name")
    why = path_problem(path)
    if why:
        shown = str(path) if len(str(path)) <= 120 else str(path)[:117] + "..."
        raise InputError(f"{what} {shown!r} is not allowed: the name {why}")


def check_writable(path, overwrite: bool = False) -> Path:
    """Refuse to clobber ``path`` unless ``overwrite``; check that its folder exists.

    Also refused: an empty name, a name no file can have (NUL, a component over the name limit),
    and a name ending in ``/`` (a folder, where a file is meant: ``Path`` would drop the slash).
    """
    _check_name(path, "output")
    if str(path).endswith(("/", os.sep)):
        raise InputError(f"output {str(path)!r} ends in '/', i.e. names a folder: give a file name")
    path = Path(path)
    if path.is_dir():  # before the exists check: --overwrite would not help
        raise InputError(f"output {str(path)!r} is a directory: give a file name")
    # lexists: a dangling symbolic link is something the user has, too.
    if os.path.lexists(path) and not overwrite:
        raise OutputExistsError(path)
    if os.path.lexists(path) and not path.is_symlink() and not path.is_file():
        # A device, a FIFO, a socket: renaming a new file over it would destroy it.
        raise InputError(f"output {str(path)!r} is not a regular file (a device, pipe or socket): "
                         "give a file name")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"output folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"output folder {str(parent)!r} is not writable")
    return path


def check_folder(path, what: str = "output folder") -> Path:
    """A folder to write into: not empty, a possible name, not an existing file. Created later."""
    _check_name(path, what, "folder")
    p = Path(path)
    if os.path.lexists(p) and not p.is_dir():
        raise InputError(f"{what} {str(p)!r} exists and is not a folder: give a folder")
    return p


def check_distinct(outputs: dict, inputs: dict | None = None) -> None:
    """Refuse outputs that name the same file as each other or as an input (``{label: path}``;
    None entries are skipped). Compared after resolving links, so ``a/../r.nc`` is ``r.nc``."""
    def key(p):
        return os.path.normcase(os.path.realpath(os.fspath(p)))
    seen = {}
    for label, p in (inputs or {}).items():
        if p is not None:
            seen.setdefault(key(p), f"input {label}")
    for label, p in outputs.items():
        if p is None:
            continue
        k = key(p)
        if k in seen:
            raise InputError(f"{label} {str(p)!r} is the same file as {seen[k]}: give each output its own name")
        seen[k] = label


def figure_format(path) -> str:
    """The image format a figure path asks for (its suffix; PNG without one), or a one-line error."""
    from matplotlib.figure import Figure

    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    # pgf needs a LaTeX installation, which a plot at the end of a long run must not depend on.
    allowed = {k: v for k, v in Figure().canvas.get_supported_filetypes().items() if k != "pgf"}
    if fmt not in allowed:
        raise InputError(f"figure {str(path)!r}: format {fmt!r} is not allowed: one of " + ", ".join(sorted(allowed)))
    return fmt


def check_figure(path, overwrite: bool = False) -> Path:
    """:func:`check_writable` and :func:`figure_format` for a figure file."""
    figure_format(path)
    return check_writable(path, overwrite)


@contextmanager
def atomic_path(path, overwrite: bool = False):
    """Yield a temporary path beside ``path``; rename it to ``path`` if the block succeeds."""
    path = check_writable(path, overwrite)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part" + path.suffix, dir=path.parent or ".")
    except OSError as exc:  # a folder that refuses new files (/proc, a read-only mount)
        raise ThermobearingError(f"cannot write {str(path)!r}: {' '.join(str(exc.strerror or exc).split())}") from None
    os.close(fd)
    # mkstemp makes the file private (0600); give the result the permissions of a plain new file.
    os.chmod(tmp, 0o666 & ~_UMASK)
    try:
        try:
            yield Path(tmp)
            os.replace(tmp, path)
        except OSError as exc:  # disk full, permissions ...: a one-line error, not a traceback
            raise ThermobearingError(f"cannot write {str(path)!r}: {' '.join(str(exc.strerror or exc).split())}; "
                                     "an existing file there is unchanged") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def save_figure(fig, path, overwrite: bool = False, dpi: int = 110):
    """Write ``fig`` to ``path`` atomically (format from the suffix); never clobbers unless asked."""
    check_figure(path, overwrite)
    with atomic_path(path, overwrite) as tmp:
        fig.savefig(tmp, dpi=dpi, format=figure_format(path))
    return fig


#: Suffixes that :func:`thermobearing.io.readers.read_signal` reads as another format: a NetCDF file
#: so named could not be read back (``simulate --out run.csv``, then ``diagnose run.csv``).
OTHER_FORMAT_SUFFIXES = (".mat", ".wav", ".csv", ".txt", ".tsv", ".dat")


def check_netcdf_name(path) -> Path:
    """Refuse a NetCDF output whose suffix names another format (see :data:`OTHER_FORMAT_SUFFIXES`)."""
    suffix = Path(path).suffix.lower()
    if suffix in OTHER_FORMAT_SUFFIXES:
        raise InputError(f"output {str(path)!r} is not allowed: a NetCDF file named {suffix} would be read back as "
                         f"another format; name it .nc")
    return Path(path)


def write_netcdf(ds, path, overwrite: bool = False) -> Path:
    """``ds.to_netcdf`` through :func:`atomic_path` (engine h5netcdf), to a name :func:`check_netcdf_name` allows."""
    check_netcdf_name(path)
    with atomic_path(path, overwrite) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    return Path(path)
