"""The squeal limit cycle at one delay (``squeal-delay orbit``): the describing function's guesses first, then the
branches continued to the delay where those miss it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from squeal_delay.errors import InputError, OrbitSolveError
from squeal_delay.orbits.collocation import _one_blas_thread, _solve, _State
from squeal_delay.orbits.continuation import Branch, _fixed_parameter_solve, orbit_branches
from squeal_delay.orbits.guesses import _df_guesses, _start
from squeal_delay.orbits.points import (
    OrbitPoint,
    _Scale,
    _summary,
    _waveform,
    check_delay_periods,
    check_orbit_coupling,
)
from squeal_delay.stability.direct import analyse


@dataclass(frozen=True)
class Orbit:
    """The answer for one (mode, delay, contact): is there a squeal limit cycle, how loud, at what pitch.

    ``status``: ``orbit`` (a periodic orbit exists; ``point.stable`` says whether the squeal settles on it),
    ``no_orbit_equilibrium_stable`` (no unstable root: the vibration decays, Sec. 3), or ``unbounded`` (the
    equilibrium is unstable and no branch of orbits reaches this delay: separation cannot bound the growth).
    ``t_s, x_m`` is one period of the orbit (empty without one); ``df_x_max_m`` the describing function's
    amplitude (None where it predicts no orbit)."""

    status: str
    delay_s: float
    unstable_roots: int
    point: OrbitPoint | None = None
    t_s: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    x_m: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)
    df_x_max_m: float | None = None
    method: str = ""

    def as_dict(self) -> dict:
        p = self.point
        out = {
            "status": self.status,
            "delay_s": self.delay_s,
            "unstable_roots": self.unstable_roots,
            "period_s": p.period_s if p else None,
            "freq_hz": p.freq_hz if p else None,
            "x_max_m": p.x_max_m if p else None,
            "x_min_m": p.x_min_m if p else None,
            "open_fraction": p.open_fraction if p else None,
            "floquet_max_abs": p.floquet_max_abs if p else None,
            "trivial_multiplier_error": p.trivial_multiplier_error if p else None,
            "stable": p.stable if p else None,
            "df_x_max_m": self.df_x_max_m,
        }
        if p:
            out["multipliers"] = [[z.real, z.imag] for z in p.multipliers[:6]]
        return out


def _df_x_max(scale: _Scale, delay_s: float, freq_hz: float | None = None) -> float | None:
    """The describing function's x_max (m) at this delay: of the guess nearest ``freq_hz`` (or the first)."""
    guesses = _df_guesses(scale.zeta, scale.k, scale.omega_n * delay_s)
    if not guesses:
        return None
    if freq_hz is not None:
        guesses.sort(key=lambda g: abs(scale.omega_n / g[0] - freq_hz))
    return abs(scale.x_per_y(scale.coupling_per_s2)) / guesses[0][1]


@_one_blas_thread
def periodic_orbit(mode, delay_s: float, contact, points: int = 256, progress=None) -> Orbit:
    """The squeal limit cycle of the contact-separation model at one delay (s) (module docstring).

    The equilibrium's unstable roots come from the direct method (:mod:`squeal_delay.stability.direct`); with none,
    there is no squeal. Otherwise every describing-function orbit at this delay is a starting guess for the
    collocation; if none gives a stable orbit, the branches born at the stability chart's crossings are
    continued to this delay, which finds the orbits the describing function misses near the band's edges.
    The stable orbit is returned if there is one (the most stable if several), else an unstable one."""

    delay_s = float(delay_s)
    if not (math.isfinite(delay_s) and delay_s > 0):
        raise InputError(f"delay_s must be a finite number > 0, got {delay_s!r}", parameter="delay_s")
    check_delay_periods(delay_s, mode.natural_frequency_hz)
    check_orbit_coupling(mode)
    count = int(analyse(mode, delay_s).unstable_count(delay_s))
    if count == 0:
        return Orbit("no_orbit_equilibrium_stable", delay_s, 0, method="direct method: no unstable root")
    scale = _Scale.of(mode, contact)
    tau = scale.omega_n * delay_s
    found: list[_State] = []
    for period, eps in _df_guesses(scale.zeta, scale.k, tau):
        try:
            found.append(_solve(_start(period, eps, tau, scale.k), scale.zeta, ("period", "eps")))
        except OrbitSolveError:
            pass
    summaries = [_summary(s, scale) for s in found]
    method = "collocation from the describing function's guess"
    if not any(p.stable for p in summaries):
        if progress is not None:
            progress(
                "no stable orbit from the describing function's guesses: continuing the branches from their births"
            )
        for b in orbit_branches(mode, contact, delay_s, delay_s * (1 + 1e-12), max_step=0.1, summaries=False):
            s = _on_branch(b, scale, delay_s)
            if s is not None:
                found.append(s)
                summaries.append(_summary(s, scale))
        method = "collocation, continued from the births at the crossings"
    if not found:
        return Orbit("unbounded", delay_s, count, df_x_max_m=_df_x_max(scale, delay_s), method=method)
    order = sorted(range(len(found)), key=lambda i: (not summaries[i].stable, summaries[i].floquet_max_abs))
    best, point = found[order[0]], summaries[order[0]]
    t, x = _waveform(best, scale, points)
    return Orbit("orbit", delay_s, count, point, t, x, _df_x_max(scale, delay_s, point.freq_hz), method)


def _on_branch(branch: Branch, scale: _Scale, delay_s: float) -> _State | None:
    """The orbit of ``branch`` at this delay, from the branch points on either side of it."""
    tau = scale.omega_n * delay_s
    states = branch.states
    if states and (branch.birth * scale.omega_n - tau) * (states[0].delay - tau) <= 0:  # before the first point
        try:
            return _fixed_parameter_solve(states[0], scale.zeta, "delay", tau)
        except OrbitSolveError:
            return None
    for a, b in zip(states[:-1], states[1:]):
        if (a.delay - tau) * (b.delay - tau) <= 0 and a.eps > 0:
            try:
                return _fixed_parameter_solve(a, scale.zeta, "delay", tau)
            except OrbitSolveError:
                return None
    return None
