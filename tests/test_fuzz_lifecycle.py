"""Sweep process lifecycle: no orphans when the coordinator dies, no unlisted point files, and a
store that follows no link it did not create (issue 17, items 4 and 5)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from thermobearing.errors import InputError
from thermobearing.sweep.store import Store

# Four points of four shapes (record lengths): none shares a batch of the batched integrator, so
# they run on the local process pool whose lifecycle is tested here.
SPEC = """
[base]
preset = "paper2021"
settle_time_s = 0.02
[grid]
duration_s = [0.30, 0.32, 0.34, 0.36]
"""


def _children(pid: int) -> set[int]:
    """Every descendant of ``pid`` (from /proc)."""
    kids: dict[int, list[int]] = {}
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            kids.setdefault(ppid, []).append(int(d.name))
    out, todo = set(), [pid]
    while todo:
        for c in kids.get(todo.pop(), []):
            if c not in out:
                out.add(c)
                todo.append(c)
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc (Linux)")
def test_sigkill_of_the_coordinator_alone_leaves_no_process_and_no_unlisted_file(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    store = tmp_path / "store"
    cmd = [sys.executable, "-m", "thermobearing", "sweep", str(spec), "--out", str(store), "--workers", "2", "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        family: set[int] = set()
        while time.monotonic() < deadline and proc.poll() is None:
            family |= _children(proc.pid)
            if len(family) >= 3 and (store / "points").is_dir():  # forkserver, 2 workers (+ tracker)
                break
            time.sleep(0.05)
        assert proc.poll() is None and len(family) >= 3, family
        family |= _children(proc.pid)
        proc.send_signal(signal.SIGKILL)  # the coordinator only, not its process group
    finally:
        proc.wait()
    # Workers die at once (PR_SET_PDEATHSIG); the resource tracker exits when the last of them has
    # closed its pipe, which takes longer on a loaded machine.
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and any(_alive(p) for p in family):
        time.sleep(0.1)
    left = [p for p in family if _alive(p)]
    for p in left:  # do not leave them to the rest of the test session
        os.kill(p, signal.SIGKILL)
    assert not left, f"orphans still running: {left}"
    # The next run of the store deletes files the index does not list, then completes.
    st = Store(store)
    listed = set(st.read_index())
    planted = st.point_path("0" * 16)
    planted.write_bytes(b"unlisted")
    from thermobearing.cli import main
    assert main(cmd[3:]) == 0
    assert not planted.exists()
    names = {p.stem for p in (store / "points").glob("*.nc")}
    assert names == set(Store(store).read_index()) and listed <= names


def test_store_does_not_follow_planted_links(tmp_path):
    outside = tmp_path / "outside"
    outside.mkdir()
    store = tmp_path / "s1"
    store.mkdir()
    (store / ".lock").symlink_to(outside / "victim")
    with pytest.raises(InputError, match="link"):
        Store(store).lock()
    assert not (outside / "victim").exists()
    store2 = tmp_path / "s2"
    store2.mkdir()
    (store2 / "points").symlink_to(outside, target_is_directory=True)
    st = Store(store2)
    with pytest.raises(InputError, match="link"):
        st.lock()
        try:
            st.create_or_check({"format": "x", "points": []})
        finally:
            st.unlock()
    assert not any(outside.iterdir())
