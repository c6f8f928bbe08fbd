"""Imported only by the multiprocessing forkserver of a sweep pool (``set_forkserver_preload``):
it ties the forkserver's life to the coordinator's, and each worker's to the forkserver's from the
moment it is forked (:mod:`thermobearing.sweep.lifeline`)."""
import os

from thermobearing.sweep.lifeline import COORDINATOR_ENV, arm

# The coordinator's pid comes from the environment it started us with, not from getppid(): a
# coordinator killed while this interpreter was starting has already re-parented us, and
# getppid() would then name the new parent and arm nothing useful.
arm(int(os.environ.get(COORDINATOR_ENV, os.getppid())))

_FORKSERVER_PID = os.getpid()
# A worker is armed again by the pool's initializer, but only after it has read its start data
# from the coordinator; armed at the fork itself, a worker forked just before the coordinator died
# cannot outlive the forkserver (measured: 1 orphan in about 30 SIGKILLs without this).
os.register_at_fork(after_in_child=lambda: arm(_FORKSERVER_PID))
