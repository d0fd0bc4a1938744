"""The compiled (numba) kernel of :mod:`squeal_delay.simulation.coupled`: one run of a model of n degrees of freedom.

``x'' = -M^-1 C x' - M^-1 K x + M^-1 D x(t - tau) + M^-1 b p(t) + (each open contact's correction)``

by an explicit Runge-Kutta method given by its tableau (classical RK4, or Butcher's seven-stage method of order
six), every stage's delayed displacement interpolated from the stored steps: cubic Hermite from x and x' (order
4), linear (Simulink's Transport Delay, order 2), or quintic Hermite from x, x' and x'' (order 6), as the one-mode
engine (:mod:`squeal_delay.simulation.engine`) does. Imported only when a run is integrated.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from squeal_delay.simulation.engine import _delay, _pulse

#: The history interpolants, by the kernel's number.
KINDS = {"hermite": 0, "linear": 1, "quintic": 2}


@numba.njit(cache=True, inline="always")
def _read(pos, x, v, a, a_end, dt, known, kind, x0, out):
    """x at time pos * dt from the stored steps 0..known into ``out``: the constant history ``x0`` at or before
    t = 0; interpolated on the step that holds it (``kind`` as :data:`KINDS`)."""
    n = out.shape[0]
    if pos <= 0.0:
        for i in range(n):
            out[i] = x0[i]
        return
    j = int(math.floor(pos))
    if j >= known:  # only by rounding when tau is within an ulp of dt
        for i in range(n):
            out[i] = x[known, i]
        return
    th = pos - j
    if kind == 1:
        for i in range(n):
            out[i] = x[j, i] + th * (x[j + 1, i] - x[j, i])
        return
    if kind == 0:
        om = 1.0 - th
        w0 = (1.0 + 2.0 * th) * om * om
        w1 = th * om * om * dt
        w2 = th * th * (3.0 - 2.0 * th)
        w3 = th * th * om * dt
        for i in range(n):
            out[i] = w0 * x[j, i] + w1 * v[j, i] + w2 * x[j + 1, i] - w3 * v[j + 1, i]
        return
    t2 = th * th
    t3 = t2 * th
    t4 = t3 * th
    t5 = t4 * th
    h0 = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5
    h1 = (th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5) * dt
    h2 = (0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5) * dt * dt
    h3 = (0.5 * t3 - t4 + 0.5 * t5) * dt * dt
    h4 = (-4.0 * t3 + 7.0 * t4 - 3.0 * t5) * dt
    h5 = 10.0 * t3 - 15.0 * t4 + 6.0 * t5
    for i in range(n):
        out[i] = h0 * x[j, i] + h5 * x[j + 1, i] + (h1 * v[j, i] + h4 * v[j + 1, i]) + (h2 * a[j, i] + h3 * a_end[j, i])


@numba.njit(cache=True, inline="always")
def _accel(xs, vs, xd, p, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor, out):
    """x'' at a state (xs, vs) with the delayed displacement xd and the pulse p, into ``out``: the linear model,
    then each contact's correction where it is open (its normal displacement below ``u_floor``: the normal force
    N0 + kappa u would be negative). The correction replaces u by max(u, u_floor) in the contact's terms of the
    linear model: its delayed friction (``delayed_dir``, acting on u a delay ago), its friction that acts at once
    (``instant_dir``) and its normal spring (``spring_dir``), each a direction times its gain, per unit mass."""
    n = xs.shape[0]
    for i in range(n):
        s = bvec[i] * p
        for j in range(n):
            s += dm[i, j] * xd[j] - km[i, j] * xs[j] - cm[i, j] * vs[j]
        out[i] = s
    for c in range(normals.shape[0]):
        u = 0.0
        ud = 0.0
        for j in range(n):
            u += normals[c, j] * xs[j]
            ud += normals[c, j] * xd[j]
        gap_d = u_floor[c] - ud  # > 0: the contact was open a delay ago
        gap = u_floor[c] - u  # > 0: it is open now
        if gap_d > 0.0:
            for i in range(n):
                out[i] += delayed_dir[c, i] * gap_d
        if gap > 0.0:
            for i in range(n):
                out[i] += (instant_dir[c, i] - spring_dir[c, i]) * gap


@numba.njit(cache=True, nogil=True)  # nogil: a caller's thread can watch the run
def integrate_coupled(
    n_steps,
    dt,
    rk_a,
    rk_b,
    rk_c,
    kind,
    cm,
    km,
    dm,
    knot_t,
    knot_d,
    amp,
    start,
    width,
    shape,
    bvec,
    normals,
    delayed_dir,
    instant_dir,
    spring_dir,
    u_floor,
    x0,
    x,
    v,
    a,
    a_end,
):
    """An explicit Runge-Kutta method of tableau (rk_a, rk_b, rk_c) over n_steps of dt from the constant history
    x(t) = x0, x'(t) = 0 (t <= 0); fills x, v, a (x'' at each step's start) and a_end (x'' at each step's end, its
    left-hand value), each (n_steps + 1, n). A rectangular pulse is held at its mid-step value over each step, a
    smooth one sampled at the stage times. Every delayed time lies in the steps already taken (tau >= dt)."""
    n = x0.shape[0]
    stages = rk_b.shape[0]
    kx = np.zeros((stages, n))
    kv = np.zeros((stages, n))
    xs = np.empty(n)
    vs = np.empty(n)
    xd = np.empty(n)
    for i in range(n):
        x[0, i] = x0[i]
        v[0, i] = 0.0
    inv_dt = 1.0 / dt
    for step in range(n_steps):
        t = step * dt
        p_mid = _pulse(t + 0.5 * dt, amp, start, width, 0) if shape == 0 else 0.0
        for s in range(stages):
            for i in range(n):
                sx = x[step, i]
                sv = v[step, i]
                for r in range(s):
                    w = dt * rk_a[s, r]
                    sx += w * kx[r, i]
                    sv += w * kv[r, i]
                xs[i] = sx
                vs[i] = sv
            ts = t + rk_c[s] * dt
            _read((ts - _delay(ts, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, step, kind, x0, xd)
            p = p_mid if shape == 0 else _pulse(ts, amp, start, width, 1)
            _accel(xs, vs, xd, p, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor, kv[s])
            for i in range(n):
                kx[s, i] = vs[i]
            if s == 0:
                for i in range(n):
                    a[step, i] = kv[0, i]
        for i in range(n):
            sx = x[step, i]
            sv = v[step, i]
            for s in range(stages):
                w = dt * rk_b[s]
                sx += w * kx[s, i]
                sv += w * kv[s, i]
            x[step + 1, i] = sx
            v[step + 1, i] = sv
        t1 = t + dt
        _read((t1 - _delay(t1, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, step + 1, kind, x0, xd)
        p1 = p_mid if shape == 0 else _pulse(t1, amp, start, width, 1)
        _accel(x[step + 1], v[step + 1], xd, p1, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir,
               u_floor, a_end[step])  # fmt: skip
    t_end = n_steps * dt
    _read((t_end - _delay(t_end, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, n_steps, kind, x0, xd)
    p_end = _pulse(t_end + 0.5 * dt, amp, start, width, 0) if shape == 0 else _pulse(t_end, amp, start, width, 1)
    _accel(x[n_steps], v[n_steps], xd, p_end, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir,
           u_floor, a[n_steps])  # fmt: skip
