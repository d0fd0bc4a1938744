"""Batched (structure-of-arrays) stepping of many runs of Eq. (1) with contact separation (Sec. 4.2.1).

A worker thread steps ``LANES`` runs together, each quantity a row over the lanes of one state array, so
that the compiler turns the loops over lanes into SIMD instructions. The scheme is the single-run engine's
(:mod:`squeal_delay.simulation.engine`): classical RK4 at a fixed step, the delayed displacement by cubic Hermite
interpolation from a ring buffer of the latest steps (power-of-two length, read at ``index & mask``), the
friction floor ``max(k_n x(t - tau), -mu N0 / m)`` and the rectangular pulse held over each step; the runs
equal the engine's bit for bit.

Constant delays only. For a constant delay the delayed times of the step from t_n = n dt are
t_n + dt/2 - tau and t_n + dt - tau, so their positions in the history, n + 1/2 - tau/dt and
n + 1 - tau/dt, have the same fractional part at every step: the Hermite weights are computed once per
run, exactly, and the history index is ``n`` plus a fixed offset (:func:`constant_delay_offsets`).

Lanes run in lockstep on a global step counter g: the ring is indexed by g, a run started at g0 is at
local step n = g - g0, and a run starts only at a window boundary (g a multiple of the statistics
window), so that every lane's windows end together. When a run stops (settled, unbounded, decayed or at
its longest duration) its lane is refilled with the next run of a queue shared by all threads through an
atomic counter (dynamic scheduling), and its ring column zeroed (history before t = 0 is zero). The queue
is grouped by delay (:func:`_queue_order`): while every lane of a batch has the same delay, the history is
read with contiguous loads (1.5x the step rate of per-lane loads in the step loop); otherwise each lane
reads at its own offsets.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from squeal_delay.simulation.kernels import LANES, _fetch_add, constant_delay_offsets, ring_length

__all__ = ["summaries_batched"]


# Rows of a worker's lane state S (one float64 array, row k of lane l at S[k * LANES + l]): one array with
# rows at fixed offsets, so that the compiler can prove the lane loops free of dependences and vectorize them.
_WN2, _TWO_N, _KN, _FLOOR, _AMP, _BOUND = 0, 1, 2, 3, 4, 5


_WM, _WE = 6, 10  # four Hermite weights each: the step's middle and end


_X, _V, _F0, _WMAX, _WMIN, _PEAK, _TFIRST, _TLAST = 14, 15, 16, 17, 18, 19, 20, 21  # _T*: crossings' steps


_LASTMAX, _LASTMIN, _CFIRST, _CLAST = 22, 23, 24, 25


_G0, _MAXSTEPS, _ALIVE, _NCROSS, _NWIN, _NBOUND, _CN, _XM, _XE, _CELL = 26, 27, 28, 29, 30, 31, 32, 33, 34, 35


_X0F, _X1F, _X0L, _X1L = 36, 37, 38, 39  # x before and after the window's first and last upward crossings


_ROWS = 40


@numba.njit(cache=True)
def _assign(lane, cell, g, dt, wn2, two_n, kn, floor, delay, amp, bound, max_steps, S, J, ring):
    """Load ``cell`` into ``lane`` at global step g: its constants into S and J, its state and ring zeroed."""
    L = LANES
    for k in range(_ROWS):
        S[k * L + lane] = 0.0
    S[_WN2 * L + lane] = wn2[cell]
    S[_TWO_N * L + lane] = two_n[cell]
    S[_KN * L + lane] = kn[cell]
    S[_FLOOR * L + lane] = floor[cell]
    S[_AMP * L + lane] = amp[cell]
    S[_BOUND * L + lane] = bound[cell]
    jm, je, je_b, wm, we = constant_delay_offsets(delay[cell], dt)
    for k in range(4):
        S[(_WM + k) * L + lane] = wm[k]
        S[(_WE + k) * L + lane] = we[k]
    J[lane] = jm
    J[L + lane] = je
    J[2 * L + lane] = je_b
    S[_G0 * L + lane] = g
    S[_MAXSTEPS * L + lane] = max_steps[cell]
    S[_ALIVE * L + lane] = 1.0
    S[_NBOUND * L + lane] = -1.0
    S[_CELL * L + lane] = cell
    for k in range(ring.shape[0] // L):
        ring[k * L + lane] = 0.0


@numba.njit(cache=True, inline="always")
def _read_history(gs, mask, S, J, ring):
    """The delayed x at the step's middle and end for every lane, each at its own offsets J (gathered loads)."""
    L = LANES
    for lane in range(L):
        a = (gs + J[lane]) & mask
        b = (a + 1) & mask
        xm = S[_WM * L + lane] * ring[2 * a * L + lane] + S[(_WM + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
        xm = xm + S[(_WM + 2) * L + lane] * ring[2 * b * L + lane]
        S[_XM * L + lane] = xm - S[(_WM + 3) * L + lane] * ring[(2 * b + 1) * L + lane]
        a = (gs + J[L + lane]) & mask
        b = (gs + J[2 * L + lane]) & mask
        xe = S[_WE * L + lane] * ring[2 * a * L + lane] + S[(_WE + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
        xe = xe + S[(_WE + 2) * L + lane] * ring[2 * b * L + lane]
        S[_XE * L + lane] = xe - S[(_WE + 3) * L + lane] * ring[(2 * b + 1) * L + lane]


@numba.njit(cache=True, inline="always")
def _read_history_shared(gs, mask, S, jm, je, jb, ring):
    """The same with every lane at the same offsets (one delay): contiguous loads, which the compiler vectorizes."""
    L = LANES
    for lane in range(L):
        a = (gs + jm) & mask
        b = (a + 1) & mask
        xm = S[_WM * L + lane] * ring[2 * a * L + lane] + S[(_WM + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
        xm = xm + S[(_WM + 2) * L + lane] * ring[2 * b * L + lane]
        S[_XM * L + lane] = xm - S[(_WM + 3) * L + lane] * ring[(2 * b + 1) * L + lane]
        a = (gs + je) & mask
        b = (gs + jb) & mask
        xe = S[_WE * L + lane] * ring[2 * a * L + lane] + S[(_WE + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
        xe = xe + S[(_WE + 2) * L + lane] * ring[2 * b * L + lane]
        S[_XE * L + lane] = xe - S[(_WE + 3) * L + lane] * ring[(2 * b + 1) * L + lane]


@numba.njit(cache=True, inline="always", error_model="numpy")
def _advance(gs, dt, half, sixth, start, width, S):
    """One RK4 step of every lane, with the window's statistics; lanes not alive keep their state."""
    L = LANES
    for lane in range(L):
        alive = S[_ALIVE * L + lane] > 0.0
        wn2 = S[_WN2 * L + lane]
        two_n = S[_TWO_N * L + lane]
        kn = S[_KN * L + lane]
        fl = S[_FLOOR * L + lane]
        n = gs - S[_G0 * L + lane]
        t = n * dt
        fh = kn * S[_XM * L + lane]
        fh = fh if fh > fl else fl
        f1 = kn * S[_XE * L + lane]
        f1 = f1 if f1 > fl else fl
        tp = t + half
        p = S[_AMP * L + lane] if (tp >= start) & (tp < start + width) else 0.0
        xn = S[_X * L + lane]
        vn = S[_V * L + lane]
        f0 = S[_F0 * L + lane]
        k1v = -two_n * vn - wn2 * xn + f0 + p
        x2 = xn + half * vn
        v2 = vn + half * k1v
        k2v = -two_n * v2 - wn2 * x2 + fh + p
        x3 = xn + half * v2
        v3 = vn + half * k2v
        k3v = -two_n * v3 - wn2 * x3 + fh + p
        x4 = xn + dt * v3
        v4 = vn + dt * k3v
        k4v = -two_n * v4 - wn2 * x4 + f1 + p
        xnew = xn + sixth * (vn + 2.0 * v2 + 2.0 * v3 + v4)
        vnew = vn + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        # an upward zero crossing, timed by linear interpolation
        # (its step and the two values are kept; the time is formed at the window's end, off the hot loop)
        cross = alive & (xn < 0.0) & (xnew >= 0.0)
        first = cross & (S[_NCROSS * L + lane] == 0.0)
        S[_TFIRST * L + lane] = n if first else S[_TFIRST * L + lane]
        S[_X0F * L + lane] = xn if first else S[_X0F * L + lane]
        S[_X1F * L + lane] = xnew if first else S[_X1F * L + lane]
        S[_TLAST * L + lane] = n if cross else S[_TLAST * L + lane]
        S[_X0L * L + lane] = xn if cross else S[_X0L * L + lane]
        S[_X1L * L + lane] = xnew if cross else S[_X1L * L + lane]
        S[_NCROSS * L + lane] += 1.0 if cross else 0.0
        xs = xnew if alive else xn
        S[_X * L + lane] = xs
        S[_V * L + lane] = vnew if alive else vn
        S[_F0 * L + lane] = f1 if alive else f0
        wmax = S[_WMAX * L + lane]
        S[_WMAX * L + lane] = xs if xs > wmax else wmax
        wmin = S[_WMIN * L + lane]
        S[_WMIN * L + lane] = xs if xs < wmin else wmin
        ax = abs(xs)
        peak = S[_PEAK * L + lane]
        S[_PEAK * L + lane] = ax if ax > peak else peak
        inside = ax <= S[_BOUND * L + lane]  # also False for NaN
        S[_NBOUND * L + lane] = n + 1.0 if alive & ~inside else S[_NBOUND * L + lane]
        S[_ALIVE * L + lane] = 1.0 if alive & inside & (n + 1.0 < S[_MAXSTEPS * L + lane]) else 0.0


@numba.njit(cache=True, inline="always")
def _store(gs, mask, S, ring):
    """The lanes' new x and v into the ring."""
    L = LANES
    r = (gs + 1) & mask
    for lane in range(L):
        ring[2 * r * L + lane] = S[_X * L + lane]
        ring[(2 * r + 1) * L + lane] = S[_V * L + lane]


@numba.njit(cache=True, error_model="numpy")
def _step_window(g, steps, dt, start, width, mask, S, J, ring, shared):
    """Step every lane ``steps`` times from global step g; lanes not alive are stepped but keep their state.

    Three loops over the lanes per step, each free of dependences between lanes: the delayed values from the
    ring (rows x and v of step k at ring[(2k) L + l] and ring[(2k + 1) L + l]), the RK4 step and the
    statistics, and the new state into the ring. With ``shared`` every lane reads the history at the offsets
    of lane 0 (all lanes at one delay), with contiguous loads.
    """
    L = LANES
    half = 0.5 * dt
    sixth = dt / 6.0
    jm = J[0]
    je = J[L]
    jb = J[2 * L]
    for s in range(steps):
        gs = g + s
        if shared:
            _read_history_shared(gs, mask, S, jm, je, jb, ring)
        else:
            _read_history(gs, mask, S, J, ring)
        _advance(gs, dt, half, sixth, start, width, S)
        _store(gs, mask, S, ring)


@numba.njit(cache=True)
def _finish(lane, status, n, dt, window, S, amps, out):
    """Write the lane's run to its row of out (the layout of simulate_summaries' scalar kernel)."""
    L = LANES
    row = int(S[_CELL * L + lane])
    out[row, 5] = n * dt
    out[row, 0] = status
    if status == 1 or status == 4:
        last_max = S[_LASTMAX * L + lane]
        last_min = S[_LASTMIN * L + lane]
        final = max(last_max, -last_min)
        c_n = S[_CN * L + lane]
        c_first = S[_CFIRST * L + lane]
        c_last = S[_CLAST * L + lane]
        out[row, 1] = final
        out[row, 2] = (c_n - 1) / (c_last - c_first) if c_n >= 2 and c_last > c_first else np.nan
        out[row, 3] = last_max / -last_min if last_min < 0.0 else np.nan
        tb = np.nan
        for i in range(int(S[_NWIN * L + lane])):
            if amps[lane, i] >= 0.9 * final:
                tb = (i + 1) * window * dt
                break
        out[row, 4] = tb
    else:
        out[row, 1] = S[_PEAK * L + lane]
        out[row, 2] = np.nan
        out[row, 3] = np.nan
        out[row, 4] = np.nan


@numba.njit(cache=True)
def _window_end(lane, g, dt, start, width, window, tol, delay, S, amps, out):
    """The statistics of the window just ended at global step g; returns True if the lane's run stopped."""
    status, n_end = _window_status(lane, g, dt, start, width, window, tol, delay, S, amps)
    if status == 0:
        return False
    _finish(lane, status, n_end, dt, window, S, amps, out)
    return True


@numba.njit(cache=True)
def _window_status(lane, g, dt, start, width, window, tol, delay, S, amps):
    """(status, steps run) of the lane at the window's end: status 0 if it goes on."""
    L = LANES
    n = g - int(S[_G0 * L + lane])
    if S[_NBOUND * L + lane] >= 0.0:  # passed the bound inside the window
        return 2, int(S[_NBOUND * L + lane])
    max_steps = int(S[_MAXSTEPS * L + lane])
    if n > max_steps:  # its longest duration ended inside the window: not settled
        return 4, max_steps
    wmax = S[_WMAX * L + lane]
    wmin = S[_WMIN * L + lane]
    k = int(S[_NWIN * L + lane])
    amps[lane, k] = max(wmax, -wmin)
    S[_LASTMAX * L + lane] = wmax
    S[_LASTMIN * L + lane] = wmin
    if S[_NCROSS * L + lane] > 0.0:  # the crossings' times, as the scalar kernel forms them
        t, x0, x1 = S[_TFIRST * L + lane] * dt, S[_X0F * L + lane], S[_X1F * L + lane]
        S[_CFIRST * L + lane] = t + dt * (-x0) / (x1 - x0)
        t, x0, x1 = S[_TLAST * L + lane] * dt, S[_X0L * L + lane], S[_X1L * L + lane]
        S[_CLAST * L + lane] = t + dt * (-x0) / (x1 - x0)
    S[_CN * L + lane] = S[_NCROSS * L + lane]
    k += 1
    S[_NWIN * L + lane] = k
    S[_WMAX * L + lane] = 0.0
    S[_WMIN * L + lane] = 0.0
    S[_NCROSS * L + lane] = 0.0
    if n * dt > start + width + 2.0 * delay[int(S[_CELL * L + lane])] and k >= 5:
        a4, a3, a2, a1 = amps[lane, k - 1], amps[lane, k - 2], amps[lane, k - 3], amps[lane, k - 4]
        if a4 < 1e-9 * S[_PEAK * L + lane]:
            return 3, n
        if a4 > 0.0 and abs(a4 - a3) <= tol * a4 and abs(a3 - a2) <= tol * a4 and abs(a2 - a1) <= tol * a4:
            return 1, n
    if n == max_steps:
        return 4, n
    return 0, n


@numba.njit(cache=True)
def _one_delay(used, J):
    """Whether every lane in use reads the history at the same offsets; if so they are moved to lane 0's place
    in J (lanes not in use take them too, harmlessly: they are not alive)."""
    L = LANES
    first = -1
    for lane in range(L):
        if used[lane]:
            if first < 0:
                first = lane
            elif J[lane] != J[first] or J[L + lane] != J[L + first] or J[2 * L + lane] != J[2 * L + first]:
                return False
    if first < 0:
        return False
    for lane in range(L):
        J[lane] = J[first]
        J[L + lane] = J[L + first]
        J[2 * L + lane] = J[2 * L + first]
    return True


@numba.njit(cache=True, nogil=True)
def _worker(
    order,
    counter,
    max_steps,
    dt,
    wn2,
    two_n,
    kn,
    floor,
    delay,
    amp,
    start,
    width,
    window,
    bound,
    tol,
    ring_rows,
    max_windows,
    out,
    stats,
):
    """One thread's share: LANES runs at a time from the shared queue ``order`` (next index at counter[0]) until
    it is empty. Adds to ``stats`` [windows stepped, windows with one delay in all lanes, lane-steps of runs]."""
    L = LANES
    S = np.zeros(_ROWS * L)
    J = np.zeros(3 * L, dtype=np.int64)
    ring = np.zeros(2 * ring_rows * L)
    amps = np.zeros((L, max_windows))
    mask = ring_rows - 1
    used = np.zeros(L, dtype=np.bool_)
    total = order.shape[0]
    g = np.int64(0)
    for lane in range(L):
        i = _fetch_add(counter, 1)
        if i < total:
            _assign(lane, order[i], g, dt, wn2, two_n, kn, floor, delay, amp, bound, max_steps, S, J, ring)
            used[lane] = True
    while used.any():
        shared = _one_delay(used, J)
        _step_window(g, window, dt, start, width, mask, S, J, ring, shared)
        stats[0] += 1
        stats[1] += 1 if shared else 0
        stats[2] += used.sum() * window
        g += window
        for lane in range(L):
            if used[lane] and _window_end(lane, g, dt, start, width, window, tol, delay, S, amps, out):
                used[lane] = False
                S[_ALIVE * L + lane] = 0.0
                i = _fetch_add(counter, 1)
                if i < total:
                    _assign(lane, order[i], g, dt, wn2, two_n, kn, floor, delay, amp, bound, max_steps, S, J, ring)
                    used[lane] = True


def _queue_order(cost, delay):
    """The order in which the runs are taken: grouped by delay, so that a batch's lanes mostly share one delay
    and read the history with contiguous loads, the groups by total cost and each group's runs by cost, largest
    first, so that the last runs taken are short."""
    groups, group_of = np.unique(delay, return_inverse=True)
    total = np.bincount(group_of, weights=cost, minlength=len(groups))
    rank = np.empty(len(groups), dtype=np.int64)
    rank[np.argsort(-total, kind="stable")] = np.arange(len(groups))
    return np.lexsort((-cost, rank[group_of]))


def summaries_batched(
    max_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, window, bound, tol, out, stats=None
):
    """Fill ``out`` (rows of status, amplitude, frequency, asymmetry, t_bounded, t_end) like the scalar kernel of
    :func:`squeal_delay.simulation.simulate.simulate_summaries`, for the runs with ``max_steps > 0``
    (order: _queue_order).

    ``stats``, if given (a dict), receives per thread the windows stepped, those with one delay in every lane,
    and the lane utilisation (lane-steps of runs over lane-steps stepped)."""
    todo = np.nonzero(max_steps > 0)[0]
    if len(todo) == 0:
        return
    order = _queue_order(max_steps[todo], delay[todo])
    order = todo[order].astype(np.int64)
    ring = ring_length(float(np.max(delay[todo])) / dt)
    max_windows = int(np.max(max_steps[todo])) // window + 2
    counter = np.zeros(1, dtype=np.int64)
    workers = max(1, min(numba.get_num_threads(), (len(order) + LANES - 1) // LANES))
    counts = np.zeros((workers, 3), dtype=np.int64)
    _in_threads(
        _worker,
        [
            (
                order,
                counter,
                max_steps,
                dt,
                wn2,
                two_n,
                kn,
                floor,
                delay,
                amp,
                start,
                width,
                window,
                bound,
                tol,
                ring,
                max_windows,
                out,
                counts[w],
            )
            for w in range(workers)
        ],
    )
    if stats is not None:
        stats["windows"] = counts[:, 0].tolist()
        stats["windows_one_delay"] = counts[:, 1].tolist()
        stats["lane_use"] = (counts[:, 2] / np.maximum(counts[:, 0] * window * LANES, 1)).tolist()


@numba.njit(cache=True, inline="always")
def _pulse_shape(t, start, width, shape):
    """The pulse's shape at t: 1 inside a rectangular pulse, the smooth bump's value, else 0 (amplitude 1)."""
    if shape == 0:
        return 1.0 if (t >= start and t < start + width) else 0.0
    u = 2.0 * (t - start) / width - 1.0
    if u <= -1.0 or u >= 1.0:
        return 0.0
    return math.exp(1.0 - 1.0 / (1.0 - u * u))


@numba.njit(cache=True, error_model="numpy", nogil=True)
def _ensemble_block(first, n_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, shape, ring_rows, x_out):
    """Runs first .. first + LANES - 1 (those that exist) stepped together from rest; fills their rows of x_out."""
    L = LANES
    count = x_out.shape[0]
    S = np.zeros(_ROWS * L)
    J = np.zeros(3 * L, dtype=np.int64)
    ring = np.zeros(2 * ring_rows * L)
    mask = ring_rows - 1
    rows = np.zeros(L, dtype=np.int64)
    for lane in range(L):
        cell = min(first + lane, count - 1)  # spare lanes repeat the last run; only real lanes are written
        rows[lane] = cell
        S[_WN2 * L + lane] = wn2[cell]
        S[_TWO_N * L + lane] = two_n[cell]
        S[_KN * L + lane] = kn[cell]
        S[_FLOOR * L + lane] = floor[cell]
        S[_AMP * L + lane] = amp[cell]
        jm, je, je_b, wm, we = constant_delay_offsets(delay[cell], dt)
        for k in range(4):
            S[(_WM + k) * L + lane] = wm[k]
            S[(_WE + k) * L + lane] = we[k]
        J[lane] = jm
        J[L + lane] = je
        J[2 * L + lane] = je_b
    used = min(L, count - first)
    for lane in range(used):
        x_out[rows[lane], 0] = 0.0
    half = 0.5 * dt
    sixth = dt / 6.0
    for n in range(n_steps):
        t = n * dt
        if shape == 0:  # a rectangular pulse is held at its value at the step's middle (the engine's rule)
            q0 = _pulse_shape(t + half, start, width, 0)
            qh = q0
            q1 = q0
        else:
            q0 = _pulse_shape(t, start, width, 1)
            qh = _pulse_shape(t + half, start, width, 1)
            q1 = _pulse_shape(t + dt, start, width, 1)
        for lane in range(L):
            a = (n + J[lane]) & mask
            b = (a + 1) & mask
            xm = S[_WM * L + lane] * ring[2 * a * L + lane] + S[(_WM + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
            xm = xm + S[(_WM + 2) * L + lane] * ring[2 * b * L + lane]
            S[_XM * L + lane] = xm - S[(_WM + 3) * L + lane] * ring[(2 * b + 1) * L + lane]
            a = (n + J[L + lane]) & mask
            b = (n + J[2 * L + lane]) & mask
            xe = S[_WE * L + lane] * ring[2 * a * L + lane] + S[(_WE + 1) * L + lane] * ring[(2 * a + 1) * L + lane]
            xe = xe + S[(_WE + 2) * L + lane] * ring[2 * b * L + lane]
            S[_XE * L + lane] = xe - S[(_WE + 3) * L + lane] * ring[(2 * b + 1) * L + lane]
        for lane in range(L):
            wn2_l = S[_WN2 * L + lane]
            two_n_l = S[_TWO_N * L + lane]
            kn_l = S[_KN * L + lane]
            fl = S[_FLOOR * L + lane]
            am = S[_AMP * L + lane]
            if shape == 0:
                p0 = am if q0 > 0.0 else 0.0
                ph = p0
                p1 = p0
            else:
                p0 = am * q0
                ph = am * qh
                p1 = am * q1
            fh = kn_l * S[_XM * L + lane]
            fh = fh if fh > fl else fl
            f1 = kn_l * S[_XE * L + lane]
            f1 = f1 if f1 > fl else fl
            xn = S[_X * L + lane]
            vn = S[_V * L + lane]
            f0 = S[_F0 * L + lane]
            k1v = -two_n_l * vn - wn2_l * xn + f0 + p0
            x2 = xn + half * vn
            v2 = vn + half * k1v
            k2v = -two_n_l * v2 - wn2_l * x2 + fh + ph
            x3 = xn + half * v2
            v3 = vn + half * k2v
            k3v = -two_n_l * v3 - wn2_l * x3 + fh + ph
            x4 = xn + dt * v3
            v4 = vn + dt * k3v
            k4v = -two_n_l * v4 - wn2_l * x4 + f1 + p1
            S[_X * L + lane] = xn + sixth * (vn + 2.0 * v2 + 2.0 * v3 + v4)
            S[_V * L + lane] = vn + sixth * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
            S[_F0 * L + lane] = f1
        r = (n + 1) & mask
        for lane in range(L):
            ring[2 * r * L + lane] = S[_X * L + lane]
            ring[(2 * r + 1) * L + lane] = S[_V * L + lane]
        for lane in range(used):
            x_out[rows[lane], n + 1] = S[_X * L + lane]


@numba.njit(cache=True, nogil=True)
def _ensemble_blocks(first, stop, n_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, shape, ring, x_out):
    """The blocks of LANES runs from run ``first`` up to ``stop``, one after the other."""
    for k in range(first, min(stop, x_out.shape[0]), LANES):
        _ensemble_block(k, n_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, shape, ring, x_out)


def _in_threads(kernel, calls):
    """Run ``kernel(*args)`` for each args of ``calls``, each in its own thread (the kernels release the GIL);
    the first exception, if any, is raised."""
    if len(calls) == 1:
        kernel(*calls[0])
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=len(calls)) as pool:
        for future in [pool.submit(kernel, *args) for args in calls]:
            future.result()


def ensemble_batched(n_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, shape, x_out):
    """Fill x_out (runs x (n_steps + 1)) with the displacements of runs from rest with constant delays and
    Hermite history, LANES runs at a time per thread; equal bit for bit to the single-run engine's runs."""
    if x_out.shape[0] == 0:
        return
    ring = ring_length(float(np.max(delay)) / dt)
    blocks = (x_out.shape[0] + LANES - 1) // LANES
    workers = max(1, min(numba.get_num_threads(), blocks))
    bounds = [w * blocks // workers * LANES for w in range(workers + 1)]
    _in_threads(
        _ensemble_blocks,
        [
            (bounds[w], bounds[w + 1], n_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, shape, ring, x_out)
            for w in range(workers)
        ],
    )
