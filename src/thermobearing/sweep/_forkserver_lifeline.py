"""Imported only by the multiprocessing forkserver of a sweep pool (``set_forkserver_preload``):
it ties the forkserver's life to the coordinator's (:mod:`thermobearing.sweep.lifeline`)."""
import os

from thermobearing.sweep.lifeline import arm

arm(os.getppid())
