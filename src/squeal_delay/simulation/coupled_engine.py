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
def _read(n, pos, x, v, a, a_end, dt, known, kind, x0, out):
    """x (n entries) at time pos * dt from the stored steps 0..known into ``out``: the constant history ``x0`` at or
    before t = 0; interpolated on the step that holds it (``kind`` as :data:`KINDS`)."""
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
def _accel(n, xs, vs, xd, p, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor, out):
    """x'' at a state (xs, vs) with the delayed displacement xd and the pulse p, into ``out``: the linear model,
    then each contact's correction where it is open (its normal displacement below ``u_floor``: the normal force
    N0 + kappa u would be negative). The correction replaces u by max(u, u_floor) in the contact's terms of the
    linear model: its delayed friction (``delayed_dir``, acting on u a delay ago), its friction that acts at once
    (``instant_dir``) and its normal spring (``spring_dir``), each a direction times its gain, per unit mass."""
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


@numba.njit(cache=True)
def fixed_reads(delay, dt, rk_c, kind):
    """For a constant delay: where each stage (and the step's end, the last row) reads the history, the same at every
    step: the step offset j (the read lies on step n + j) and the interpolant's six weights (of x_j, x_j+1, v_j,
    v_j+1, a_j, a_end_j, dt folded in), as :func:`_read` computes them."""
    rows = rk_c.shape[0] + 1
    offsets = np.zeros(rows, dtype=np.int64)
    weights = np.zeros((rows, 6))
    r = delay / dt
    for s in range(rows):
        c = rk_c[s] if s < rows - 1 else 1.0
        j = math.floor(c - r)
        th = (c - r) - j
        if j >= 0:  # tau within rounding of c dt: the step's own start x_n, as the end of step n - 1
            j = -1
            th = 1.0
        offsets[s] = j
        if kind == 1:
            weights[s, 0] = 1.0 - th
            weights[s, 1] = th
        elif kind == 0:
            om = 1.0 - th
            weights[s, 0] = (1.0 + 2.0 * th) * om * om
            weights[s, 1] = th * th * (3.0 - 2.0 * th)
            weights[s, 2] = th * om * om * dt
            weights[s, 3] = -th * th * om * dt
        else:
            t2 = th * th
            t3 = t2 * th
            t4 = t3 * th
            t5 = t4 * th
            weights[s, 0] = 1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5
            weights[s, 1] = 10.0 * t3 - 15.0 * t4 + 6.0 * t5
            weights[s, 2] = (th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5) * dt
            weights[s, 3] = (-4.0 * t3 + 7.0 * t4 - 3.0 * t5) * dt
            weights[s, 4] = (0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5) * dt * dt
            weights[s, 5] = (0.5 * t3 - t4 + 0.5 * t5) * dt * dt
    return offsets, weights


#: The largest number of degrees of freedom with a kernel of its own (its loops of fixed length, unrolled by the
#: compiler: 1.7 times faster at n = 2); larger models share the kernel of any size.
MAX_SPECIALIZED_DOF = 12


def _make_kernel(dof: int):
    """The integration kernel for models of ``dof`` degrees of freedom (0: any), compiled once and cached."""
    DOF = dof  # a closure's constant: numba compiles it in, and caches each value apart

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
        smooth one sampled at the stage times. Every delayed time lies in the steps already taken (tau >= dt).

        A constant delay reads the history at fixed offsets with fixed weights (:func:`fixed_reads`); a step's first
        stage is the previous step's end with the pulse's change (the same state, history and delayed time)."""
        n = DOF if DOF > 0 else x0.shape[0]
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
        fixed = knot_t.shape[0] == 1
        offsets, weights = fixed_reads(knot_d[0], dt, rk_c, kind)
        p_last = 0.0
        for step in range(n_steps):
            t = step * dt
            p_mid = _pulse(t + 0.5 * dt, amp, start, width, 0) if shape == 0 else 0.0
            first = 0
            if step > 0:  # the first stage: the previous step's end, with this step's pulse
                p0 = p_mid if shape == 0 else _pulse(t, amp, start, width, 1)
                for i in range(n):
                    kv[0, i] = a_end[step - 1, i] + bvec[i] * (p0 - p_last)
                    kx[0, i] = v[step, i]
                    a[step, i] = kv[0, i]
                first = 1
            for s in range(first, stages):
                for i in range(n):
                    sx = x[step, i]
                    sv = v[step, i]
                    for r in range(s):
                        w = dt * rk_a[s, r]
                        sx += w * kx[r, i]
                        sv += w * kv[r, i]
                    xs[i] = sx
                    vs[i] = sv
                    kx[s, i] = sv
                if fixed:  # written out here: as a function call it costs half the run
                    jj = step + offsets[s]
                    w0 = weights[s, 0]
                    w1 = weights[s, 1]
                    w2 = weights[s, 2]
                    w3 = weights[s, 3]
                    if jj < 0:
                        for i in range(n):
                            xd[i] = x0[i]
                    elif kind == 2:
                        w4 = weights[s, 4]
                        w5 = weights[s, 5]
                        for i in range(n):
                            xd[i] = (w0 * x[jj, i] + w1 * x[jj + 1, i] + (w2 * v[jj, i] + w3 * v[jj + 1, i])
                                     + (w4 * a[jj, i] + w5 * a_end[jj, i]))  # fmt: skip
                    else:
                        for i in range(n):
                            xd[i] = w0 * x[jj, i] + w1 * x[jj + 1, i] + (w2 * v[jj, i] + w3 * v[jj + 1, i])
                else:
                    ts = t + rk_c[s] * dt
                    _read(n, (ts - _delay(ts, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, step, kind, x0, xd)
                p = p_mid if shape == 0 else _pulse(t + rk_c[s] * dt, amp, start, width, 1)
                _accel(
                    n, xs, vs, xd, p, cm, km, dm, bvec, normals, delayed_dir, instant_dir, spring_dir, u_floor, kv[s]
                )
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
            p_last = p_mid if shape == 0 else _pulse(t + dt, amp, start, width, 1)
            if fixed:
                jj = step + offsets[stages]
                w0 = weights[stages, 0]
                w1 = weights[stages, 1]
                w2 = weights[stages, 2]
                w3 = weights[stages, 3]
                if jj < 0:
                    for i in range(n):
                        xd[i] = x0[i]
                elif kind == 2:
                    w4 = weights[stages, 4]
                    w5 = weights[stages, 5]
                    for i in range(n):
                        xd[i] = (w0 * x[jj, i] + w1 * x[jj + 1, i] + (w2 * v[jj, i] + w3 * v[jj + 1, i])
                                 + (w4 * a[jj, i] + w5 * a_end[jj, i]))  # fmt: skip
                else:
                    for i in range(n):
                        xd[i] = w0 * x[jj, i] + w1 * x[jj + 1, i] + (w2 * v[jj, i] + w3 * v[jj + 1, i])
            else:
                t1 = t + dt
                _read(n, (t1 - _delay(t1, knot_t, knot_d)) * inv_dt, x, v, a, a_end, dt, step + 1, kind, x0, xd)
            _accel(n, x[step + 1], v[step + 1], xd, p_last, cm, km, dm, bvec, normals, delayed_dir, instant_dir,
                   spring_dir, u_floor, a_end[step])  # fmt: skip
        t_end = n_steps * dt
        p_end = _pulse(t_end + 0.5 * dt, amp, start, width, 0) if shape == 0 else _pulse(t_end, amp, start, width, 1)
        for i in range(n):
            a[n_steps, i] = a_end[n_steps - 1, i] + bvec[i] * (p_end - p_last)

    return integrate_coupled


_KERNELS: dict = {}


def kernel_for(dof: int):
    """The kernel for ``dof`` degrees of freedom: its own up to :data:`MAX_SPECIALIZED_DOF`, else the shared one."""
    key = dof if dof <= MAX_SPECIALIZED_DOF else 0
    if key not in _KERNELS:
        _KERNELS[key] = _make_kernel(key)
    return _KERNELS[key]
