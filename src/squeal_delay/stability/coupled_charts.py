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
import scipy.linalg

from squeal_delay.errors import InputError
from squeal_delay.io import write_columns, write_csv, write_json
from squeal_delay.model.coupled import FrictionModel
from squeal_delay.stability.coupled import analyse_coupled, delay_free_roots, mode_participation

__all__ = [
    "CEA_COLUMNS",
    "FrictionChart",
    "cea_roots",
    "cea_table",
    "flutter_coefficient",
    "flutter_mode",
    "friction_chart",
    "write_friction_chart",
]

#: The columns of a CEA table (:func:`cea_table`): per friction coefficient and delay, the roots by rank.
CEA_COLUMNS = ("friction_coefficient", "delay_s", "rank", "real_1_s", "imag_rad_s", "freq_hz")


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
    out = np.full((len(coefficients), count), complex(np.nan, np.nan))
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


def cea_table(model: FrictionModel, coefficients, delays_s=(0.0,), count: int = 4, progress=None) -> dict:
    """The CEA picture, extended by the delay: the ``count`` rightmost roots with Im s >= 0 at each friction
    coefficient, at tau = 0 (:func:`cea_roots`) and at each of ``delays_s`` (s; the roots of the delay equation,
    :func:`squeal_delay.stability.coupled_spectrum.coupled_rightmost_roots`, repeated by multiplicity).

    Returns the columns of :data:`CEA_COLUMNS` (real part in 1/s, imaginary part in rad/s), rank 1 the rightmost;
    a missing root is NaN. ``progress``, if given, is called with the number of (mu, tau) points done.
    """
    from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots

    coefficients = np.asarray(coefficients, dtype=float)
    rows: dict[str, list] = {name: [] for name in CEA_COLUMNS}

    def add(mu, tau, roots):
        for rank in range(count):
            s = roots[rank] if rank < len(roots) else complex(np.nan, np.nan)
            for name, value in zip(CEA_COLUMNS, (mu, tau, rank + 1, s.real, s.imag, s.imag / (2 * np.pi))):
                rows[name].append(value)

    done = 0
    for tau in delays_s:
        tau = float(tau)
        if tau == 0.0:
            table = cea_roots(model, coefficients, count)
            for mu, roots in zip(coefficients, table):
                add(float(mu), 0.0, list(roots))
            done += len(coefficients)
            if progress:
                progress(done)
            continue
        for mu in coefficients:
            found = coupled_rightmost_roots(model.at(float(mu)), tau, count)
            add(float(mu), tau, [r.value for r in found for _ in range(r.multiplicity)])
            done += 1
            if progress:
                progress(done)
    out = {name: np.asarray(values, dtype=float) for name, values in rows.items()}
    out["rank"] = out["rank"].astype(int)
    return out


def flutter_mode(model: FrictionModel, coefficient: float) -> tuple[complex, np.ndarray, np.ndarray]:
    """The rightmost delay-free root at ``coefficient`` (1/s; at the flutter boundary, the pair where two modes
    merge), its shape (the displacement part of its eigenvector, unit length, largest entry real and positive) and
    each degree of freedom's participation (the share of the mode's kinetic energy, as
    :func:`squeal_delay.stability.coupled.onset_mode`). In modal coordinates the two degrees of freedom with the
    largest shares are the modes that merge."""
    a0, a1 = model.at(float(coefficient)).first_order()
    values, vectors = scipy.linalg.eig(a0 + a1)
    upper = values.imag >= -1e-9 * np.maximum(np.abs(values), 1.0)
    k = int(np.flatnonzero(upper)[np.argmax(values[upper].real)])
    shape, share = mode_participation(model.mass_kg, vectors[: len(model.mass_kg), k])
    return complex(values[k]), shape, share


def write_friction_chart(chart: FrictionChart, counts_parquet, curves_csv, chart_json, summary: dict) -> None:
    """Write ``chart``: the counts over (mu, tau) as Parquet (``friction_coefficient``, ``delay_s``,
    ``unstable_roots``), the crossing curves as CSV, and ``summary`` with the flutter boundary as JSON."""
    mu, tau = np.meshgrid(chart.coefficients, chart.delays_s, indexing="ij")
    write_columns(
        counts_parquet,
        {"friction_coefficient": mu.ravel(), "delay_s": tau.ravel(), "unstable_roots": chart.counts.ravel()},
    )
    columns = ("friction_coefficient", "delay_s", "omega_rad_s", "freq_hz", "root_tendency")
    rows = [
        {"friction_coefficient": m, "delay_s": d, "omega_rad_s": w, "freq_hz": w / (2 * np.pi), "root_tendency": t}
        for m, d, w, t in chart.curve_points
    ]
    write_csv(curves_csv, columns, rows)
    write_json(chart_json, summary | {"flutter_coefficient": chart.flutter_coefficient})
