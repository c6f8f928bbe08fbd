"""No orphans: the processes of a local sweep pool die with the process that coordinates it.

A coordinator killed by any signal (SIGKILL included) gets no chance to shut its pool down, and the
forkserver and the workers it forked would run on for ever, writing point files nobody indexes.
Each of them therefore asks the kernel for SIGKILL when its parent dies (Linux
``prctl(PR_SET_PDEATHSIG)``: the forkserver's parent is the coordinator, a worker's the forkserver
or, with the spawn method, the coordinator); where that call does not exist, a daemon thread
polls the coordinator once a second and ends the process when it is gone. The resource tracker
then sees its pipe close and exits too.
"""
from __future__ import annotations

import os
import signal
import threading
import time

_PR_SET_PDEATHSIG = 1
POLL_S = 1.0  #: seconds between two looks at the coordinator where prctl is not available
#: Environment variable through which a coordinator gives its pid to the forkserver it starts.
COORDINATOR_ENV = "THERMOBEARING_SWEEP_COORDINATOR_PID"


def _pdeathsig() -> bool:
    """Ask for SIGKILL when the parent dies; False where the kernel has no such call."""
    try:
        import ctypes
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # exists, owned by someone else: the pid was reused, ours is gone
        return False
    return True


def _watch(pid: int) -> None:
    def loop():
        while _alive(pid):
            time.sleep(POLL_S)
        os._exit(1)
    threading.Thread(target=loop, name="thermobearing-lifeline", daemon=True).start()


def arm(parent_pid: int, coordinator_pid: int | None = None) -> None:
    """Make this process die with ``parent_pid`` (its parent; checked again after the call, in case
    the parent died first) and, where prctl is missing, with ``coordinator_pid``."""
    armed = _pdeathsig()
    # The parent (or the coordinator) died before the call took effect: we were re-parented.
    if os.getppid() != parent_pid or (coordinator_pid is not None and not _alive(coordinator_pid)):
        os._exit(1)
    if not armed:
        _watch(coordinator_pid or parent_pid)


def worker_init(coordinator_pid: int) -> None:
    """``ProcessPoolExecutor`` initializer of every sweep worker."""
    arm(os.getppid(), coordinator_pid)
