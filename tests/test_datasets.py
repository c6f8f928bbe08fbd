"""``thermobearing.datasets`` and ``thermobearing data``: downloads for real, from a loopback HTTP
server (no outside network), verified by SHA-256; copies from a local folder; the registry itself."""
from __future__ import annotations

import functools
import hashlib
import http.server
import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from thermobearing import datasets
from thermobearing.cli import main
from thermobearing.errors import InputError, ThermobearingError

from datafiles import DATA, need


@pytest.fixture
def server(tmp_path):
    """An HTTP server on 127.0.0.1 serving ``tmp_path / "mirror"``; yields (folder, base URL)."""
    root = tmp_path / "mirror"
    root.mkdir()

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(root)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield root, f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """An empty cache, and no THERMOBEARING_DATA folder."""
    monkeypatch.setenv(datasets.ENV_CACHE, str(tmp_path / "cache"))
    monkeypatch.delenv(datasets.ENV_DATA, raising=False)
    monkeypatch.delenv(datasets.ENV_URL, raising=False)
    return tmp_path / "cache"


@pytest.fixture
def fake_registry(monkeypatch):
    """A one-record registry whose record is 20 kB of known bytes (no recorded data needed)."""
    payload = bytes(range(256)) * 80
    reg = {"toy": {"dataset": "toy set", "official_source": "here", "licence": "none",
                   "files": [{"file": "a.bin", "sha256": hashlib.sha256(payload).hexdigest(),
                              "size_bytes": len(payload), "url": "http://127.0.0.1:9/unused",
                              "fault_location": "outer"}]}}
    monkeypatch.setattr(datasets, "registry", lambda: reg)
    return payload


def test_registry_lists_every_public_record_with_its_hash_and_source():
    reg = datasets.registry()
    assert set(reg) == {"cwru", "cwru_fan_end", "mfpt", "ims"}
    names = datasets.records()
    assert len(names) == 38 and "cwru/130.mat" in names and len(set(names)) == 38
    for name in names:
        e = datasets.entry(name)
        assert len(e["sha256"]) == 64 and int(e["sha256"], 16) >= 0
        assert e["url"].startswith("https://raw.githubusercontent.com/") and e["source_commit"] in e["url"]
    assert datasets.entry("cwru/130.mat")["fault_location"] == "outer"
    with pytest.raises(InputError, match="not known"):
        datasets.entry("cwru/999.mat")


def test_download_verifies_and_refuses_a_wrong_hash(server, cache, fake_registry):
    root, url = server
    (root / "toy").mkdir()
    (root / "toy" / "a.bin").write_bytes(fake_registry)
    assert datasets.locate("toy/a.bin") is None
    with pytest.raises(datasets.DataMissingError, match="thermobearing data fetch"):
        datasets.path("toy/a.bin", download=False)
    [got] = datasets.fetch(["toy"], url=url)
    assert got == cache / "toy" / "a.bin" and got.read_bytes() == fake_registry
    assert json.loads((cache / "toy" / "manifest.json").read_text())["dataset"] == "toy set"
    assert datasets.path("toy/a.bin") == got and datasets.verify() == {"toy/a.bin": "ok"}
    # a damaged copy in the cache is noticed, and a damaged mirror refused
    got.write_bytes(fake_registry[:-1] + b"x")
    assert datasets.verify() == {"toy/a.bin": "bad hash"}
    (root / "toy" / "a.bin").write_bytes(fake_registry[::-1])
    with pytest.raises(InputError, match="SHA256|hash"):
        datasets.fetch("toy/a.bin", url=url)
    with pytest.raises(ThermobearingError, match=r"toy/a.bin: download from 127.0.0.1:9 failed \(connection refused\)"):
        datasets.fetch("toy/a.bin", url="http://127.0.0.1:9")


def test_copy_from_a_folder_is_verified(tmp_path, cache, fake_registry):
    src = tmp_path / "src" / "toy"
    src.mkdir(parents=True)
    (src / "a.bin").write_bytes(fake_registry[:-1])
    with pytest.raises(InputError, match="differs from the registry"):
        datasets.fetch(source=tmp_path / "src")
    assert not (cache / "toy" / "a.bin").exists()
    (src / "a.bin").write_bytes(fake_registry)
    assert datasets.fetch(source=tmp_path / "src")[0].read_bytes() == fake_registry


def test_environment_folder_is_used_in_place(tmp_path, cache, fake_registry, monkeypatch):
    (tmp_path / "mine" / "toy").mkdir(parents=True)
    (tmp_path / "mine" / "toy" / "a.bin").write_bytes(fake_registry)
    monkeypatch.setenv(datasets.ENV_DATA, str(tmp_path / "mine"))
    assert datasets.path("toy/a.bin") == tmp_path / "mine" / "toy" / "a.bin"
    assert not cache.exists()  # nothing downloaded or copied
    monkeypatch.setenv(datasets.ENV_DATA, str(tmp_path / "nowhere"))
    with pytest.raises(InputError, match="THERMOBEARING_DATA"):
        datasets.data_dir()


def test_fetch_does_not_download_what_the_environment_folder_holds(tmp_path, cache, fake_registry, monkeypatch):
    """With THERMOBEARING_DATA set, a record verified there is used in place: fetch downloads
    nothing (offline it used to fail) and writes nothing into the cache."""
    import pooch

    def offline(self, fname, **kw):
        raise AssertionError("fetch downloaded a record THERMOBEARING_DATA holds")

    monkeypatch.setattr(pooch.Pooch, "fetch", offline)
    (tmp_path / "mine" / "toy").mkdir(parents=True)
    (tmp_path / "mine" / "toy" / "a.bin").write_bytes(fake_registry)
    monkeypatch.setenv(datasets.ENV_DATA, str(tmp_path / "mine"))
    lines = []
    assert datasets.fetch("toy/a.bin", log=lines.append) == [tmp_path / "mine" / "toy" / "a.bin"]
    assert "nothing downloaded" in lines[0] and not (cache / "toy" / "a.bin").exists()


def test_cli_fetches_a_real_record_from_a_loopback_mirror(server, cache, capsys):
    """The real registry and a real record: served over HTTP, fetched, verified, then diagnosed."""
    root, url = server
    src = need("ims/1st_test_2003.10.22.12.06.24.txt")
    (root / "ims").mkdir()
    (root / "ims" / src.name).write_bytes(src.read_bytes())
    assert main(["data", "fetch", "ims", "--url", url]) == 0
    out = capsys.readouterr().out
    assert "ims/1st_test_2003.10.22.12.06.24.txt: downloaded to" in out and "SHA-256 verified" in out
    assert main(["data", "path", "ims/1st_test_2003.10.22.12.06.24.txt"]) == 0
    here = capsys.readouterr().out.strip()
    assert here == str(cache / "ims" / src.name)
    assert main(["diagnose", here, "--channel", "ch1", "--speed-rpm", "2000", "--bearing", "ZA-2115", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdict"] == "healthy"
    assert main(["data", "list", "--json"]) == 0
    rows = {r["name"]: r["path"] for r in json.loads(capsys.readouterr().out)["records"]}
    assert rows["ims/1st_test_2003.10.22.12.06.24.txt"] == here and rows["cwru/130.mat"] is None
    assert main(["data", "path", "cwru/130.mat"]) == 2
    assert "thermobearing data fetch" in capsys.readouterr().err
    assert main(["data", "verify", "ims"]) == 0 and "1 of 1 records verified" in capsys.readouterr().out
    (cache / "ims" / src.name).write_bytes(b"damaged")
    assert main(["data", "verify", "ims"]) == 1 and "bad hash" in capsys.readouterr().out


NEXT_STEPS = ("thermobearing data fetch --from DIR", "--url URL", "THERMOBEARING_DATA_URL=URL", "THERMOBEARING_DATA=DIR")


def test_offline_fetch_is_one_line_with_the_record_the_host_and_what_to_do(cache, monkeypatch, capsys):
    """No network: a name that does not resolve (as requests reports it, a page long) gives one
    line naming the record and the host, and the ways to get the record without downloading it."""
    import pooch
    import requests

    def offline(self, fname, **kw):
        raise requests.exceptions.ConnectionError(
            "HTTPSConnectionPool(host='raw.githubusercontent.com', port=443): Max retries exceeded with url: "
            "/x/130.mat (Caused by NameResolutionError(\"HTTPSConnection(host='raw.githubusercontent.com', "
            "port=443): Failed to resolve 'raw.githubusercontent.com' ([Errno -3] Temporary failure in name "
            "resolution)\"))")

    monkeypatch.setattr(pooch.Pooch, "fetch", offline)
    assert main(["data", "fetch", "cwru/130.mat"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("error: cwru/130.mat: download from raw.githubusercontent.com "
                                                  "failed (the host name does not resolve: no network or no DNS)")
    assert "HTTPSConnectionPool" not in err and all(step in err for step in NEXT_STEPS), err
    assert not (cache / "cwru" / "130.mat").exists()


def test_example_offline_prints_the_one_line_and_exits_2(tmp_path):
    """examples/diagnose_cwru.py with its default record not here and the download refused
    (a mirror on a closed loopback port): the one line, exit code 2, no traceback."""
    env = {k: v for k, v in os.environ.items() if k != datasets.ENV_DATA}
    env.update({datasets.ENV_CACHE: str(tmp_path / "cache"), datasets.ENV_URL: "http://127.0.0.1:9"})
    example = Path(__file__).resolve().parents[1] / "examples" / "diagnose_cwru.py"
    r = subprocess.run([sys.executable, str(example)], env=env, capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stdout == "", (r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith("error: cwru/105.mat: download from 127.0.0.1:9 failed (connection refused)")
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert all(step in r.stderr for step in NEXT_STEPS), r.stderr
