"""Helpers of the tests that kill a running command (resume after SIGKILL)."""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path


def sigkill_after_indexed(cmd: list[str], index: Path, lines: int = 3, timeout_s: float = 60.0) -> None:
    """Run ``cmd`` in its own session and SIGKILL its whole process group once ``index`` holds
    ``lines`` lines (points finished); the command must still be running by then."""
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + timeout_s
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if index.is_file() and index.read_text().count("\n") >= lines:
                break
            time.sleep(0.01)
        assert proc.poll() is None, proc.stderr.read().decode()
        os.killpg(proc.pid, signal.SIGKILL)  # the command and its worker processes
    finally:
        proc.wait()
