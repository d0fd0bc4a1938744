"""The compiled (numba) kernels of :mod:`squeal_delay.simulation.simulate`: one run at a time, and the scalar summary
kernel that :mod:`squeal_delay.simulation.batched` replaced (kept as its reference).

Imported only when a run is integrated, so that jobs and commands that do not integrate never load numba.
The scheme and its history interpolation are described in :mod:`squeal_delay.simulation.simulate`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from squeal_delay.simulation.kernels import constant_delay_offsets, hermite_read


@numba.njit(cache=True, inline="always")
def _pulse(t, amp, start, width, shape):
    if shape == 0:
        return amp if (t >= start and t < start + width) else 0.0
    u = 2.0 * (t - start) / width - 1.0
    if u <= -1.0 or u >= 1.0:
        return 0.0
    return amp * math.exp(1.0 - 1.0 / (1.0 - u * u))


@numba.njit(cache=True, inline="always")
def _step_pulse(t, dt, amp, start, width, shape):
    """The pulse at the stages of the step from t: (start, middle, end) values.

    A rectangular pulse is held at its value at the middle of the step for all stages, so its edges fall on
    the step grid (rounded to the nearest step) and each step integrates a constant force: no O(dt) error
    from sampling a jump at a stage. A smooth pulse is sampled at the stage times.
    """
    if shape == 0:
        p = _pulse(t + 0.5 * dt, amp, start, width, shape)
        return p, p, p
    return (
        _pulse(t, amp, start, width, shape),
        _pulse(t + 0.5 * dt, amp, start, width, shape),
        _pulse(t + dt, amp, start, width, shape),
    )


@numba.njit(cache=True, inline="always")
def _delay(t, knot_t, knot_d):
    m = knot_t.shape[0]
    if m == 1 or t <= knot_t[0]:
        return knot_d[0]
    if t >= knot_t[m - 1]:
        return knot_d[m - 1]
    lo = 0
    hi = m - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if knot_t[mid] <= t:
            lo = mid
        else:
            hi = mid
    w = (t - knot_t[lo]) / (knot_t[hi] - knot_t[lo])
    return knot_d[lo] + w * (knot_d[hi] - knot_d[lo])


@numba.njit(cache=True, inline="always")
def _delayed_x(pos, x, v, dt, known, kind, mask):
    """x at time pos * dt from the stored history (zero before t = 0), steps 0..known stored.

    The history is read at index ``j & mask``: ``mask = -1`` for a full array (index j itself), ``2**k - 1``
    for a ring buffer of length 2**k holding the latest steps. ``kind`` 0 is cubic Hermite interpolation from
    x and v on the step that holds the delayed time (O(dt^4)); 1 is linear interpolation of x (Simulink's
    Transport Delay, O(dt^2)).
    """
    if pos <= 0.0:
        return 0.0
    j = int(math.floor(pos))
    if j >= known:  # only by rounding when tau is within an ulp of dt
        return x[known & mask]
    th = pos - j
    a = j & mask
    b = (j + 1) & mask
    x0 = x[a]
    x1 = x[b]
    if kind == 1:
        return x0 + th * (x1 - x0)
    om = 1.0 - th
    return (
        (1.0 + 2.0 * th) * om * om * x0
        + th * om * om * dt * v[a]
        + th * th * (3.0 - 2.0 * th) * x1
        - th * th * om * dt * v[b]
    )


@numba.njit(cache=True, inline="always")
def _feedback(xd, kn, floor):
    f = kn * xd
    return f if f > floor else floor


@numba.njit(cache=True, inline="always")
def _rk4_step(xn, vn, dt, wn2, two_n, f0, fh, f1, p0, ph, p1):
    """One classical RK4 step of x'' = -2n x' - omega_n^2 x + f + p, the delayed feedback f and the pulse p
    given at the step's start (f0, p0), middle (fh, ph) and end (f1, p1). Returns (x, v) at the step's end and
    the acceleration at its start."""
    k1v = -two_n * vn - wn2 * xn + f0 + p0
    x2 = xn + 0.5 * dt * vn
    v2 = vn + 0.5 * dt * k1v
    k2v = -two_n * v2 - wn2 * x2 + fh + ph
    x3 = xn + 0.5 * dt * v2
    v3 = vn + 0.5 * dt * k2v
    k3v = -two_n * v3 - wn2 * x3 + fh + ph
    x4 = xn + dt * v3
    v4 = vn + dt * k3v
    k4v = -two_n * v4 - wn2 * x4 + f1 + p1
    x_new = xn + dt / 6.0 * (vn + 2.0 * v2 + 2.0 * v3 + v4)
    v_new = vn + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
    return x_new, v_new, k1v


@numba.njit(cache=True, inline="always")
def _delayed_constant(n, off_a, off_b, w, x, v, mask):
    """x at step n's delayed position for a constant delay: Hermite from steps n + off_a and n + off_b with the
    fixed weights w (:func:`squeal_delay.simulation.batched.constant_delay_offsets`); zero before t = 0."""
    a = n + off_a
    if a < 0:
        return 0.0
    return hermite_read(x, v, a & mask, (n + off_b) & mask, w)


@numba.njit(cache=True, nogil=True)  # nogil: a caller's thread can watch the run
def _integrate(n_steps, dt, wn2, two_n, kn, floor, knot_t, knot_d, kind, amp, start, width, shape, x, v, a):
    """RK4 over n_steps of Eq. (1) with delayed feedback; fills x, v, a (length n_steps + 1).

    A constant delay with Hermite history reads the history at fixed offsets with fixed weights, computed once
    (the batched kernels do the same, so their runs equal this one's bit for bit); a delay that changes, or
    linear history, locates each delayed time from t."""
    x[0] = 0.0
    v[0] = 0.0
    inv_dt = 1.0 / dt
    f0 = _feedback(_delayed_x(-_delay(0.0, knot_t, knot_d) * inv_dt, x, v, dt, 0, kind, -1), kn, floor)
    fixed = knot_t.shape[0] == 1 and kind == 0
    jm, je, je_b, wm, we = constant_delay_offsets(knot_d[0], dt)
    for n in range(n_steps):
        t = n * dt
        if fixed:
            fh = _feedback(_delayed_constant(n, jm, jm + 1, wm, x, v, -1), kn, floor)
            f1 = _feedback(_delayed_constant(n, je, je_b, we, x, v, -1), kn, floor)
        else:
            th = t + 0.5 * dt
            t1 = t + dt
            fh = _feedback(_delayed_x((th - _delay(th, knot_t, knot_d)) * inv_dt, x, v, dt, n, kind, -1), kn, floor)
            f1 = _feedback(_delayed_x((t1 - _delay(t1, knot_t, knot_d)) * inv_dt, x, v, dt, n, kind, -1), kn, floor)
        p0, ph, p1 = _step_pulse(t, dt, amp, start, width, shape)
        x[n + 1], v[n + 1], a[n] = _rk4_step(x[n], v[n], dt, wn2, two_n, f0, fh, f1, p0, ph, p1)
        # the delayed value at t_{n+1} is the same whether seen from this step's end or the next's start
        f0 = f1
    p_end = _step_pulse(n_steps * dt, dt, amp, start, width, shape)[0]
    a[n_steps] = -two_n * v[n_steps] - wn2 * x[n_steps] + f0 + p_end


@numba.njit(cache=True, parallel=True)
def _integrate_many(n_steps, dt, wn2, two_n, kn, floor, delay, kind, amp, start, width, shape, x_out):
    """Many trajectories with constant delays in one call (threads over trajectories); fills x_out."""
    m = wn2.shape[0]
    for i in numba.prange(m):
        knot_t = np.zeros(1)
        knot_d = np.full(1, delay[i])
        v = np.empty(n_steps + 1)
        a = np.empty(n_steps + 1)
        _integrate(
            n_steps,
            dt,
            wn2[i],
            two_n[i],
            kn[i],
            floor[i],
            knot_t,
            knot_d,
            kind,
            amp[i],
            start,
            width,
            shape,
            x_out[i],
            v,
            a,
        )


@numba.njit(cache=True)
def _summary_run(max_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, window, x_bound, tol, out):
    """One run with a constant delay and contact separation, stopped once settled, unbounded or decayed.

    Fills out = [status, amplitude, frequency, asymmetry, t_bounded, t_end]; see :func:`simulate_summaries`.
    """
    ring = 1  # a ring buffer of 2**k steps, at least the delay plus a margin: index & (ring - 1)
    while ring < int(math.ceil(delay / dt)) + 4:
        ring *= 2
    mask = ring - 1
    x = np.zeros(ring)
    v = np.zeros(ring)
    n_windows = max_steps // window + 1
    amps = np.zeros(n_windows)
    jm, je, je_b, wm, we = constant_delay_offsets(delay, dt)
    f0 = 0.0
    xn = 0.0
    vn = 0.0
    wmax = 0.0
    wmin = 0.0
    last_max = 0.0
    last_min = 0.0
    n_cross = 0
    t_first = 0.0
    t_last = 0.0
    c_first = 0.0
    c_last = 0.0
    c_n = 0
    k = 0
    status = 4
    peak_ever = 0.0
    n = 0
    while n < max_steps:
        t = n * dt
        fh = _feedback(_delayed_constant(n, jm, jm + 1, wm, x, v, mask), kn, floor)
        f1 = _feedback(_delayed_constant(n, je, je_b, we, x, v, mask), kn, floor)
        p0, ph, p1 = _step_pulse(t, dt, amp, start, width, 0)
        xnew, vnew, _ = _rk4_step(xn, vn, dt, wn2, two_n, f0, fh, f1, p0, ph, p1)
        if xn < 0.0 and xnew >= 0.0:  # an upward zero crossing, timed by linear interpolation
            tc = t + dt * (-xn) / (xnew - xn)
            if n_cross == 0:
                t_first = tc
            t_last = tc
            n_cross += 1
        n += 1
        x[n & mask] = xnew
        v[n & mask] = vnew
        xn = xnew
        vn = vnew
        f0 = f1
        if xn > wmax:
            wmax = xn
        if xn < wmin:
            wmin = xn
        a_now = max(wmax, -wmin)
        if a_now > peak_ever:
            peak_ever = a_now
        if not (abs(xn) <= x_bound):  # also catches NaN
            status = 2
            break
        if n % window == 0:
            amps[k] = a_now
            last_max, last_min = wmax, wmin
            c_first, c_last, c_n = t_first, t_last, n_cross
            k += 1
            wmax = 0.0
            wmin = 0.0
            n_cross = 0
            if n * dt > start + width + 2.0 * delay and k >= 5:
                a4, a3, a2, a1 = amps[k - 1], amps[k - 2], amps[k - 3], amps[k - 4]
                if a4 < 1e-9 * peak_ever:
                    status = 3
                    break
                if a4 > 0.0 and abs(a4 - a3) <= tol * a4 and abs(a3 - a2) <= tol * a4 and abs(a2 - a1) <= tol * a4:
                    status = 1
                    break
    out[5] = n * dt
    out[0] = status
    if status == 1 or status == 4:
        final = max(last_max, -last_min)
        out[1] = final
        out[2] = (c_n - 1) / (c_last - c_first) if c_n >= 2 and c_last > c_first else np.nan
        out[3] = last_max / -last_min if last_min < 0.0 else np.nan
        tb = np.nan
        for i in range(k):
            if amps[i] >= 0.9 * final:
                tb = (i + 1) * window * dt
                break
        out[4] = tb
    else:
        out[1] = peak_ever
        out[2] = np.nan
        out[3] = np.nan
        out[4] = np.nan


@numba.njit(cache=True, parallel=True)
def _summaries(max_steps, dt, wn2, two_n, kn, floor, delay, amp, start, width, window, x_bound, tol, out):
    for i in numba.prange(wn2.shape[0]):
        if max_steps[i] > 0:
            _summary_run(
                max_steps[i],
                dt,
                wn2[i],
                two_n[i],
                kn[i],
                floor[i],
                delay[i],
                amp[i],
                start,
                width,
                window,
                x_bound[i],
                tol,
                out[i],
            )
        else:
            out[i, 0] = 0
            out[i, 1:] = np.nan


# --- the sixth-order scheme: Butcher's seven-stage Runge-Kutta method with quintic Hermite history -------------


@numba.njit(cache=True, inline="always")
def _delayed_quintic(pos, x, v, a, a_end, dt, known):
    """x at time pos * dt by quintic Hermite interpolation from x, v and x'' at the ends of the step j holding it
    (error O(dt^6)): x'' is a[j] at its start and a_end[j] at its end, its one-sided values (a rectangular pulse
    held over each step makes x'' jump at the grid points); zero before t = 0; steps 0..known stored."""
    if pos <= 0.0:
        return 0.0
    j = int(math.floor(pos))
    if j >= known:  # only by rounding when tau is within an ulp of dt
        return x[known]
    th = pos - j
    t2 = th * th
    t3 = t2 * th
    t4 = t3 * th
    t5 = t4 * th
    h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5
    h1 = th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5
    h2 = 0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5
    h3 = 0.5 * t3 - t4 + 0.5 * t5
    h4 = -4.0 * t3 + 7.0 * t4 - 3.0 * t5
    h5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5
    return h0 * x[j] + h5 * x[j + 1] + dt * (h1 * v[j] + h4 * v[j + 1]) + dt * dt * (h2 * a[j] + h3 * a_end[j])


@numba.njit(cache=True, inline="always")
def _quintic_weights(th):
    """The quintic Hermite basis at fraction th of a step: weights of x0, v0 dt, a0 dt^2, a1 dt^2, v1 dt, x1."""
    t2 = th * th
    t3 = t2 * th
    t4 = t3 * th
    t5 = t4 * th
    return (
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
        0.5 * t3 - t4 + 0.5 * t5,
        -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
        10.0 * t3 - 15.0 * t4 + 6.0 * t5,
    )


@numba.njit(cache=True)
def _quintic_offsets(delay, dt, c):
    """For a constant delay: the step offset j, the next step's offset and the weights (times dt, dt^2 folded in)
    of the delayed time t_n + c dt - tau, the same at every step n."""
    r = delay / dt
    j = math.floor(c - r)
    th = (c - r) - j
    jb = j + 1
    if j >= 0:  # c = 1 and tau within rounding of dt: x_n itself
        j = 0
        jb = 0
        th = 0.0
    h = _quintic_weights(th)
    return j, jb, (h[0], h[1] * dt, h[2] * dt * dt, h[3] * dt * dt, h[4] * dt, h[5])


@numba.njit(cache=True, inline="always")
def _read_fixed(n, off, w, x, v, a, a_end):
    """The delayed x at fixed offsets ``off`` = (j, jb) from step n with weights w (:func:`_quintic_offsets`)."""
    i = n + off[0]
    if i < 0:
        return 0.0
    k = n + off[1]
    return w[0] * x[i] + w[5] * x[k] + (w[1] * v[i] + w[4] * v[k]) + (w[2] * a[i] + w[3] * a_end[i])


@numba.njit(cache=True, inline="always")
def _fb6(t, x, v, a, a_end, dt, inv_dt, n, kn, floor, knot_t, knot_d):
    """The delayed feedback at time t from the quintic history (steps 0..n known)."""
    return _feedback(_delayed_quintic((t - _delay(t, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, n), kn, floor)


@numba.njit(cache=True, nogil=True)  # nogil: a caller's thread can watch the run
def _integrate6(n_steps, dt, wn2, two_n, kn, floor, knot_t, knot_d, amp, start, width, shape, x, v, a, a_end):
    """Eq. (1) by Butcher's seven-stage Runge-Kutta method of order six at a fixed step (Butcher 1964; the
    tableau as in Hairer, Norsett & Wanner, Solving Ordinary Differential Equations I, Sec. II.5), the delayed
    displacement by quintic Hermite interpolation of the stored x, v and a; fills x, v, a (n_steps + 1 each) and
    a_end, x'' at the end of each step (its left-hand value there, which the interpolant on that step uses).

    With tau >= dt every stage's delayed time lies in the steps already taken; the acceleration a_n (the
    interpolant's second derivative at t_n) is computed before the delayed values are read, as the step ending
    at t_n may hold one. A rectangular pulse is held at its mid-step value, as in the fourth-order engine."""
    x[0] = 0.0
    v[0] = 0.0
    a_end[:] = 0.0
    inv_dt = 1.0 / dt
    f0 = _fb6(0.0, x, v, a, a_end, dt, inv_dt, 0, kn, floor, knot_t, knot_d)
    third = 1.0 / 3.0
    fixed = knot_t.shape[0] == 1  # a constant delay: fixed offsets and weights, computed once
    j13, b13, w13 = _quintic_offsets(knot_d[0], dt, third)
    j23, b23, w23 = _quintic_offsets(knot_d[0], dt, 2.0 * third)
    j12, b12, w12 = _quintic_offsets(knot_d[0], dt, 0.5)
    j1, b1, w1 = _quintic_offsets(knot_d[0], dt, 1.0)
    o13, o23, o12, o1 = (j13, b13), (j23, b23), (j12, b12), (j1, b1)
    # Butcher's tableau times dt: c_ij = dt a_ij, and the weights e_i = b_i dt (b2 = 0, b3 = b4, b5 = b6, b1 = b7)
    c21 = dt / 3.0
    c32 = 2.0 * dt / 3.0
    c41, c42, c43 = dt / 12.0, dt / 3.0, -dt / 12.0
    c51, c52, c53, c54 = -dt / 16.0, 9.0 * dt / 8.0, -3.0 * dt / 16.0, -3.0 * dt / 8.0
    c62, c63, c64, c65 = 9.0 * dt / 8.0, -3.0 * dt / 8.0, -0.75 * dt, 0.5 * dt
    c71, c72, c73, c74, c76 = 9.0 * dt / 44.0, -9.0 * dt / 11.0, 63.0 * dt / 44.0, 18.0 * dt / 11.0, -16.0 * dt / 11.0
    e1, e3, e5 = 11.0 * dt / 120.0, 27.0 * dt / 40.0, -4.0 * dt / 15.0
    for n in range(n_steps):
        t = n * dt
        if shape == 0:
            p0 = _pulse(t + 0.5 * dt, amp, start, width, 0)
            p13 = p0
            p23 = p0
            p12 = p0
            p1 = p0
        else:
            p0 = _pulse(t, amp, start, width, 1)
            p13 = _pulse(t + third * dt, amp, start, width, 1)
            p23 = _pulse(t + 2.0 * third * dt, amp, start, width, 1)
            p12 = _pulse(t + 0.5 * dt, amp, start, width, 1)
            p1 = _pulse(t + dt, amp, start, width, 1)
        xn = x[n]
        vn = v[n]
        k1x = vn
        k1v = -two_n * vn - wn2 * xn + f0 + p0
        a[n] = k1v
        if fixed:
            g13 = _feedback(_read_fixed(n, o13, w13, x, v, a, a_end), kn, floor) + p13
            g23 = _feedback(_read_fixed(n, o23, w23, x, v, a, a_end), kn, floor) + p23
            g12 = _feedback(_read_fixed(n, o12, w12, x, v, a, a_end), kn, floor) + p12
            f1 = _feedback(_read_fixed(n, o1, w1, x, v, a, a_end), kn, floor)
        else:
            g13 = _fb6(t + third * dt, x, v, a, a_end, dt, inv_dt, n, kn, floor, knot_t, knot_d) + p13
            g23 = _fb6(t + 2.0 * third * dt, x, v, a, a_end, dt, inv_dt, n, kn, floor, knot_t, knot_d) + p23
            g12 = _fb6(t + 0.5 * dt, x, v, a, a_end, dt, inv_dt, n, kn, floor, knot_t, knot_d) + p12
            f1 = _fb6(t + dt, x, v, a, a_end, dt, inv_dt, n, kn, floor, knot_t, knot_d)
        # the stages, each sum ordered oldest term first, so that the chain from one stage's slope to the next
        # stage's is one multiply and one add (the scheme is latency-bound)
        k2x = vn + c21 * k1v
        k2v = (g13 - wn2 * (xn + c21 * k1x)) - two_n * k2x
        k3x = vn + c32 * k2v
        k3v = (g23 - wn2 * (xn + c32 * k2x)) - two_n * k3x
        k4x = vn + c41 * k1v + c42 * k2v + c43 * k3v
        k4v = (g13 - wn2 * (xn + c41 * k1x + c42 * k2x + c43 * k3x)) - two_n * k4x
        k5x = vn + c51 * k1v + c52 * k2v + c53 * k3v + c54 * k4v
        k5v = (g12 - wn2 * (xn + c51 * k1x + c52 * k2x + c53 * k3x + c54 * k4x)) - two_n * k5x
        k6x = vn + c62 * k2v + c63 * k3v + c64 * k4v + c65 * k5v
        k6v = (g12 - wn2 * (xn + c62 * k2x + c63 * k3x + c64 * k4x + c65 * k5x)) - two_n * k6x
        k7x = vn + c71 * k1v + c72 * k2v + c73 * k3v + c74 * k4v + c76 * k6v
        k7v = ((f1 + p1) - wn2 * (xn + c71 * k1x + c72 * k2x + c73 * k3x + c74 * k4x + c76 * k6x)) - two_n * k7x
        x[n + 1] = xn + e1 * (k1x + k7x) + e3 * (k3x + k4x) + e5 * (k5x + k6x)
        v[n + 1] = vn + e1 * (k1v + k7v) + e3 * (k3v + k4v) + e5 * (k5v + k6v)
        a_end[n] = -two_n * v[n + 1] - wn2 * x[n + 1] + f1 + p1
        f0 = f1
    if shape == 0:
        p_end = _pulse(n_steps * dt + 0.5 * dt, amp, start, width, 0)
    else:
        p_end = _pulse(n_steps * dt, amp, start, width, 1)
    a[n_steps] = -two_n * v[n_steps] - wn2 * x[n_steps] + f0 + p_end


@numba.njit(cache=True)
def _dense_output(x, v, a, a_end, dt, out_dt, kind, x_out, v_out, a_out):
    """The run's state at t_k = k out_dt (k = 0 .. len(x_out) - 1) from its steps, by the history interpolant of
    its scheme, so that the output keeps the scheme's order between the steps:

    - ``kind`` 2, quintic Hermite of x, v and the one-sided x'' at both ends (RK6, order 6 in x);
    - ``kind`` 0, cubic Hermite of x and v (RK4 with Hermite history, order 4 in x), x'' linear in between;
    - ``kind`` 1, linear (the paper's Simulink set-up, order 2), v and x'' linear too.

    Each step's polynomial is put in powers of the step fraction once, then evaluated (Horner) at the output
    times within it. A time that falls on a step (up to rounding) gives that step's values exactly."""
    n_out = x_out.shape[0]
    last = x.shape[0] - 2  # the last step's start
    ratio = out_dt / dt
    inv_dt = 1.0 / dt
    inv_dt2 = inv_dt * inv_dt
    first = 0  # the first output not yet written
    for j in range(last + 1):
        if first >= n_out:
            break
        x0, x1, v0, v1 = x[j], x[j + 1], v[j], v[j + 1]
        dv0 = dt * v0
        dv1 = dt * v1
        dx = x1 - x0
        c2 = c3 = c4 = c5 = 0.0
        if kind == 2:
            a0 = dt * dt * a[j]
            a1 = dt * dt * a_end[j]
            c2 = 0.5 * a0
            c3 = 10.0 * dx - 6.0 * dv0 - 4.0 * dv1 - 1.5 * a0 + 0.5 * a1
            c4 = -15.0 * dx + 8.0 * dv0 + 7.0 * dv1 + 1.5 * a0 - a1
            c5 = 6.0 * dx - 3.0 * dv0 - 3.0 * dv1 - 0.5 * a0 + 0.5 * a1
        elif kind == 0:
            c2 = 3.0 * dx - 2.0 * dv0 - dv1
            c3 = -2.0 * dx + dv0 + dv1
        # the outputs in [t_j, t_j+1) (up to rounding), the last step's closing t_j+1 too
        k_end = n_out if j == last else min(int(math.ceil((j + 1 - 1e-9) / ratio)), n_out)
        for k in range(first, k_end):
            th = k * ratio - j
            if th < 1e-9:  # on the step (out_dt a multiple of dt, up to rounding)
                th = 0.0
            elif th > 1.0 - 1e-9 and j == last:
                th = 1.0
            if th == 0.0:  # on the step: its values exactly
                x_out[k] = x0
                v_out[k] = v0
                a_out[k] = a[j]
            elif th == 1.0:  # the run's last step
                x_out[k] = x1
                v_out[k] = v1
                a_out[k] = a[j + 1]
            elif kind == 1:
                x_out[k] = x0 + th * dx
                v_out[k] = v0 + th * (v1 - v0)
                a_out[k] = a[j] + th * (a[j + 1] - a[j])
            else:
                x_out[k] = x0 + th * (dv0 + th * (c2 + th * (c3 + th * (c4 + th * c5))))
                v_out[k] = (dv0 + th * (2.0 * c2 + th * (3.0 * c3 + th * (4.0 * c4 + th * 5.0 * c5)))) * inv_dt
                if kind == 2:
                    a_out[k] = (2.0 * c2 + th * (6.0 * c3 + th * (12.0 * c4 + th * 20.0 * c5))) * inv_dt2
                else:
                    a_out[k] = a[j] + th * (a[j + 1] - a[j])
        first = k_end
