"""Batched stepping of many contact-separation runs of a model of n degrees of freedom: the kernel of the coupled
propensity maps (:mod:`squeal_delay.simulation.coupled_maps`), statistics only.

A worker thread steps ``LANES`` runs (cells) together, every quantity an array whose last axis is the lane, so that
the compiler turns the loops over lanes into SIMD instructions; each lane holds its own matrices, contacts and
delay. The scheme is the single-run engine's (:mod:`squeal_delay.simulation.coupled_engine`) with RK4 and cubic
Hermite history, in the same order of operations, so that a lane's run equals ``coupled_simulate``'s bit for bit
(a stage's zero may differ in sign; no value does): a constant delay read at fixed offsets with fixed weights
(:func:`squeal_delay.simulation.coupled_engine.fixed_reads`), the first stage taken from the previous step's end,
the rectangular force pulse held at its mid-step value. The history is a ring buffer of the latest steps
(power-of-two length), indexed by the global step.

Scheduling as the one-mode batched kernel's (:mod:`squeal_delay.simulation.batched`): runs start at window
boundaries; a lane whose run stops (settled, unbounded, decayed, or at its longest duration) takes the next run
of a queue shared by all threads through an atomic counter, costliest first, so that the last runs taken are
short and no thread idles long.

Per run, over windows of ``window`` steps: each degree of freedom's peak |x|, its upward zero crossings (linear
interpolation between steps) and the steps each contact spends open (its normal displacement below -N0/kappa at a
step's end). A run is bounded when the largest peak of four successive windows agree within ``tol`` (after the
pulse and two delays), unbounded once any |x| passes its bound, decayed when the level falls below 1e-9 of its
peak; status codes as :data:`squeal_delay.simulation.simulate.STATUS`.
"""

from __future__ import annotations

import numba
import numpy as np

from squeal_delay.simulation.batched import _in_threads
from squeal_delay.simulation.coupled import TABLEAUX
from squeal_delay.simulation.coupled_engine import MAX_SPECIALIZED_DOF, fixed_reads
from squeal_delay.simulation.kernels import LANES, _fetch_add, ring_length

__all__ = ["OUT_COLUMNS", "coupled_summaries_batched"]

#: The columns of ``out``: status code, pitch (Hz) of the degree of freedom with the largest last-window peak, the
#: end of the first window reaching 90% of the final peak (s), the simulated time (s).
OUT_COLUMNS = ("status", "freq_hz", "t_bounded_s", "t_end_s", "peak_m")


@numba.njit(cache=True)
def _assign(lane, cell, g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor,
            delay, amp, bound, max_steps, lanes):  # fmt: skip
    """Load ``cell`` into ``lane`` at global step g: its constants, zero state and statistics, a zeroed ring."""
    (CM, KM, DM, B, NR, DD, ID, SD, UF, OFF, W, AMP, BOUND, G0, MAXS, CELL, X, V, AE, PL, RX, RV, WMAX, WMIN,
     PEAKD, PEAK, NC, CF, CL, XP, OPEN, NBOUND, NWIN, LMAX, LNC, LCF, LCL, LOPEN, LEVEL) = lanes  # fmt: skip
    n = cm.shape[1]
    for i in range(n):
        B[i, lane] = bvec[cell, i]
        for j in range(n):
            CM[i, j, lane] = cm[cell, i, j]
            KM[i, j, lane] = km[cell, i, j]
            DM[i, j, lane] = dm[cell, i, j]
        X[i, lane] = 0.0
        V[i, lane] = 0.0
        AE[i, lane] = 0.0
        WMAX[i, lane] = 0.0
        WMIN[i, lane] = 0.0
        PEAKD[i, lane] = 0.0
        NC[i, lane] = 0.0
        CF[i, lane] = 0.0
        CL[i, lane] = 0.0
        XP[i, lane] = 0.0
        LMAX[i, lane] = 0.0
        LNC[i, lane] = 0.0
        LCF[i, lane] = 0.0
        LCL[i, lane] = 0.0
        LEVEL[i, lane] = 0.0
        for r in range(RX.shape[0]):
            RX[r, i, lane] = 0.0
            RV[r, i, lane] = 0.0
    for c in range(normals.shape[1]):
        UF[c, lane] = u_floor[cell, c]
        OPEN[c, lane] = 0.0
        LOPEN[c, lane] = 0.0
        for j in range(n):
            NR[c, j, lane] = normals[cell, c, j]
            DD[c, j, lane] = delayed_dir[cell, c, j]
            ID[c, j, lane] = instant_dir[cell, c, j]
            SD[c, j, lane] = spring_dir[cell, c, j]
    offsets, weights = fixed_reads(delay[cell], dt, rk_c, 0)
    for s in range(offsets.shape[0]):
        OFF[s, lane] = offsets[s]
        for k in range(4):
            W[s, k, lane] = weights[s, k]
    AMP[lane] = amp[cell]
    BOUND[lane] = bound[cell]
    G0[lane] = g
    MAXS[lane] = max_steps[cell]
    CELL[lane] = cell
    PL[lane] = 0.0
    PEAK[lane] = 0.0
    NBOUND[lane] = -1
    NWIN[lane] = 0


@numba.njit(cache=True)
def _clear(lane, lanes):
    """Empty ``lane`` (no run left for it): zero constants and state, so that stepping it changes nothing."""
    (CM, KM, DM, B, NR, DD, ID, SD, UF, OFF, W, AMP, BOUND, G0, MAXS, CELL, X, V, AE, PL, RX, RV, WMAX, WMIN,
     PEAKD, PEAK, NC, CF, CL, XP, OPEN, NBOUND, NWIN, LMAX, LNC, LCF, LCL, LOPEN, LEVEL) = lanes  # fmt: skip
    n = CM.shape[0]
    for i in range(n):
        B[i, lane] = 0.0
        X[i, lane] = 0.0
        V[i, lane] = 0.0
        AE[i, lane] = 0.0
        for j in range(n):
            CM[i, j, lane] = 0.0
            KM[i, j, lane] = 0.0
            DM[i, j, lane] = 0.0
    for c in range(NR.shape[0]):
        for j in range(n):
            NR[c, j, lane] = 0.0
            DD[c, j, lane] = 0.0
            ID[c, j, lane] = 0.0
            SD[c, j, lane] = 0.0
    AMP[lane] = 0.0
    BOUND[lane] = np.inf
    NBOUND[lane] = -1


@numba.njit(cache=True)
def _window_end(lane, g, dt, start, width, window, tol, delay, amps, lanes, out, out_amp, out_open):
    """The lane's statistics at the window ending at global step g; True (and its row written) if the run stops."""
    (CM, KM, DM, B, NR, DD, ID, SD, UF, OFF, W, AMP, BOUND, G0, MAXS, CELL, X, V, AE, PL, RX, RV, WMAX, WMIN,
     PEAKD, PEAK, NC, CF, CL, XP, OPEN, NBOUND, NWIN, LMAX, LNC, LCF, LCL, LOPEN, LEVEL) = lanes  # fmt: skip
    n = CM.shape[0]
    cell = CELL[lane]
    steps = g - G0[lane]
    status = 0
    if NBOUND[lane] >= 0:
        status = 2
        steps = NBOUND[lane]
    else:
        level = 0.0
        for i in range(n):
            LMAX[i, lane] = max(WMAX[i, lane], -WMIN[i, lane])
            level = max(level, LMAX[i, lane])
            LNC[i, lane] = NC[i, lane]
            LEVEL[i, lane] = 0.5 * (WMAX[i, lane] + WMIN[i, lane])
            LCF[i, lane] = CF[i, lane]
            LCL[i, lane] = CL[i, lane]
            WMAX[i, lane] = 0.0
            WMIN[i, lane] = 0.0
            NC[i, lane] = 0.0
        for c in range(NR.shape[0]):
            LOPEN[c, lane] = OPEN[c, lane]
            OPEN[c, lane] = 0.0
        k = NWIN[lane]
        amps[lane, k] = level
        k += 1
        NWIN[lane] = k
        if steps * dt > start + width + 2.0 * delay[cell] and k >= 5:
            a4, a3, a2, a1 = amps[lane, k - 1], amps[lane, k - 2], amps[lane, k - 3], amps[lane, k - 4]
            if a4 < 1e-9 * PEAK[lane]:
                status = 3
            elif a4 > 0.0 and abs(a4 - a3) <= tol * a4 and abs(a3 - a2) <= tol * a4 and abs(a2 - a1) <= tol * a4:
                status = 1
        if status == 0 and steps >= MAXS[lane]:
            status = 4
    if status == 0:
        return False
    out[cell, 0] = status
    out[cell, 3] = steps * dt
    out[cell, 4] = PEAK[lane]
    out[cell, 1] = np.nan
    out[cell, 2] = np.nan
    if status != 2:
        final = 0.0
        top = 0
        for i in range(n):
            out_amp[cell, i] = LMAX[i, lane]
            if LMAX[i, lane] > final:
                final = LMAX[i, lane]
                top = i
        if LNC[top, lane] >= 2 and LCL[top, lane] > LCF[top, lane]:
            out[cell, 1] = (LNC[top, lane] - 1) / (LCL[top, lane] - LCF[top, lane])
        for w in range(NWIN[lane]):
            if amps[lane, w] >= 0.9 * final:
                out[cell, 2] = (w + 1) * window * dt
                break
        for c in range(NR.shape[0]):
            out_open[cell, c] = LOPEN[c, lane] / window
    else:
        for i in range(n):
            out_amp[cell, i] = PEAKD[i, lane]
        for c in range(NR.shape[0]):
            out_open[cell, c] = np.nan
    return True


def _make_worker(dof: int):
    """The worker for models of ``dof`` degrees of freedom (0: any), compiled once and cached (as the engine's)."""
    DOF = dof

    @numba.njit(cache=True, nogil=True, error_model="numpy")
    def worker(order, counter, max_steps, dt, rk_a, rk_b, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
               spring_dir, u_floor, delay, amp, start, width, window, bound, tol, ring_rows, max_windows, out,
               out_amp, out_open, stats):  # fmt: skip
        """One thread's share of the queue ``order`` (next index at counter[0]); adds to ``stats`` the windows
        stepped and the lane-steps of runs."""
        L = LANES
        n = DOF if DOF > 0 else cm.shape[1]
        nc = normals.shape[1]
        stages = rk_b.shape[0]
        CM = np.zeros((n, n, L))
        KM = np.zeros((n, n, L))
        DM = np.zeros((n, n, L))
        B = np.zeros((n, L))
        NR = np.zeros((nc, n, L))
        DD = np.zeros((nc, n, L))
        ID = np.zeros((nc, n, L))
        SD = np.zeros((nc, n, L))
        UF = np.zeros((nc, L))
        OFF = np.zeros((stages + 1, L), dtype=np.int64)
        W = np.zeros((stages + 1, 4, L))
        AMP = np.zeros(L)
        BOUND = np.full(L, np.inf)
        G0 = np.zeros(L, dtype=np.int64)
        MAXS = np.zeros(L, dtype=np.int64)
        CELL = np.zeros(L, dtype=np.int64)
        X = np.zeros((n, L))
        V = np.zeros((n, L))
        AE = np.zeros((n, L))
        PL = np.zeros(L)
        RX = np.zeros((ring_rows, n, L))
        RV = np.zeros((ring_rows, n, L))
        WMAX = np.zeros((n, L))
        WMIN = np.zeros((n, L))
        PEAKD = np.zeros((n, L))
        PEAK = np.zeros(L)
        NC = np.zeros((n, L))
        CF = np.zeros((n, L))
        CL = np.zeros((n, L))
        XP = np.zeros((n, L))
        OPEN = np.zeros((nc, L))
        NBOUND = np.full(L, -1, dtype=np.int64)
        NWIN = np.zeros(L, dtype=np.int64)
        LMAX = np.zeros((n, L))
        LNC = np.zeros((n, L))
        LCF = np.zeros((n, L))
        LCL = np.zeros((n, L))
        LOPEN = np.zeros((nc, L))
        LEVEL = np.zeros((n, L))
        lanes = (CM, KM, DM, B, NR, DD, ID, SD, UF, OFF, W, AMP, BOUND, G0, MAXS, CELL, X, V, AE, PL, RX, RV, WMAX,
                 WMIN, PEAKD, PEAK, NC, CF, CL, XP, OPEN, NBOUND, NWIN, LMAX, LNC, LCF, LCL, LOPEN, LEVEL)  # fmt: skip
        KX = np.zeros((stages, n, L))
        KV = np.zeros((stages, n, L))
        XS = np.zeros((n, L))
        VS = np.zeros((n, L))
        XD = np.zeros((n, L))
        ACC = np.zeros((n, L))
        U = np.zeros(L)
        UD = np.zeros(L)
        P = np.zeros(L)
        NL = np.zeros(L, dtype=np.int64)
        amps = np.zeros((L, max_windows))
        mask = ring_rows - 1
        used = np.zeros(L, dtype=np.bool_)
        total = order.shape[0]
        g = np.int64(0)
        for lane in range(L):
            q = _fetch_add(counter, 1)
            if q < total:
                _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                        spring_dir, u_floor, delay, amp, bound, max_steps, lanes)  # fmt: skip
                used[lane] = True
        while used.any():
            for sw in range(window):
                gs = g + sw
                for lane in range(L):
                    step = gs - G0[lane]
                    NL[lane] = step
                    tm = step * dt + 0.5 * dt
                    P[lane] = AMP[lane] if (tm >= start and tm < start + width) else 0.0
                # the first stage: the previous step's end, with this step's pulse
                for i in range(n):
                    for lane in range(L):
                        KV[0, i, lane] = AE[i, lane] + B[i, lane] * (P[lane] - PL[lane])
                        KX[0, i, lane] = V[i, lane]
                for s in range(1, stages + 1):
                    if s < stages:  # the stage's state
                        for i in range(n):
                            for lane in range(L):
                                XS[i, lane] = X[i, lane]
                                VS[i, lane] = V[i, lane]
                            for r in range(s):
                                w = dt * rk_a[s, r]
                                for lane in range(L):
                                    XS[i, lane] += w * KX[r, i, lane]
                                    VS[i, lane] += w * KV[r, i, lane]
                            for lane in range(L):
                                KX[s, i, lane] = VS[i, lane]
                    else:  # the step's end
                        r1 = (gs + 1) & mask
                        for i in range(n):
                            for lane in range(L):
                                XP[i, lane] = X[i, lane]
                                XS[i, lane] = X[i, lane]
                                VS[i, lane] = V[i, lane]
                            for r in range(stages):
                                w = dt * rk_b[r]
                                for lane in range(L):
                                    XS[i, lane] += w * KX[r, i, lane]
                                    VS[i, lane] += w * KV[r, i, lane]
                            for lane in range(L):
                                X[i, lane] = XS[i, lane]
                                V[i, lane] = VS[i, lane]
                                RX[r1, i, lane] = XS[i, lane]
                                RV[r1, i, lane] = VS[i, lane]
                    # the delayed displacement, each lane at its own offset (before a lane's t = 0 its ring rows
                    # are the zeros it was given: the history x0 = 0)
                    for lane in range(L):
                        jj = G0[lane] + NL[lane] + OFF[s, lane]
                        r0 = jj & mask
                        r1 = (jj + 1) & mask
                        w0 = W[s, 0, lane]
                        w1 = W[s, 1, lane]
                        w2 = W[s, 2, lane]
                        w3 = W[s, 3, lane]
                        for i in range(n):
                            XD[i, lane] = w0 * RX[r0, i, lane] + w1 * RX[r1, i, lane] + (
                                w2 * RV[r0, i, lane] + w3 * RV[r1, i, lane])  # fmt: skip
                    # x'' of the stage (or of the step's end): the linear model, then each open contact's
                    # correction, added as the engine adds them (delayed, then instant), a closed one adding zero
                    for i in range(n):
                        for lane in range(L):
                            ACC[i, lane] = B[i, lane] * P[lane]
                        for j in range(n):
                            for lane in range(L):
                                ACC[i, lane] += DM[i, j, lane] * XD[j, lane] - KM[i, j, lane] * XS[j, lane] - (
                                    CM[i, j, lane] * VS[j, lane])  # fmt: skip
                    for c in range(nc):
                        for lane in range(L):
                            U[lane] = 0.0
                            UD[lane] = 0.0
                        for j in range(n):
                            for lane in range(L):
                                U[lane] += NR[c, j, lane] * XS[j, lane]
                                UD[lane] += NR[c, j, lane] * XD[j, lane]
                        for lane in range(L):
                            gap_d = UF[c, lane] - UD[lane]
                            gap = UF[c, lane] - U[lane]
                            UD[lane] = gap_d if gap_d > 0.0 else 0.0
                            U[lane] = gap if gap > 0.0 else 0.0
                        for i in range(n):
                            for lane in range(L):
                                ACC[i, lane] += DD[c, i, lane] * UD[lane]
                            for lane in range(L):
                                ACC[i, lane] += (ID[c, i, lane] - SD[c, i, lane]) * U[lane]
                        if s == stages:
                            for lane in range(L):
                                OPEN[c, lane] += 1.0 if U[lane] > 0.0 else 0.0
                    if s < stages:
                        for i in range(n):
                            for lane in range(L):
                                KV[s, i, lane] = ACC[i, lane]
                    else:
                        for i in range(n):
                            for lane in range(L):
                                AE[i, lane] = ACC[i, lane]
                for lane in range(L):
                    PL[lane] = P[lane]
                # the statistics of the new step
                for i in range(n):
                    for lane in range(L):
                        xi = X[i, lane]
                        xp = XP[i, lane]
                        WMAX[i, lane] = max(WMAX[i, lane], xi)
                        WMIN[i, lane] = min(WMIN[i, lane], xi)
                        ax = abs(xi)
                        live = NBOUND[lane] < 0  # the peaks up to the step that passes the bound
                        PEAKD[i, lane] = max(PEAKD[i, lane], ax) if live else PEAKD[i, lane]
                        PEAK[lane] = max(PEAK[lane], ax) if live else PEAK[lane]
                        NBOUND[lane] = NL[lane] + 1 if (live and ax > BOUND[lane]) else NBOUND[lane]
                        lv = LEVEL[i, lane]
                        up = xp < lv and xi >= lv
                        tc = NL[lane] * dt + dt * (lv - xp) / (xi - xp)
                        CF[i, lane] = tc if (up and NC[i, lane] == 0.0) else CF[i, lane]
                        CL[i, lane] = tc if up else CL[i, lane]
                        NC[i, lane] += 1.0 if up else 0.0
            stats[0] += 1
            stats[1] += used.sum() * window
            g += window
            for lane in range(L):
                if used[lane] and _window_end(lane, g, dt, start, width, window, tol, delay, amps, lanes, out,
                                              out_amp, out_open):  # fmt: skip
                    used[lane] = False
                    q = _fetch_add(counter, 1)
                    if q < total:
                        _assign(lane, order[q], g, dt, rk_c, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                                spring_dir, u_floor, delay, amp, bound, max_steps, lanes)  # fmt: skip
                        used[lane] = True
                    else:
                        _clear(lane, lanes)

    return worker


_WORKERS: dict = {}


def _worker_for(dof: int):
    key = dof if dof <= MAX_SPECIALIZED_DOF else 0
    if key not in _WORKERS:
        _WORKERS[key] = _make_worker(key)
    return _WORKERS[key]


def coupled_summaries_batched(runs: dict, dt: float, start: float, width: float, window: int, tol: float,
                              threads: int | None = None, stats: dict | None = None):  # fmt: skip
    """Step the runs of ``runs`` and return ``(out, amplitude, open)``.

    ``runs`` holds arrays per run: ``max_steps`` (rounded up to whole windows; 0 = skip), ``delay_s``, ``amp`` (the
    pulse, N, acting through its row of M^-1 in ``bvec``), ``bound_m``, the per-mass matrices ``cm``, ``km``, ``dm``
    (runs, n, n), ``bvec`` (runs, n), the contacts' rows ``normals``, ``delayed_dir``, ``instant_dir``,
    ``spring_dir`` (runs, contacts, n) and ``u_floor`` (runs, contacts), as
    :func:`squeal_delay.simulation.coupled.contact_rows` gives them.

    ``out`` has the columns :data:`OUT_COLUMNS`; ``amplitude`` each degree of freedom's peak |x| over the last
    window (over the run for an unbounded one; runs, n; m); ``open`` each contact's open share of the last window
    (runs, contacts). Rows not simulated are status 0 and NaN. ``stats``, if given, receives the lane utilisation
    per thread (lane-steps of runs over lane-steps stepped)."""
    rk_a, rk_b, rk_c = TABLEAUX["rk4"]
    max_steps = np.asarray(runs["max_steps"], dtype=np.int64)
    max_steps = np.ascontiguousarray(-(-max_steps // window) * window)  # whole windows: runs stop at their ends
    cells, n = runs["bvec"].shape
    contacts = runs["normals"].shape[1]
    out = np.full((cells, len(OUT_COLUMNS)), np.nan)
    out[:, 0] = 0.0
    amplitude = np.full((cells, n), np.nan)
    open_share = np.full((cells, contacts), np.nan)
    todo = np.flatnonzero(max_steps > 0)
    if len(todo) == 0:
        return out, amplitude, open_share
    order = todo[np.argsort(-max_steps[todo], kind="stable")].astype(np.int64)
    delay = np.ascontiguousarray(runs["delay_s"], dtype=float)
    ring = ring_length(float(np.max(delay[todo])) / dt)
    max_windows = int(np.max(max_steps[todo])) // window + 2
    counter = np.zeros(1, dtype=np.int64)
    threads = threads or numba.get_num_threads()
    workers = max(1, min(threads, (len(order) + LANES - 1) // LANES))
    counts = np.zeros((workers, 2), dtype=np.int64)
    arrays = [np.ascontiguousarray(runs[k], dtype=float) for k in ("cm", "km", "dm", "bvec", "normals",
              "delayed_dir", "instant_dir", "spring_dir", "u_floor")]  # fmt: skip
    amp = np.ascontiguousarray(runs["amp"], dtype=float)
    bound = np.ascontiguousarray(runs["bound_m"], dtype=float)
    kernel = _worker_for(n)
    _in_threads(
        kernel,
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
        stats["lane_use"] = (counts[:, 1] / np.maximum(counts[:, 0] * window * LANES, 1)).tolist()
    return out, amplitude, open_share
