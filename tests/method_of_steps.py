"""An independent reference integrator for Eq. (1): the method of steps with scipy's DOP853.

It shares nothing with :mod:`squeal_delay.simulation.simulate` but the model: the delayed displacement comes from
the dense output of the segments already solved, and integration restarts at every multiple of the
delay and at the edges of the excitation pulse, where the solution's derivatives may jump. It is slow
(Python right-hand side) and meant for checking the fast engine, not for production runs.
"""

from __future__ import annotations

import bisect
import math

import numpy as np
from scipy.integrate import solve_ivp

from squeal_delay.model.mode import ModeParameters
from squeal_delay.simulation.inputs import ContactSeparation, Excitation

__all__ = ["coupled_method_of_steps", "method_of_steps"]


def _pulse(t: float, e: Excitation) -> float:
    if e.shape == "rect":
        return e.amplitude_m_s2 if e.start_s <= t < e.start_s + e.width_s else 0.0
    u = 2.0 * (t - e.start_s) / e.width_s - 1.0
    return e.amplitude_m_s2 * math.exp(1.0 - 1.0 / (1.0 - u * u)) if -1.0 < u < 1.0 else 0.0


def method_of_steps(
    mode: ModeParameters,
    delay_s: float,
    times_s,
    excitation: Excitation,
    contact: ContactSeparation | None = None,
    rtol: float = 1e-12,
    atol: float = 1e-20,
) -> np.ndarray:
    """Displacement x (m) at ``times_s`` (increasing, from 0) for a constant delay, from rest."""
    times = np.asarray(times_s, dtype=float)
    end = float(times[-1])
    n = mode.damping_rate_1_s
    wn2 = mode.natural_frequency_rad_s**2
    kn = mode.coupling_per_s2
    floor = contact.friction_floor_m_s2 if contact is not None else -math.inf
    breaks = {0.0, end, excitation.start_s, excitation.start_s + excitation.width_s}
    breaks.update(k * delay_s for k in range(1, int(end / delay_s) + 1))
    breaks = sorted(b for b in breaks if 0.0 <= b <= end)
    starts: list[float] = []
    pieces = []

    def delayed_x(t: float) -> float:
        td = t - delay_s
        if td <= 0.0:
            return 0.0
        k = max(bisect.bisect_right(starts, td) - 1, 0)
        return float(pieces[k](td)[0])

    def rhs(t, y, pulse_in_segment):
        f = max(kn * delayed_x(t), floor)
        p = pulse_in_segment if pulse_in_segment is not None else _pulse(t, excitation)
        return [y[1], -2.0 * n * y[1] - wn2 * y[0] + f + p]

    y = np.zeros(2)
    for a, b in zip(breaks[:-1], breaks[1:]):
        if b <= a:
            continue
        # A rectangular pulse is constant inside a segment (its edges are break points): take its value at the
        # middle, so that the segment's ends see the one-sided value.
        const = _pulse(0.5 * (a + b), excitation) if excitation.shape == "rect" else None
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol, dense_output=True, args=(const,))
        if not sol.success:
            raise RuntimeError(f"reference integration failed on [{a}, {b}]: {sol.message}")
        starts.append(a)
        pieces.append(sol.sol)
        y = sol.y[:, -1]
    out = np.empty_like(times)
    for i, t in enumerate(times):
        k = max(bisect.bisect_right(starts, t) - 1, 0)
        out[i] = pieces[k](t)[0] if t > 0 else 0.0
    return out


def coupled_method_of_steps(
    mass, damping, stiffness, delayed, delay_s, times_s, pulse=None, contacts=(), x0=None, rtol=1e-12, atol=1e-20
) -> np.ndarray:
    """Displacements x (m), shape (len(times_s), n), of ``M x'' + C x' + K x = D x(t - tau) + e_k p(t)`` from the
    constant history x = x0, x' = 0 (t <= 0), for a constant delay, by the method of steps with DOP853.

    ``pulse`` is (dof, amplitude_N, start_s, width_s, shape) or None. ``contacts`` are (normal, tangential, kappa, N0,
    mu, beta, spring_in_stiffness): the matrices hold each closed contact's linear terms; here they are taken out
    again and the physical forces put in: the normal force N = max(N0 + kappa n.x, 0), its spring force -(N - N0) n
    where the spring is in K, and the friction mu ((1 - beta) N(t) + beta N(t - tau) - N0) t.
    """
    m, c, k, d = (np.asarray(a, dtype=float) for a in (mass, damping, stiffness, delayed))
    n = m.shape[0]
    minv = np.linalg.inv(m)
    k_rest, d_rest = k.copy(), d.copy()
    phys = []
    for normal, tangent, kappa, n0, mu, beta, spring in contacts:
        nv, tv = np.asarray(normal, float), np.asarray(tangent, float)
        d_rest -= beta * mu * kappa * np.outer(tv, nv)
        k_rest += (1 - beta) * mu * kappa * np.outer(tv, nv)
        if spring:
            k_rest -= kappa * np.outer(nv, nv)
        phys.append((nv, tv, kappa, n0, mu, beta, spring))
    x0 = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    times = np.asarray(times_s, dtype=float)
    end = float(times[-1])
    breaks = {0.0, end}
    if pulse is not None:
        breaks.update({pulse[2], pulse[2] + pulse[3]})
    breaks.update(j * delay_s for j in range(1, int(end / delay_s) + 1))
    breaks = sorted(b for b in breaks if 0.0 <= b <= end)
    starts: list[float] = []
    pieces = []

    def delayed_x(t: float) -> np.ndarray:
        td = t - delay_s
        if td <= 0.0:
            return x0
        j = max(bisect.bisect_right(starts, td) - 1, 0)
        return pieces[j](td)[:n]

    def force(t, x, xd, p_const):
        f = d_rest @ xd - k_rest @ x
        if pulse is not None:
            dof, amp, start, width, shape = pulse
            e = Excitation(amp, start, width, shape)
            f[dof] += p_const if p_const is not None else _pulse(t, e)
        for nv, tv, kappa, n0, mu, beta, spring in phys:
            now = max(n0 + kappa * (nv @ x), 0.0)
            late = max(n0 + kappa * (nv @ xd), 0.0)
            if spring:
                f -= (now - n0) * nv
            f += mu * ((1 - beta) * now + beta * late - n0) * tv
        return f

    def rhs(t, y, p_const):
        x, v = y[:n], y[n:]
        return np.concatenate([v, minv @ (force(t, x, delayed_x(t), p_const) - c @ v)])

    y = np.concatenate([x0, np.zeros(n)])
    for a, b in zip(breaks[:-1], breaks[1:]):
        if b <= a:
            continue
        const = None
        if pulse is not None and pulse[4] == "rect":
            e = Excitation(pulse[1], pulse[2], pulse[3], "rect")
            const = _pulse(0.5 * (a + b), e)
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=rtol, atol=atol, dense_output=True, args=(const,))
        if not sol.success:
            raise RuntimeError(f"reference integration failed on [{a}, {b}]: {sol.message}")
        starts.append(a)
        pieces.append(sol.sol)
        y = sol.y[:, -1]
    out = np.empty((len(times), n))
    for i, t in enumerate(times):
        j = max(bisect.bisect_right(starts, t) - 1, 0)
        out[i] = pieces[j](t)[:n] if t > 0 else x0
    return out
