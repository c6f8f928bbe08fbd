"""Batched integrator: many runs of one shape advanced together on all cores (docs/model.rst §8).

A sweep, a training dataset or a calibration runs many points that differ only in their physical
constants. :func:`simulate_many` groups the points whose arrays have the same shape (step, record
rate, number of records, number of balls, ball forces stored or not) and advances each group with
:func:`integrate_batch`, a numba ``prange`` loop over the points of the group that calls, for each
point, the one-run integrator :func:`thermobearing.model.dynamics.integrate` on that point's own
arrays, in the same chunks as :func:`thermobearing.model.simulate.integrate_record`. Each point
therefore performs exactly the arithmetic of a single run: the results are bit-identical to
:func:`~thermobearing.model.simulate.simulate` of the same point (a test checks it), and any change
to the right-hand side applies to both. The gain over running points one by one in a process pool
is that one process, with one set of compiled code and no per-point start-up or pickling, keeps
every core busy.

Memory: a group of ``batch_size`` points holds its records at once (about 5.6 MB per simulated
second at the 50 kHz record rate), so :func:`simulate_many` works through a group ``batch_size``
points at a time; the caller keeps the datasets it needs.
"""
from __future__ import annotations

import numba
import numpy as np
from numba import njit, prange

from thermobearing.errors import DivergenceError
from thermobearing.model import dynamics as dyn
from thermobearing.model import impacts, slots
from thermobearing.model._numba_cache import depends_on
from thermobearing.model.params import RunParams

#: Points advanced together by default: enough lanes to balance the cores, small enough memory.
DEFAULT_BATCH_SIZE = 16


@njit(cache=True, error_model="numpy")
def _integrate_lane(k, x, n_rows, rows_per_chunk, dt, steps_per_record, c, cos_j, sin_j, events, record,
                    ball_record, limit_m, status, fail_step):
    """Lane ``k`` of :func:`integrate_batch`: the chunks of ``integrate_record``, one after the other."""
    if status[k] != dyn.OK:
        return
    store_balls = ball_record.shape[1] > 0
    row = 0
    while row < n_rows:
        rows = min(rows_per_chunk, n_rows - row)
        t0 = row * steps_per_record * dt
        if store_balls:
            st, s = dyn.integrate(x[k], t0, rows * steps_per_record, dt, steps_per_record, c[k], cos_j, sin_j,
                                  events[k], record[k, row:row + rows], ball_record[k, row:row + rows], limit_m[k])
        else:
            st, s = dyn.integrate(x[k], t0, rows * steps_per_record, dt, steps_per_record, c[k], cos_j, sin_j,
                                  events[k], record[k, row:row + rows], ball_record[k], limit_m[k])
        if st != dyn.OK:
            status[k] = st
            fail_step[k, 0] = s
            fail_step[k, 1] = row
            return
        row += rows


@njit(cache=True, parallel=True)
def integrate_batch(x, n_rows, rows_per_chunk, dt, steps_per_record, c, cos_j, sin_j, events, record, ball_record,
                    limit_m, status, fail_step):
    """Integrate every lane ``k`` of ``x[k]`` over ``n_rows`` record rows with :func:`dynamics.integrate`.

    Each lane runs the chunks of :func:`thermobearing.model.simulate.integrate_record` (the same
    start times ``row * steps_per_record * dt``, so the same arithmetic) one after the other, and
    the lanes are shared out between the threads: one synchronisation per batch, not per chunk.
    ``c[k]``, ``events[k]``, ``limit_m[k]`` are lane ``k``'s constants, event state and divergence
    limit; its records go to ``record[k]`` (and ``ball_record[k]`` when that has rows). A lane
    whose ``status`` is not OK on entry is skipped; one that diverges stops with its status, the
    index of the failing step within its last chunk (``fail_step[k, 0]``) and that chunk's first
    row (``fail_step[k, 1]``).
    """
    for k in prange(x.shape[0]):
        _integrate_lane(k, x, n_rows, rows_per_chunk, dt, steps_per_record, c, cos_j, sin_j, events, record,
                        ball_record, limit_m, status, fail_step)


@njit(cache=True)
def integrate_lanes(x, n_rows, rows_per_chunk, dt, steps_per_record, c, cos_j, sin_j, events, record, ball_record,
                    limit_m, status, fail_step):
    """:func:`integrate_batch` on one thread: the same lanes one after the other, without loading
    numba's parallel machinery (seconds in a fresh worker process)."""
    for k in range(x.shape[0]):
        _integrate_lane(k, x, n_rows, rows_per_chunk, dt, steps_per_record, c, cos_j, sin_j, events, record,
                        ball_record, limit_m, status, fail_step)


# The kernels compile the dynamics into themselves: their cache must go stale with dynamics.py
# and the modules it compiles in (the defect kernels, the slot layout).
for _kernel in (_integrate_lane, integrate_batch, integrate_lanes):
    depends_on(_kernel, dyn, impacts, slots)


def shape_key(p: RunParams) -> tuple:
    """What points must share to be advanced together: the shapes and the time grid of the arrays."""
    n = p.numerics
    return (n.time_step_s, n.record_rate_Hz, n.duration_s, p.bearing.n_balls, n.store_ball_forces)


def _integrate_group(params: list[RunParams]) -> list:
    """``integrate_record`` for points of one :func:`shape_key`: a tuple or an exception each."""
    from thermobearing.model.simulate import constants, derive, divergence_error, divergence_limit_m, initial_state

    p0 = params[0]
    n = p0.numerics
    dt = n.time_step_s
    spr = int(round(1.0 / (dt * n.record_rate_Hz)))
    n_rows = int(round(n.duration_s * n.record_rate_Hz))
    nb = p0.bearing.n_balls
    offsets = 2 * np.pi * np.arange(nb) / nb
    cos_j, sin_j = np.cos(offsets), np.sin(offsets)
    lanes = len(params)
    out: list = [None] * lanes
    cs, evs = [None] * lanes, [None] * lanes
    x = np.zeros((lanes, dyn.N_STATE))
    limit = np.zeros(lanes)
    active = np.zeros(lanes, dtype=np.bool_)
    for k, p in enumerate(params):
        try:
            dv = derive(p)
            cs[k] = constants(p, dv)
            evs[k] = dyn.new_events(cs[k])
            x[k] = initial_state(p, dv)
            limit[k] = divergence_limit_m(p)
            active[k] = True
        except Exception as exc:  # the one-run path reports it: see simulate_many
            out[k] = exc
    # Lanes with different defect sets have constant and event vectors of different lengths; the
    # integrator reads a lane's entries only up to its own defect count (c[C_N_DEF]), so trailing
    # zeros are never read and the lane's arithmetic is that of a single run.
    n_c = max((len(v) for v in cs if v is not None), default=dyn.N_CONST)
    n_e = max((len(v) for v in evs if v is not None), default=1)
    c = np.zeros((lanes, n_c))
    events = np.zeros((lanes, n_e))
    for k in range(lanes):
        if cs[k] is not None:
            c[k, :len(cs[k])] = cs[k]
            events[k, :len(evs[k])] = evs[k]
    record = np.empty((lanes, n_rows, dyn.N_RECORD))
    balls = np.empty((lanes, n_rows if n.store_ball_forces else 0, nb))
    # Lanes whose setup failed are marked done (any status but OK) and skipped.
    status = np.where(active, dyn.OK, -1).astype(np.int64)
    fail_step = np.zeros((lanes, 2), dtype=np.int64)
    # The chunks of integrate_record, so that every lane sees the same t0 + s dt as a single run.
    rows_per_chunk = max(1, int(round(0.02 * n.record_rate_Hz)))
    if active.any():
        kernel = integrate_lanes if numba.get_num_threads() == 1 or lanes == 1 else integrate_batch
        kernel(x, n_rows, rows_per_chunk, dt, spr, c, cos_j, sin_j, events, record, balls, limit, status, fail_step)
    for k, p in enumerate(params):
        if out[k] is not None:
            continue
        if status[k] != dyn.OK:
            t0 = fail_step[k, 1] * spr * dt
            out[k] = divergence_error(p, int(status[k]), t0 + (int(fail_step[k, 0]) + 1) * dt)
        else:
            out[k] = (record[k], balls[k], events[k, :len(evs[k])].copy(), x[k])
    return out


def simulate_many(params: list[RunParams], batch_size: int = DEFAULT_BATCH_SIZE, on_result=None) -> list:
    """Simulate many runs with the batched integrator; results bit-identical to :func:`simulate`.

    Parameters
    ----------
    params : list of RunParams
        The runs. Points of the same :func:`shape_key` are integrated together, ``batch_size`` at a
        time, on all cores (numba threads; ``NUMBA_NUM_THREADS`` limits them).
    batch_size : int
        Points per batch (memory grows with it, see the module notes).
    on_result : callable, optional
        Called as ``on_result(i, result)`` as soon as point ``i`` is done; the returned list then
        holds None for it (so a long list of points needs memory for one batch only).

    Returns
    -------
    list
        For each point, in order, its :class:`xarray.Dataset` or the exception
        :func:`~thermobearing.model.simulate.simulate` would have raised for it
        (:class:`~thermobearing.errors.InputError`, :class:`~thermobearing.errors.DivergenceError`).
    """
    from thermobearing.model.simulate import simulate

    if batch_size < 1:
        raise ValueError(f"batch_size = {batch_size} is not allowed: must be >= 1")
    results: list = [None] * len(params)
    groups: dict[tuple, list[int]] = {}
    for i, p in enumerate(params):
        groups.setdefault(shape_key(p), []).append(i)
    for idx in groups.values():
        for start in range(0, len(idx), batch_size):
            chunk = idx[start:start + batch_size]
            integrated = _integrate_group([params[i] for i in chunk])
            for i, item in zip(chunk, integrated):
                if isinstance(item, Exception) and not isinstance(item, DivergenceError):
                    try:  # setup failed: the one-run path raises exactly what a single run would
                        res = simulate(params[i], progress=False)
                    except Exception as exc:
                        res = exc
                elif isinstance(item, Exception):
                    res = item
                else:
                    try:
                        res = simulate(params[i], progress=False, integrated=item)
                    except Exception as exc:
                        res = exc
                if on_result is not None:
                    on_result(i, res)
                else:
                    results[i] = res
    return results

