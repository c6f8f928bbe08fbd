"""Public bearing recordings (CWRU drive and fan end, MFPT, IMS): a registry, a cache, a fetcher.

The registry (``registry.json`` beside this file, built by ``dev/build_data_registry.py``) lists
every record with its public source, licence, labels and SHA-256. :func:`fetch` downloads records
with :mod:`pooch` into a user cache, verifying each hash, or copies them (verified too) from a local
folder; :func:`path` gives the local file of one record, fetching it if needed::

    from thermobearing import datasets, read_signal, diagnose
    sig = read_signal(datasets.path("cwru/130.mat"))     # downloads 2.9 MB once
    diagnose(sig).verdict                                  # 'outer'

Where records are looked for, in this order (see :func:`data_dir`): the folder named by the
environment variable ``THERMOBEARING_DATA`` (used in place, nothing is downloaded), then the cache
(``THERMOBEARING_CACHE``, default the user cache folder ``thermobearing``). Both hold the layout
``<dataset>/<file>`` with a ``<dataset>/manifest.json``. ``THERMOBEARING_DATA_URL`` names a mirror
with that layout to download from instead of each record's public URL.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import shutil
from pathlib import Path

from thermobearing.errors import InputError, ThermobearingError

ENV_DATA = "THERMOBEARING_DATA"
ENV_CACHE = "THERMOBEARING_CACHE"
ENV_URL = "THERMOBEARING_DATA_URL"

#: What to tell someone whose recordings are missing.
FETCH_HINT = ("get them with `thermobearing data fetch` (about 100 MB, public CWRU, MFPT and IMS records, "
              "verified by SHA-256), or `thermobearing data fetch --from DIR` from a folder that holds them, "
              f"or set {ENV_DATA}=DIR to use such a folder in place")


class DataMissingError(ThermobearingError, FileNotFoundError):
    """A record is neither in ``THERMOBEARING_DATA`` nor in the cache."""


@functools.cache
def registry() -> dict:
    """dataset name -> its manifest: metadata (source, licence, bearing) and ``files`` (one dict per
    record: ``file``, ``sha256``, ``size_bytes``, ``url``, ``fault_location``, ``speed_rpm`` ...)."""
    with open(Path(__file__).with_name("registry.json"), encoding="utf-8") as f:
        return json.load(f)["datasets"]


def records(dataset: str | None = None) -> list[str]:
    """Names ``<dataset>/<file>`` of the registered records, of one dataset or of all."""
    reg = registry()
    if dataset is not None and dataset not in reg:
        raise InputError(f"dataset {dataset!r} is not known: one of {', '.join(reg)}")
    return [f"{d}/{f['file']}" for d, m in reg.items() if dataset in (None, d) for f in m["files"]]


def entry(name: str) -> dict:
    """The registry entry of one record, ``<dataset>/<file>``."""
    dataset, _, file = str(name).replace("\\", "/").partition("/")
    for f in registry().get(dataset, {}).get("files", []):
        if f["file"] == file:
            return f
    raise InputError(f"record {name!r} is not known: a name such as 'cwru/130.mat' "
                     "(`thermobearing data list` shows them all)")


def _names(names) -> list[str]:
    """Record names from dataset names and record names (all records for None or empty)."""
    if not names:
        return records()
    if isinstance(names, str):
        names = [names]
    out: list[str] = []
    for n in names:
        n = str(n).strip("/")
        out += records(n) if "/" not in n else [f"{n.split('/', 1)[0]}/{entry(n)['file']}"]
    return list(dict.fromkeys(out))


def cache_dir() -> Path:
    """Where :func:`fetch` puts records: ``THERMOBEARING_CACHE``, else the user cache folder."""
    env = os.environ.get(ENV_CACHE)
    if env:
        return Path(env).expanduser()
    import pooch

    return Path(pooch.os_cache("thermobearing"))


def local_dir() -> Path | None:
    """The folder ``THERMOBEARING_DATA`` names, or None; an error if it names no folder."""
    env = os.environ.get(ENV_DATA)
    if not env:
        return None
    p = Path(env).expanduser()
    if not p.is_dir():
        raise InputError(f"{ENV_DATA}={env!r} is not allowed: it must name a folder holding <dataset>/<file>")
    return p


def data_dir() -> Path:
    """The folder records are read from: ``THERMOBEARING_DATA`` if set, else the cache."""
    return local_dir() or cache_dir()


def locate(name: str) -> Path | None:
    """The local file of record ``name`` (``THERMOBEARING_DATA``, then the cache), or None."""
    entry(name)
    for root in (local_dir(), cache_dir()):
        if root is not None and (root / name).is_file():
            return root / name
    return None


def path(name: str, *, download: bool = True) -> Path:
    """The local file of record ``name`` (e.g. ``"cwru/130.mat"``), fetched first if it is missing
    and ``download``; :class:`DataMissingError` (with how to get it) otherwise."""
    found = locate(name)
    if found is not None:
        if sha256(found) == entry(name)["sha256"]:
            return found
        if found.parent.parent != cache_dir() or not download:
            raise InputError(f"{found}: SHA-256 differs from the registry's for {name}: a damaged copy or "
                             "another version of the record")
    if not download:
        raise DataMissingError(f"recorded data missing: {name}; {FETCH_HINT}")
    return fetch([name])[0]


def _verified(path: Path, name: str) -> bool:
    """``path`` is a file holding the published record ``name`` (its registered SHA-256)."""
    return path.is_file() and sha256(path) == entry(name)["sha256"]


def sha256(file) -> str:
    """SHA-256 of a file, hex."""
    h = hashlib.sha256()
    with open(file, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _write_manifests(root: Path, names) -> None:
    """``<dataset>/manifest.json`` from the registry, so that a fetched folder reads like the original."""
    for dataset in {n.split("/", 1)[0] for n in names}:
        target = root / dataset / "manifest.json"
        text = json.dumps(registry()[dataset], indent=1, ensure_ascii=False) + "\n"
        if not target.is_file() or target.read_text(encoding="utf-8") != text:
            tmp = target.with_name(f".{target.name}.part")
            tmp.write_text(text, encoding="utf-8")
            os.replace(tmp, target)


def _copy_verified(src: Path, dst: Path, name: str, digest: str) -> None:
    got = sha256(src)
    if got != digest:
        raise InputError(f"{src}: SHA-256 {got[:16]}... differs from the registry's {digest[:16]}... for {name}: "
                         "not the published record (a different version or a damaged copy)")
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(f".{dst.name}.part")
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)


def fetch(names=None, *, source=None, url: str | None = None, cache=None, progress: bool = False,
          log=None) -> list[Path]:
    """Put records into the cache, each verified by its SHA-256; returns their local files.

    Parameters
    ----------
    names : str or list of str, optional
        Datasets (``cwru``, ``cwru_fan_end``, ``mfpt``, ``ims``) or records (``cwru/130.mat``);
        default all.
    source : path, optional
        A local folder with the layout ``<dataset>/<file>`` to copy from instead of downloading.
    url : str, optional
        A mirror with that layout to download from (default ``THERMOBEARING_DATA_URL``, else each
        record's public URL).
    cache : path, optional
        Target folder (default :func:`cache_dir`).
    progress : bool
        Show a download progress bar (tqdm).
    log : callable, optional
        Called with one line per record (the command line prints them).

    Raises
    ------
    InputError
        An unknown name, a source folder without a record, a hash that does not match.
    ThermobearingError
        A download that fails (network, HTTP error).
    """
    import pooch

    wanted = _names(names)
    # "" is Path(".") for --from and --cache (the current folder), no mirror for --url: a mistake
    # (an unset shell variable), never what was meant
    for option, value in (("--from", source), ("--cache", cache), ("--url", url)):
        if value is not None and not str(value).strip():
            raise InputError(f"{option} {str(value)!r} is not allowed: give a {'URL' if option == '--url' else 'folder'}")
    root = Path(cache).expanduser() if cache is not None else cache_dir()
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cache folder {str(root)!r} cannot be created: {exc.strerror or exc}") from None
    url = url if url is not None else os.environ.get(ENV_URL) or None
    say = log or (lambda line: None)
    out = []
    if source is not None:
        src_root = Path(source).expanduser()
        if not src_root.is_dir():
            raise InputError(f"--from {str(source)!r} is not allowed: it must be a folder holding <dataset>/<file>")
        for name in wanted:
            e, dst, src = entry(name), root / name, src_root / name
            if _verified(dst, name):
                say(f"{name}: already in {root}, verified")
            elif not src.is_file():
                raise InputError(f"{src}: missing from the --from folder ({name}); {FETCH_HINT}")
            else:
                _copy_verified(src, dst, name, e["sha256"])
                say(f"{name}: copied from {src_root}, SHA-256 verified")
            out.append(dst)
    else:
        reg = {n: f"sha256:{entry(n)['sha256']}" for n in wanted}
        urls = {n: (url.rstrip("/") + "/" + n) if url else entry(n)["url"] for n in wanted}
        pooch.get_logger().setLevel("WARNING")  # this function reports each record itself
        store = pooch.create(path=root, base_url=(url or "").rstrip("/") + "/", registry=reg, urls=urls)
        # THERMOBEARING_DATA is read in place (docs/howto/data.rst): a record verified there is not
        # downloaded again (offline, with the folder set, fetch would otherwise fail).
        here = local_dir() if cache is None else None
        in_place = set()
        for name in wanted:
            if here is not None and _verified(here / name, name):
                say(f"{name}: in {ENV_DATA} ({here}), SHA-256 verified; nothing downloaded")
                out.append(here / name)
                in_place.add(name)
                continue
            had = _verified(root / name, name)
            try:
                out.append(Path(store.fetch(name, progressbar=progress)))
            except ValueError as exc:  # pooch: hash mismatch
                raise InputError(f"{name} from {urls[name]}: {' '.join(str(exc).split())}") from None
            except Exception as exc:  # requests' connection and HTTP errors, OS errors
                raise ThermobearingError(download_failure(name, urls[name], exc)) from None
            say(f"{name}: {'already in' if had else 'downloaded to'} {root}, SHA-256 verified")
        wanted = [n for n in wanted if n not in in_place]
    _write_manifests(root, wanted)
    return out


def _failure_reason(exc: BaseException) -> str:
    """Why a download failed, in a few words (requests' and urllib3's messages are a page long)."""
    response = getattr(exc, "response", None)
    if getattr(response, "status_code", None) is not None:
        return f"HTTP {response.status_code} {getattr(response, 'reason', '') or ''}".strip()
    text = " ".join(str(exc).split())
    for needles, words in ((("NameResolution", "Name or service not known", "Temporary failure in name resolution",
                             "nodename nor servname", "getaddrinfo failed"),
                            "the host name does not resolve: no network or no DNS"),
                           (("Connection refused",), "connection refused"),
                           (("Network is unreachable", "No route to host"), "network unreachable"),
                           (("timed out", "Timeout"), "timed out")):
        if any(n in text for n in needles):
            return words
    if type(exc).__name__ == "ConnectionError":
        return "network unreachable or connection failed"
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return f"{type(exc).__name__}: {text[:120]}"


def download_failure(name: str, url: str, exc: BaseException) -> str:
    """One line for a failed download: the record, the host, why, and how to get the record otherwise."""
    from urllib.parse import urlsplit

    host = urlsplit(url).netloc or url
    return (f"{name}: download from {host} failed ({_failure_reason(exc)}); to get it otherwise: "
            f"`thermobearing data fetch --from DIR` copies it from a folder that holds <dataset>/<file>, "
            f"`--url URL` (or {ENV_URL}=URL) downloads from a mirror with that layout, "
            f"{ENV_DATA}=DIR reads such a folder in place")


def status(names=None) -> list[dict]:
    """One dict per record: ``name``, ``dataset``, ``fault_location``, ``size_bytes``, ``path``
    (local file or None); hashes are not recomputed (see :func:`verify`)."""
    rows = []
    for name in _names(names):
        e = entry(name)
        found = locate(name)
        rows.append(dict(name=name, dataset=name.split("/", 1)[0], fault_location=e.get("fault_location"),
                         size_bytes=e["size_bytes"], path=None if found is None else str(found)))
    return rows


def verify(names=None) -> dict[str, str]:
    """record -> ``ok``, ``missing`` or ``bad hash`` for the local files."""
    out = {}
    for name in _names(names):
        found = locate(name)
        out[name] = "missing" if found is None else ("ok" if sha256(found) == entry(name)["sha256"] else "bad hash")
    return out
