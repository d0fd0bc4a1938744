"""What a brake engineer looks at for a coupled model with friction: the complex eigenvalue analysis (CEA) over the
friction coefficient, its flutter boundary, and the exact stability chart over (mu, tau).

The model is :class:`squeal_delay.model.coupled.FrictionModel`, :meth:`CoupledModel.from_friction` at each mu:
``K = K_0 - (1 - beta) mu K_f`` and ``D = beta mu K_f``. Without delay its stiffness is ``K_0 - mu K_f`` whatever
beta is, so the classic CEA picture (the roots' real parts and frequencies against mu, two modes merging into a
flutter pair) and its flutter boundary mu* are those of tau = 0. For tau > 0 the exact method
(:mod:`squeal_delay.stability.coupled`) gives, at each mu, every crossing delay: the crossing curves tau_l(mu),
destabilizing or stabilizing, and the unstable-root count in every cell of the (mu, tau) plane.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.model.coupled import FrictionModel
from squeal_delay.stability.coupled import analyse_coupled, delay_free_roots

__all__ = ["FrictionChart", "cea_roots", "flutter_coefficient", "friction_chart"]


@dataclass(frozen=True)
class FrictionChart:
    """The (mu, tau) chart: ``counts[i, j]`` unstable roots at ``coefficients[i]`` and ``delays_s[j]``; the crossing
    curves as points (mu, tau, omega in rad/s, tendency); the flutter boundary mu* (None if none in the range)."""

    coefficients: np.ndarray
    delays_s: np.ndarray
    counts: np.ndarray
    curve_points: tuple[tuple[float, float, float, int], ...]
    flutter_coefficient: float | None


def cea_roots(model: FrictionModel, coefficients, count: int = 4) -> np.ndarray:
    """The ``count`` rightmost delay-free roots with Im s >= 0 at each friction coefficient (1/s), rightmost
    first: the CEA picture (module doc). Shape (len(coefficients), count); NaN where fewer roots exist."""
    out = np.full((len(coefficients), count), np.nan, dtype=complex)
    for i, mu in enumerate(coefficients):
        roots = delay_free_roots(model.at(float(mu)))
        roots = roots[roots.imag >= -1e-9 * np.maximum(np.abs(roots), 1.0)]
        roots = roots[np.argsort(-roots.real, kind="stable")][:count]
        out[i, : len(roots)] = roots
    return out


def _unstable(model: FrictionModel, mu: float) -> bool:
    roots = delay_free_roots(model.at(mu))
    return bool(np.any(roots.real > 1e-10 * np.maximum(np.abs(roots), 1.0)))


def flutter_coefficient(model: FrictionModel, mu_from: float, mu_to: float, points: int = 200) -> float | None:
    """The smallest mu in [mu_from, mu_to] at which the delay-free model has a root in Re s > 0 (the flutter, or
    divergence, boundary), bracketed on ``points`` values and bisected to 1e-12 relative; None if there is none."""
    grid = np.linspace(mu_from, mu_to, points)
    flags = [_unstable(model, float(mu)) for mu in grid]
    if not any(flags):
        return None
    k = flags.index(True)
    if k == 0:
        return float(grid[0])
    lo, hi = float(grid[k - 1]), float(grid[k])
    while hi - lo > 1e-12 * max(abs(hi), 1e-300):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _unstable(model, mid) else (mid, hi)
    return hi


def friction_chart(
    model: FrictionModel, mu_from: float, mu_to: float, mu_points: int, tau_max_s: float, tau_points: int
) -> FrictionChart:
    """The exact (mu, tau) chart on ``mu_points`` x ``tau_points`` values (module doc)."""
    if not (math.isfinite(mu_from) and math.isfinite(mu_to) and 0 <= mu_from < mu_to):
        raise InputError(f"the friction range must be 0 <= from < to, got {mu_from!r} .. {mu_to!r}", parameter="mu")
    if not (2 <= mu_points <= 2000 and 2 <= tau_points <= 2000):
        raise InputError("a chart has 2 .. 2000 values on each axis", parameter="points")
    coefficients = np.linspace(mu_from, mu_to, mu_points)
    delays = np.linspace(0.0, tau_max_s, tau_points + 1)[1:]
    counts = np.zeros((mu_points, tau_points), dtype=int)
    points: list[tuple[float, float, float, int]] = []
    for i, mu in enumerate(coefficients):
        result = analyse_coupled(model.at(float(mu)), tau_max_s)
        edges = [c.delay_s for c in result.crossings if c.delay_s > 0]
        after = [c.unstable_after for c in result.crossings if c.delay_s > 0]
        at = np.searchsorted(edges, delays, side="left")  # crossings strictly before each delay
        level = np.array([result.unstable_at_zero_delay] + after)
        counts[i] = level[at]
        points += [(float(mu), c.delay_s, c.omega_rad_s, c.root_tendency) for c in result.crossings if c.delay_s > 0]
    return FrictionChart(coefficients, delays, counts, tuple(points), flutter_coefficient(model, mu_from, mu_to))
