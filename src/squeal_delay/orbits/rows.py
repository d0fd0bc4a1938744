"""Orbits along a row of delays (a map row): each delay started from the line through its two neighbours' orbits."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from squeal_delay.errors import OrbitSolveError
from squeal_delay.orbits.collocation import _Mesh, _one_blas_thread, _residual_size, _solve, _State
from squeal_delay.orbits.guesses import _df_guesses_many, _start
from squeal_delay.orbits.points import OrbitPoint, _Scale, _summary


@_one_blas_thread
def orbits_along_delays(mode, contact, delays_s, unstable_roots) -> list[OrbitPoint | None]:
    """The orbit at each of a row of increasing delays (s) with the given unstable-root counts, or None where
    the equilibrium is stable or no orbit is found.

    The row is swept left to right: every unstable delay is started from its left neighbour's orbits (which
    follows a branch past where the describing function stops predicting one, near the band's edges) and from
    the describing function's guesses of branches not found yet; then right to left from the right neighbour's.
    The stable orbit is kept where there is one (the most stable of several), else the least unstable."""
    scale = _Scale.of(mode, contact)
    delays = np.asarray(delays_s, dtype=float)
    found: list[list[_State]] = [[] for _ in delays]

    def known(idx, period):
        return any(abs(t.period - period) < 2e-2 * period for t in found[idx])

    def attempt(idx, start, max_iter):
        try:
            new = _solve(start, scale.zeta, ("period", "eps"), max_iter=max_iter)
        except OrbitSolveError:
            return
        if not any(_same_orbit(t, new) for t in found[idx]):
            found[idx].append(new)

    unstable = [idx for idx in range(len(delays)) if unstable_roots[idx] != 0]
    guesses = dict(zip(unstable, _df_guesses_many(scale.zeta, scale.k, scale.omega_n * delays[unstable])))
    for direction in (1, -1):
        order = range(len(delays)) if direction == 1 else range(len(delays) - 1, -1, -1)
        for idx in order:
            if unstable_roots[idx] == 0:
                continue
            tau = scale.omega_n * delays[idx]
            prev = idx - direction
            if 0 <= prev < len(delays):
                before = idx - 2 * direction
                for s in list(found[prev]):
                    if not known(idx, s.period):
                        older = found[before] if 0 <= before < len(delays) else []
                        attempt(idx, _secant(older, s, tau, scale.zeta), 6)
            if direction == 1:
                for period, eps in guesses[idx]:
                    if not known(idx, period):
                        attempt(idx, _start(period, eps, tau, scale.k), 12)
    out: list[OrbitPoint | None] = []
    for states in found:
        if not states:
            out.append(None)
            continue
        points = [_summary(s, scale) for s in states]
        out.append(min(points, key=lambda p: (not p.stable, p.floquet_max_abs)))
    return out


def _secant(older: list[_State], s: _State, delay: float, zeta: float) -> _State:
    """The start at ``delay`` from the orbit ``s`` of the neighbouring delay: extrapolated along the line through
    ``s`` and its own neighbour on the same branch (one of ``older``: same period to 2%, as many mesh intervals),
    mesh breakpoints and node values alike, so the switching times move with the solution; or ``s`` itself,
    whichever leaves the smaller residual (the two meshes need not split the period alike)."""
    plain = replace(s, delay=delay)
    for o in older:
        if abs(o.period - s.period) < 2e-2 * s.period and len(o.mesh.breaks) == len(s.mesh.breaks):
            f = (delay - s.delay) / (s.delay - o.delay)
            breaks = s.mesh.breaks + f * (s.mesh.breaks - o.mesh.breaks)
            if not (np.all(np.diff(breaks) > 0) and abs(f) <= 2.0):
                continue
            line = replace(
                plain,
                mesh=_Mesh(breaks, s.mesh.degree),
                w=s.w + f * (s.w - o.w),
                v=s.v + f * (s.v - o.v),
                period=s.period + f * (s.period - o.period),
                eps=min(max(s.eps + f * (s.eps - o.eps), 0.0), 1.0),
            )
            size = [_residual_size(x, zeta) for x in (line, plain)]
            return line if size[0] < size[1] else plain
    return plain


def _same_orbit(a: _State, b: _State) -> bool:
    """Whether two solved states are one orbit (same period and amplitude to 1e-7)."""
    return abs(a.period - b.period) <= 1e-7 * a.period and abs(a.eps - b.eps) <= 1e-7 * max(a.eps, 1e-3)
