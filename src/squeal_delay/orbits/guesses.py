"""Starting guesses for the collocation from the describing function of the one-sided friction law: the
amplitude and frequency at which the linearized model with the describing function's coupling is critical.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from squeal_delay.orbits.collocation import DEGREE, INTERVALS, _mesh_through, _required_points, _State


def _df_ratio_to_eps(ratio: float) -> float:
    """eps = 1 / A at which the describing function N(A) / k_n = 1/2 + (2 a + sin 2 a) / (2 pi), a = asin(eps),
    equals ``ratio`` (in (1/2, 1))."""
    lo, hi = 0.0, 0.5 * math.pi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if 0.5 + (2 * mid + math.sin(2 * mid)) / (2 * math.pi) < ratio:
            lo = mid
        else:
            hi = mid
    return math.sin(0.5 * (lo + hi))


def _phase(omega: float, zeta: float, delay: float) -> float:
    """arg((1 - W^2 + 2 i zeta W) exp(i W tau)), unwrapped (increasing in W from 0), scaled units."""
    return math.atan2(2 * zeta * omega, 1 - omega * omega) + omega * delay


def _critical_frequencies(zeta: float, coupling_abs: float, delay: float, sign: float) -> list[float]:
    """Scaled frequencies W > 0 at which (1 - W^2 + 2 i zeta W) exp(i W tau) is real with the sign of the
    coupling and modulus at most ``coupling_abs``: where a linear system with a smaller coupling of that sign
    is critical at this delay. The phase increases with W, so each target 2 pi l (or pi + 2 pi l) has one root,
    found by bisection for all targets at once."""
    w_max = math.sqrt(1.0 + coupling_abs) + 2 * zeta + 1e-9
    top = _phase(w_max, zeta, delay)
    targets = np.arange(math.pi if sign < 0 else 2 * math.pi, top, 2 * math.pi)  # W = 0 is the static root
    if len(targets) == 0:
        return []
    lo = np.full(len(targets), 1e-12)
    hi = np.full(len(targets), w_max)
    for _ in range(26):  # bisection to 2^-26 of the bracket, then Newton (the phase is smooth and increasing)
        mid = 0.5 * (lo + hi)
        below = np.arctan2(2 * zeta * mid, 1 - mid * mid) + mid * delay < targets
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    w = 0.5 * (lo + hi)
    for _ in range(4):
        f = np.arctan2(2 * zeta * w, 1 - w * w) + w * delay - targets
        df = 2 * zeta * (1 + w * w) / ((1 - w * w) ** 2 + 4 * zeta * zeta * w * w) + delay
        w = np.clip(w - f / df, lo, hi)
    return [float(x) for x in w]


def _df_guesses(zeta: float, coupling: float, delay: float) -> list[tuple[float, float]]:
    """(T, eps) of every describing-function orbit at this delay (scaled units): harmonic balance of (P) with
    max(., -eps) replaced by its describing function."""
    out = []
    for w in _critical_frequencies(zeta, abs(coupling), delay, math.copysign(1.0, coupling)):
        ratio = abs(complex(1 - w * w, 2 * zeta * w)) / abs(coupling)
        if 0.5 < ratio < 1.0:
            out.append((2 * math.pi / w, _df_ratio_to_eps(ratio)))
    return out


def _df_guesses_many(zeta: float, coupling: float, delays) -> list[list[tuple[float, float]]]:
    """:func:`_df_guesses` at each of ``delays`` (scaled), in one vectorized bisection over every delay's targets
    (elementwise the same operations, so the same numbers; a map row's cells need them all)."""
    delays = np.asarray(delays, dtype=float)
    sign = math.copysign(1.0, coupling)
    coupling_abs = abs(coupling)
    w_max = math.sqrt(1.0 + coupling_abs) + 2 * zeta + 1e-9
    first = math.pi if sign < 0 else 2 * math.pi
    per = [np.arange(first, _phase(w_max, zeta, float(d)), 2 * math.pi) for d in delays]
    if not any(len(t) for t in per):
        return [[] for _ in delays]
    targets = np.concatenate(per)
    delay = np.repeat(delays, [len(t) for t in per])
    lo = np.full(len(targets), 1e-12)
    hi = np.full(len(targets), w_max)
    for _ in range(26):
        mid = 0.5 * (lo + hi)
        below = np.arctan2(2 * zeta * mid, 1 - mid * mid) + mid * delay < targets
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    w = 0.5 * (lo + hi)
    for _ in range(4):
        f = np.arctan2(2 * zeta * w, 1 - w * w) + w * delay - targets
        df = 2 * zeta * (1 + w * w) / ((1 - w * w) ** 2 + 4 * zeta * zeta * w * w) + delay
        w = np.clip(w - f / df, lo, hi)
    out, at = [], 0
    for t in per:
        row = []
        for x in w[at : at + len(t)]:
            x = float(x)
            ratio = abs(complex(1 - x * x, 2 * zeta * x)) / coupling_abs
            if 0.5 < ratio < 1.0:
                row.append((2 * math.pi / x, _df_ratio_to_eps(ratio)))
        out.append(row)
        at += len(t)
    return out


def _start(period: float, eps: float, delay: float, coupling: float, intervals=INTERVALS, degree=DEGREE) -> _State:
    """The sinusoid w = cos(2 pi u) as a first guess, on a mesh through its switching times' images."""
    mesh, _ = _mesh_through(np.array([0.0]), intervals, degree)
    guess = _State(
        mesh, np.cos(2 * np.pi * mesh.nodes), -2 * np.pi * np.sin(2 * np.pi * mesh.nodes), period, eps, delay, coupling
    )
    mesh, _ = _mesh_through(_required_points(guess), intervals, degree)
    u = mesh.nodes
    return replace(guess, mesh=mesh, w=np.cos(2 * np.pi * u), v=-2 * np.pi * np.sin(2 * np.pi * u))
