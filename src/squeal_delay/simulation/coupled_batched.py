"""Batched stepping of many contact-separation runs of a model of n degrees of freedom: the kernel of the coupled
propensity maps (:mod:`squeal_delay.simulation.coupled_maps`), statistics only.

A worker thread steps ``LANES`` runs (cells) together, each quantity a row over the lanes of one state array (row k
of lane l at ``S[k * LANES + l]``, the rows at offsets fixed by the model's size, :func:`_layout`); each lane
holds its own matrices, contacts and delay. Up to 12 degrees of freedom and 4 contacts the worker is generated
(:mod:`squeal_delay.simulation.coupled_lanes`): a lane's step as straight-line code, whose loop over the lanes the
compiler turns into SIMD instructions; past them the loop worker here runs (its loop over the lanes holds loops over
arrays in memory, and is not vectorized). The scheme is the single-run engine's
(:mod:`squeal_delay.simulation.coupled_engine`) with RK4 and cubic Hermite history, in the same order of operations,
so that a lane's run equals ``coupled_simulate``'s bit for bit (a stage's zero may differ in sign; no value does): a
constant delay read at fixed offsets with fixed weights
(:func:`squeal_delay.simulation.coupled_engine.fixed_reads`), the first stage taken from the previous step's end,
the rectangular force pulse held at its mid-step value. The history is a ring buffer of the latest steps
(power-of-two length), indexed by the global step; a lane's step n reads ring row ``g + offset``, the same row for
every lane of one delay, so while every lane of a batch has one delay the reads are contiguous loads. The queue is
grouped by delay for that (as the one-mode kernel's).

Scheduling as the one-mode batched kernel's (:mod:`squeal_delay.simulation.batched`): runs start at window
boundaries; a lane whose run stops (settled, unbounded, decayed, or at its longest duration) takes the next run of a
queue shared by all threads through an atomic counter, costliest first, so that the last runs taken are short and no
thread idles long.

Per run, over windows of ``window`` steps: each degree of freedom's peak |x|, its upward crossings of the previous
window's mid level (linear interpolation between steps) and the steps each contact spends open (its normal
displacement below -N0/kappa at a step's end). A run is bounded when the largest peak of four successive windows
agree within ``tol`` (after the pulse and two delays), unbounded once any |x| passes its bound, decayed when the
level falls below 1e-9 of its peak; status codes as :data:`squeal_delay.simulation.simulate.STATUS`.
"""

from __future__ import annotations

import numba
import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.simulation.batched import _in_threads, _queue_order
from squeal_delay.simulation.coupled import TABLEAUX
from squeal_delay.simulation.coupled_engine import MAX_SPECIALIZED_DOF, fixed_reads
from squeal_delay.simulation.coupled_lanes import _STAGES, _layout, lane_worker
from squeal_delay.simulation.kernels import LANES, _fetch_add, ring_length

__all__ = ["OUT_COLUMNS", "coupled_summaries_batched"]

#: The columns of ``out``: status code, pitch (Hz) of the degree of freedom with the largest last-window peak, the
#: end of the first window reaching 90% of the final peak (s), the simulated time (s).
OUT_COLUMNS = ("status", "freq_hz", "t_bounded_s", "t_end_s", "peak_m")


# the per-lane integers: rows of I (row k of lane l at I[k * LANES + l])
_OFF = 0  # five rows: the history offsets of the stages and the step's end
_MAXS, _CELL, _NWIN = 5, 6, 7
_IROWS = 8


@numba.njit(cache=True)
def _assign(lane, cell, g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor,
            delay, amp, bound, max_steps, S, I, ring):  # fmt: skip
    """Load ``cell`` into ``lane`` at global step g: its constants, zero state and statistics, a zeroed ring."""
    L = LANES
    n = cm.shape[1]
    nc = normals.shape[1]
    (r_cm, r_km, r_dm, r_b, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, _, r_w, _, _, r_amp,
     r_bound, _, _, _, r_nr, r_dd, r_is, r_uf, _, _, rows, r_g0, r_nb) = _layout(n, nc)  # fmt: skip
    for k in range(rows):
        S[k * L + lane] = 0.0
    for i in range(n):
        S[(r_b + i) * L + lane] = bvec[cell, i]
        for j in range(n):
            S[(r_cm + i * n + j) * L + lane] = cm[cell, i, j]
            S[(r_km + i * n + j) * L + lane] = km[cell, i, j]
            S[(r_dm + i * n + j) * L + lane] = dm[cell, i, j]
    for c in range(nc):
        S[(r_uf + c) * L + lane] = u_floor[cell, c]
        for j in range(n):
            S[(r_nr + c * n + j) * L + lane] = normals[cell, c, j]
            S[(r_dd + c * n + j) * L + lane] = delayed_dir[cell, c, j]
            S[(r_is + c * n + j) * L + lane] = instant_dir[cell, c, j] - spring_dir[cell, c, j]
    offsets, weights = fixed_reads(delay[cell], dt, rk_c, 0)
    for st in range(_STAGES + 1):
        I[(_OFF + st) * L + lane] = offsets[st]
        for k in range(4):
            S[(r_w + 4 * st + k) * L + lane] = weights[st, k]
    S[r_amp * L + lane] = amp[cell]
    S[r_bound * L + lane] = bound[cell]
    S[r_g0 * L + lane] = g
    S[r_nb * L + lane] = -1.0
    I[_MAXS * L + lane] = max_steps[cell]
    I[_CELL * L + lane] = cell
    I[_NWIN * L + lane] = 0
    for k in range(ring.shape[0] // L):
        ring[k * L + lane] = 0.0


@numba.njit(cache=True)
def _clear(lane, n, nc, S, I):
    """Empty ``lane`` (no run left for it): zero constants and state, so that stepping it changes nothing."""
    L = LANES
    layout = _layout(n, nc)
    for k in range(layout[39]):
        S[k * L + lane] = 0.0
    S[layout[29] * L + lane] = np.inf  # its bound
    S[layout[41] * L + lane] = -1.0


@numba.njit(cache=True)
def _window_end(lane, g, n, nc, dt, start, width, window, tol, delay, amps, S, I, out, out_amp, out_open):
    """The lane's statistics at the window ending at global step g; True (and its row written) if the run stops."""
    L = LANES
    (_, _, _, _, _, _, _, _, _, _, _, _, _, _, r_wmax, r_wmin, r_peakd, r_nc, r_cf, r_cl, r_level, r_lmax, r_lnc,
     r_lcf, r_lcl, _, _, _, _, _, r_peak, _, _, _, _, _, _, r_open, r_lopen, _, r_g0,
     r_nb) = _layout(n, nc)  # fmt: skip
    cell = I[_CELL * L + lane]
    steps = g - int(S[r_g0 * L + lane])
    status = 0
    if S[r_nb * L + lane] >= 0.0:
        status = 2
        steps = int(S[r_nb * L + lane])
    else:
        level = 0.0
        for i in range(n):
            wmax = S[(r_wmax + i) * L + lane]
            wmin = S[(r_wmin + i) * L + lane]
            S[(r_lmax + i) * L + lane] = max(wmax, -wmin)
            level = max(level, max(wmax, -wmin))
            S[(r_lnc + i) * L + lane] = S[(r_nc + i) * L + lane]
            S[(r_level + i) * L + lane] = 0.5 * (wmax + wmin)
            S[(r_lcf + i) * L + lane] = S[(r_cf + i) * L + lane]
            S[(r_lcl + i) * L + lane] = S[(r_cl + i) * L + lane]
            S[(r_wmax + i) * L + lane] = 0.0
            S[(r_wmin + i) * L + lane] = 0.0
            S[(r_nc + i) * L + lane] = 0.0
        for c in range(nc):
            S[(r_lopen + c) * L + lane] = S[(r_open + c) * L + lane]
            S[(r_open + c) * L + lane] = 0.0
        k = I[_NWIN * L + lane]
        amps[lane, k] = level
        k += 1
        I[_NWIN * L + lane] = k
        if steps * dt > start + width + 2.0 * delay[cell] and k >= 5:
            a4, a3, a2, a1 = amps[lane, k - 1], amps[lane, k - 2], amps[lane, k - 3], amps[lane, k - 4]
            if a4 < 1e-9 * S[r_peak * L + lane]:
                status = 3
            elif a4 > 0.0 and abs(a4 - a3) <= tol * a4 and abs(a3 - a2) <= tol * a4 and abs(a2 - a1) <= tol * a4:
                status = 1
        if status == 0 and steps >= I[_MAXS * L + lane]:
            status = 4
    if status == 0:
        return False
    out[cell, 0] = status
    out[cell, 3] = steps * dt
    out[cell, 4] = S[r_peak * L + lane]
    out[cell, 1] = np.nan
    out[cell, 2] = np.nan
    if status != 2:
        final = 0.0
        top = 0
        for i in range(n):
            out_amp[cell, i] = S[(r_lmax + i) * L + lane]
            if S[(r_lmax + i) * L + lane] > final:
                final = S[(r_lmax + i) * L + lane]
                top = i
        count = S[(r_lnc + top) * L + lane]
        first = S[(r_lcf + top) * L + lane]
        last = S[(r_lcl + top) * L + lane]
        if count >= 2 and last > first:
            out[cell, 1] = (count - 1) / (last - first)
        for w in range(I[_NWIN * L + lane]):
            if amps[lane, w] >= 0.9 * final:
                out[cell, 2] = (w + 1) * window * dt
                break
        for c in range(nc):
            out_open[cell, c] = S[(r_lopen + c) * L + lane] / window
    else:
        for i in range(n):
            out_amp[cell, i] = S[(r_peakd + i) * L + lane]
        for c in range(nc):
            out_open[cell, c] = np.nan
    return True


@numba.njit(cache=True)
def _one_delay(used, I):
    """Whether every lane in use reads the history at the same offsets; if so lane 0's place holds them (lanes not
    in use take them too, harmlessly: they are empty)."""
    L = LANES
    first = -1
    for lane in range(L):
        if used[lane]:
            if first < 0:
                first = lane
            else:
                for st in range(_STAGES + 1):
                    if I[(_OFF + st) * L + lane] != I[(_OFF + st) * L + first]:
                        return False
    if first < 0:
        return False
    for lane in range(L):
        for st in range(_STAGES + 1):
            I[(_OFF + st) * L + lane] = I[(_OFF + st) * L + first]
    return True


#: The most contacts with kernels of their own (with the degrees of freedom, loops of fixed length: see below).
MAX_SPECIALIZED_CONTACTS = 4


def _make_worker(dof: int, contacts: int):
    """The worker for models of ``dof`` degrees of freedom and ``contacts`` contacts (0, -1: any), compiled once and
    cached. With both fixed, every loop inside a lane's step has a fixed length, the compiler unrolls them, and the
    loop over the lanes, the innermost left, is vectorized (one loop over the lanes holds the whole step: a loop
    over the lanes with a small body is unrolled instead, into scalar code)."""
    DOF = dof
    NC = contacts

    @numba.njit(cache=True, nogil=True, error_model="numpy")
    def worker(order, counter, max_steps, dt, rk_a, rk_b, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
               spring_dir, u_floor, delay, amp, start, width, window, bound, tol, ring_rows, max_windows, out,
               out_amp, out_open, stats):  # fmt: skip
        """One thread's share of the queue ``order`` (next index at counter[0]); adds to ``stats`` the windows
        stepped, those with one delay in every lane, and the lane-steps of runs."""
        L = LANES
        n = DOF if DOF > 0 else cm.shape[1]
        nc = NC if DOF > 0 else normals.shape[1]
        (r_cm, r_km, r_dm, r_b, r_x, r_v, r_ae, r_xs, r_vs, r_xd, r_acc, r_xp, r_kx, r_kv, r_wmax, r_wmin, r_peakd,
         r_nc, r_cf, r_cl, r_level, _, _, _, _, r_w, r_p, r_pl, r_amp, r_bound, r_peak, r_u, r_ud, r_nr, r_dd, r_is,
         r_uf, r_open, _, rows, r_g0, r_nb) = _layout(n, nc)  # fmt: skip
        S = np.zeros(rows * L)
        I = np.zeros(_IROWS * L, dtype=np.int64)
        two_n = 2 * n
        ring = np.zeros(ring_rows * two_n * L)  # row (k, x_i) at (k 2n + i) L, (k, v_i) at (k 2n + n + i) L
        amps = np.zeros((L, max_windows))
        mask = ring_rows - 1
        # the stage weights dt a_sr over all four r (zeros past the stage: adding 0 w changes no finite value)
        A = np.zeros((_STAGES + 1, _STAGES))
        for s in range(1, _STAGES):
            for r in range(s):
                A[s, r] = dt * rk_a[s, r]
        for r in range(_STAGES):
            A[_STAGES, r] = dt * rk_b[r]
        used = np.zeros(L, dtype=np.bool_)
        total = order.shape[0]
        g = np.int64(0)
        for lane in range(L):
            q = _fetch_add(counter, 1)
            if q < total:
                _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                        spring_dir, u_floor, delay, amp, bound, max_steps, S, I, ring)  # fmt: skip
                used[lane] = True
        half = 0.5 * dt
        while used.any():
            shared = _one_delay(used, I)
            for sw in range(window):
                gs = g + sw
                r1 = (gs + 1) & mask
                for lane in range(L):  # the whole step of each lane
                    step = gs - S[r_g0 * L + lane]
                    tm = step * dt + half
                    p = S[r_amp * L + lane] if (tm >= start) & (tm < start + width) else 0.0
                    # the first stage: the previous step's end, with this step's pulse
                    dp = p - S[r_pl * L + lane]
                    for i in range(n):
                        S[(r_kv + i) * L + lane] = S[(r_ae + i) * L + lane] + S[(r_b + i) * L + lane] * dp
                        S[(r_kx + i) * L + lane] = S[(r_v + i) * L + lane]
                    for s in range(1, _STAGES + 1):
                        for i in range(n):
                            sx = S[(r_x + i) * L + lane]
                            sv = S[(r_v + i) * L + lane]
                            for r in range(_STAGES):
                                sx += A[s, r] * S[(r_kx + r * n + i) * L + lane]
                                sv += A[s, r] * S[(r_kv + r * n + i) * L + lane]
                            S[(r_xs + i) * L + lane] = sx
                            S[(r_vs + i) * L + lane] = sv
                            if s < _STAGES:
                                S[(r_kx + s * n + i) * L + lane] = sv
                            else:  # the step's end
                                S[(r_xp + i) * L + lane] = S[(r_x + i) * L + lane]
                                S[(r_x + i) * L + lane] = sx
                                S[(r_v + i) * L + lane] = sv
                        # the delayed displacement: ring row g + offset (before a lane's t = 0 its ring holds the
                        # zeros it was given: the history x0 = 0)
                        xd = r_xd + (s - 1) * n
                        jj = gs + I[(_OFF + s) * L + lane]
                        a0 = (jj & mask) * two_n
                        a1 = ((jj + 1) & mask) * two_n
                        wr = r_w + 4 * s
                        w0 = S[wr * L + lane]
                        w1 = S[(wr + 1) * L + lane]
                        w2 = S[(wr + 2) * L + lane]
                        w3 = S[(wr + 3) * L + lane]
                        for i in range(n):
                            S[(xd + i) * L + lane] = w0 * ring[(a0 + i) * L + lane] + w1 * ring[(a1 + i) * L + lane] + (
                                w2 * ring[(a0 + n + i) * L + lane] + w3 * ring[(a1 + n + i) * L + lane])  # fmt: skip
                        # x'': the linear model, then each contact's correction as the engine adds them (delayed,
                        # then instant), a closed contact adding zero
                        for i in range(n):
                            acc = S[(r_b + i) * L + lane] * p
                            for j in range(n):
                                acc += S[(r_dm + i * n + j) * L + lane] * S[(xd + j) * L + lane] - S[
                                    (r_km + i * n + j) * L + lane] * S[(r_xs + j) * L + lane] - (S[
                                    (r_cm + i * n + j) * L + lane] * S[(r_vs + j) * L + lane])  # fmt: skip
                            S[(r_acc + i) * L + lane] = acc
                        for c in range(nc):
                            u = 0.0
                            ud = 0.0
                            for j in range(n):
                                nrm = S[(r_nr + c * n + j) * L + lane]
                                u += nrm * S[(r_xs + j) * L + lane]
                                ud += nrm * S[(xd + j) * L + lane]
                            gap_d = S[(r_uf + c) * L + lane] - ud
                            gap = S[(r_uf + c) * L + lane] - u
                            gd = gap_d if gap_d > 0.0 else 0.0
                            gi = gap if gap > 0.0 else 0.0
                            for i in range(n):
                                S[(r_acc + i) * L + lane] += S[(r_dd + c * n + i) * L + lane] * gd
                                S[(r_acc + i) * L + lane] += S[(r_is + c * n + i) * L + lane] * gi
                            if s == _STAGES:
                                S[(r_open + c) * L + lane] += 1.0 if gap > 0.0 else 0.0
                        for i in range(n):
                            if s < _STAGES:
                                S[(r_kv + s * n + i) * L + lane] = S[(r_acc + i) * L + lane]
                            else:
                                S[(r_ae + i) * L + lane] = S[(r_acc + i) * L + lane]
                    S[r_pl * L + lane] = p
                    # the statistics of the new step
                    nb = S[r_nb * L + lane]
                    live = nb < 0.0  # the peaks up to the step that passes the bound
                    passed = False
                    for i in range(n):
                        xi = S[(r_x + i) * L + lane]
                        xp = S[(r_xp + i) * L + lane]
                        wmax = S[(r_wmax + i) * L + lane]
                        S[(r_wmax + i) * L + lane] = xi if xi > wmax else wmax
                        wmin = S[(r_wmin + i) * L + lane]
                        S[(r_wmin + i) * L + lane] = xi if xi < wmin else wmin
                        ax = abs(xi)
                        pd = S[(r_peakd + i) * L + lane]
                        S[(r_peakd + i) * L + lane] = ax if live & (ax > pd) else pd
                        pk = S[r_peak * L + lane]
                        S[r_peak * L + lane] = ax if live & (ax > pk) else pk
                        passed = passed | (ax > S[r_bound * L + lane])
                        lv = S[(r_level + i) * L + lane]
                        up = (xp < lv) & (xi >= lv)
                        tc = step * dt + dt * (lv - xp) / (xi - xp)
                        count = S[(r_nc + i) * L + lane]
                        S[(r_cf + i) * L + lane] = tc if up & (count == 0.0) else S[(r_cf + i) * L + lane]
                        S[(r_cl + i) * L + lane] = tc if up else S[(r_cl + i) * L + lane]
                        S[(r_nc + i) * L + lane] = count + 1.0 if up else count
                    S[r_nb * L + lane] = step + 1.0 if live & passed else nb
                for i in range(n):  # the new state into the ring
                    for lane in range(L):
                        ring[(r1 * two_n + i) * L + lane] = S[(r_x + i) * L + lane]
                        ring[(r1 * two_n + n + i) * L + lane] = S[(r_v + i) * L + lane]
            stats[0] += 1
            stats[1] += 1 if shared else 0
            stats[2] += used.sum() * window
            g += window
            for lane in range(L):
                if used[lane] and _window_end(lane, g, n, nc, dt, start, width, window, tol, delay, amps, S, I, out,
                                              out_amp, out_open):  # fmt: skip
                    used[lane] = False
                    q = _fetch_add(counter, 1)
                    if q < total:
                        _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                                spring_dir, u_floor, delay, amp, bound, max_steps, S, I, ring)  # fmt: skip
                        used[lane] = True
                    else:
                        _clear(lane, n, nc, S, I)

    return worker


_WORKERS: dict = {}


def _worker_for(dof: int, contacts: int, kernel: str = "generated"):
    """The worker for a model size: the generated one (:mod:`squeal_delay.simulation.coupled_lanes`) up to
    :data:`MAX_SPECIALIZED_DOF` degrees of freedom and :data:`MAX_SPECIALIZED_CONTACTS` contacts, else (or with
    ``kernel="loops"``) the loop worker, specialized as far as those limits too."""
    if kernel not in ("generated", "loops"):
        raise InputError(f"kernel must be generated or loops, got {kernel!r}", parameter="kernel")
    small = dof <= MAX_SPECIALIZED_DOF and contacts <= MAX_SPECIALIZED_CONTACTS
    if kernel == "generated" and small:
        return lane_worker(dof, contacts)
    key = (dof, contacts) if small else (0, -1)
    if key not in _WORKERS:
        _WORKERS[key] = _make_worker(*key)
    return _WORKERS[key]


def coupled_summaries_batched(runs: dict, dt: float, start: float, width: float, window: int, tol: float,
                              threads: int | None = None, stats: dict | None = None,
                              kernel: str = "generated"):  # fmt: skip
    """Step the runs of ``runs`` and return ``(out, amplitude, open)``.

    ``runs`` holds arrays per run: ``max_steps`` (rounded up to whole windows; 0 = skip), ``delay_s``, ``amp`` (the
    pulse, N, acting through its row of M^-1 in ``bvec``), ``bound_m``, the per-mass matrices ``cm``, ``km``, ``dm``
    (runs, n, n), ``bvec`` (runs, n), the contacts' rows ``normals``, ``delayed_dir``, ``instant_dir``,
    ``spring_dir`` (runs, contacts, n) and ``u_floor`` (runs, contacts), as
    :func:`squeal_delay.simulation.coupled.contact_rows` gives them.

    ``out`` has the columns :data:`OUT_COLUMNS`; ``amplitude`` each degree of freedom's peak |x| over the last
    window (over the run for an unbounded one; runs, n; m); ``open`` each contact's open share of the last window
    (runs, contacts). Rows not simulated are status 0 and NaN. ``stats``, if given, receives the lane utilisation
    per thread (lane-steps of runs over lane-steps stepped). ``kernel``: ``generated`` (the default, the generated
    worker where the model's size has one) or ``loops`` (the loop worker, its reference)."""
    rk_a, rk_b, rk_c = TABLEAUX["rk4"]
    max_steps = np.asarray(runs["max_steps"], dtype=np.int64)
    max_steps = np.ascontiguousarray(-(-max_steps // window) * window)  # whole windows: runs stop at their ends
    cells, n = runs["bvec"].shape
    contacts = runs["normals"].shape[1]
    out = np.full((cells, len(OUT_COLUMNS)), np.nan)
    out[:, 0] = 0.0
    amplitude = np.full((cells, n), np.nan)
    open_share = np.full((cells, contacts), np.nan)
    delay = np.ascontiguousarray(runs["delay_s"], dtype=float)
    todo = np.flatnonzero(max_steps > 0)
    if len(todo) == 0:
        return out, amplitude, open_share
    order = todo[_queue_order(max_steps[todo], delay[todo])].astype(np.int64)
    ring = ring_length(float(np.max(delay[todo])) / dt)
    max_windows = int(np.max(max_steps[todo])) // window + 2
    counter = np.zeros(1, dtype=np.int64)
    threads = threads or numba.get_num_threads()
    workers = max(1, min(threads, (len(order) + LANES - 1) // LANES))
    counts = np.zeros((workers, 3), dtype=np.int64)
    arrays = [np.ascontiguousarray(runs[k], dtype=float) for k in ("cm", "km", "dm", "bvec", "normals",
              "delayed_dir", "instant_dir", "spring_dir", "u_floor")]  # fmt: skip
    amp = np.ascontiguousarray(runs["amp"], dtype=float)
    bound = np.ascontiguousarray(runs["bound_m"], dtype=float)
    worker = _worker_for(n, contacts, kernel)
    _in_threads(
        worker,
        [
            (
                order,
                counter,
                max_steps,
                float(dt),
                rk_a,
                rk_b,
                rk_c,
                *arrays,
                delay,
                amp,
                float(start),
                float(width),
                int(window),
                bound,
                float(tol),
                ring,
                max_windows,
                out,
                amplitude,
                open_share,
                counts[w],
            )
            for w in range(workers)
        ],  # fmt: skip
    )
    if stats is not None:
        stats["windows"] = counts[:, 0].tolist()
        stats["windows_one_delay"] = counts[:, 1].tolist()
        stats["lane_use"] = (counts[:, 2] / np.maximum(counts[:, 0] * window * LANES, 1)).tolist()
    return out, amplitude, open_share
