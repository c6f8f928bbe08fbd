"""Safe input files: a regular file of bounded size, opened without ever blocking.

A FIFO named ``run.toml`` would block ``open()`` for ever and ``/dev/zero`` would be read until
memory runs out; every small text input (run configuration, bearing file, sweep spec, JSON
sidecar) is therefore opened non-blocking, checked to be a regular file and read up to a limit.
"""
from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

from thermobearing.errors import InputError

#: Largest text input read (TOML configuration, bearing file, sweep spec, sidecar), bytes. A
#: complete commented run configuration is about 10 kB; a sweep spec listing every value of a
#: large grid stays well under this.
MAX_TEXT_BYTES = 4 * 1024 * 1024


def _shown(path) -> str:
    s = str(path)
    return repr(s if len(s) <= 120 else s[:117] + "...")


def path_problem(path) -> str | None:
    """Why ``path`` cannot name a file on this system (a NUL byte, a component over the name
    limit, a path over the path limit), or None. Checked before any ``os`` call, which would
    raise ``ValueError`` or ``OSError`` 36 (ENAMETOOLONG) instead of answering."""
    if not isinstance(path, (str, bytes, os.PathLike)):  # read_signal(5): os.fspath's TypeError otherwise
        return f"is of type {type(path).__name__}, not a str or a Path"
    s = os.fspath(path)
    if isinstance(s, bytes):
        s = os.fsdecode(s)
    if not s.strip():  # Path("") is "." (the current folder): never what was meant
        return "is empty: give a file name"
    if "\x00" in s:
        return "contains a NUL character"
    try:
        name_max = os.pathconf(".", "PC_NAME_MAX")
        path_max = os.pathconf(".", "PC_PATH_MAX")
    except (OSError, ValueError, AttributeError):  # no pathconf (Windows): the usual limits
        name_max, path_max = 255, 4096
    if len(os.fsencode(s)) >= path_max:
        return f"is {len(os.fsencode(s))} bytes long, over the {path_max}-byte path limit"
    for part in Path(s).parts:
        if len(os.fsencode(part)) > name_max:
            return f"has a component {len(os.fsencode(part))} bytes long, over the {name_max}-byte name limit"
    return None


def check_path(path, what: str = "file") -> Path:
    """``path`` as a Path, or a one-line :class:`InputError` if no file could have that name."""
    why = path_problem(path)
    if why:
        raise InputError(f"{what} {_shown(path)} is not allowed: the name {why}")
    return Path(path)


def open_regular(path, what: str = "file"):
    """A binary file object for the regular file ``path``, opened without blocking.

    Raises
    ------
    InputError
        Missing, a folder, a device, a FIFO or a socket, unreadable, or a name no file can have.
    """
    p = check_path(path, what)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(p, flags)
    except FileNotFoundError:
        raise InputError(f"{what} {_shown(p)} does not exist") from None
    except IsADirectoryError:
        raise InputError(f"{what} {_shown(p)} is a directory: give a file") from None
    except OSError as exc:
        if exc.errno == errno.ENXIO:  # a FIFO without writer opened for writing, a socket
            raise InputError(f"{what} {_shown(p)} is not a regular file (a pipe or socket)") from None
        raise InputError(f"{what} {_shown(p)} cannot be read ({' '.join(str(exc.strerror or exc).split())})") from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise InputError(f"{what} {_shown(p)} is a directory: give a file")
        if not stat.S_ISREG(st.st_mode):
            raise InputError(f"{what} {_shown(p)} is not a regular file (a device, pipe or socket)")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_bytes_limited(path, what: str = "file", max_bytes: int | None = None) -> bytes:
    """The bytes of the regular file ``path``, refused beyond ``max_bytes`` (default :data:`MAX_TEXT_BYTES`)."""
    max_bytes = MAX_TEXT_BYTES if max_bytes is None else max_bytes
    with open_regular(path, what) as fh:
        size = os.fstat(fh.fileno()).st_size
        if size > max_bytes:
            raise InputError(f"{what} {_shown(path)} is {size} bytes: at most {max_bytes} are allowed")
        data = fh.read(max_bytes + 1)
    if len(data) > max_bytes:  # a file growing while read
        raise InputError(f"{what} {_shown(path)} is over {max_bytes} bytes: at most {max_bytes} are allowed")
    return data


def read_text_limited(path, what: str = "file", max_bytes: int | None = None) -> str:
    """The UTF-8 text of the regular file ``path`` (see :func:`read_bytes_limited`)."""
    data = read_bytes_limited(path, what, max_bytes)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {_shown(path)} is not UTF-8 text (byte {exc.start})") from None
