"""Squeal propensity maps: limit-cycle amplitude and frequency over (delay, parameter) from nonlinear runs.

The exact charts (:func:`squeal_delay.stability.direct.unstable_count_grid`) say where squeal can start; these maps
run the contact-separation model (Sec. 4.2.1) in every unstable cell and record how it ends: bounded on a
limit cycle (its peak amplitude, frequency, asymmetry and the time to get there), or unbounded.

Cells are numbered row-major: row i is the i-th parameter value, column j the j-th delay. A shard is a
contiguous range of cell numbers, so the joined map does not depend on how it was split.

Run length. Each unstable cell gets the growth rate sigma of its rightmost root (root continuation along the
delay, vectorized over the rows, from every destabilizing crossing), and may run for
``t_pulse + 3 (ln(x_bound / x_pulse) + 5) / sigma`` seconds (three times the linear time to the bound: the
growth slows once the contact opens), clipped to [min_duration_s, max_duration_s]: long
enough for the slowest growth to reach the bound or settle. Runs stop early once settled or unbounded.

Describing-function prediction. With y = x(t - tau) = A sin(theta), the one-sided friction law
``g(y) = max(k_n y, -mu N0 / m)`` has the describing function
``N(A) = k_n [1/2 + (2 alpha + sin 2 alpha) / (2 pi)]``, alpha = asin(c / A), c = mu N0 / (m k_n), for A > c
(and k_n for A <= c): the effective coupling falls from k_n to k_n / 2 as the amplitude grows. A cell
unstable at k_n can therefore settle on a limit cycle only if the same model with coupling k_n / 2 is stable
there; where k_n / 2 is still unstable, separation cannot bound the vibration (the "predicted" column).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.io import read_columns
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.progress import Step
from squeal_delay.simulation.inputs import ContactSeparation, Excitation
from squeal_delay.simulation.simulate import STATUS, simulate_summaries
from squeal_delay.stability.direct import (
    crossing_delay_curves,
    rekasius_T,
    squared_crossing_frequencies,
    unstable_count_grid,
)
from squeal_delay.stability.sensitivity import spaced_values

__all__ = [
    "MAP_PARAMETERS",
    "MAP_COLUMNS",
    "MapSpec",
    "describing_function",
    "map_axes",
    "cell_count",
    "shard_range",
    "orbit_shard_cells",
    "PLAN_COLUMNS",
    "deal_by_cost",
    "map_plan",
    "simulate_plan",
    "rightmost_growth_rates",
    "map_cells",
    "map_crossing_curves",
    "gather_shards",
    "map_summary",
    "propensity_map",
]


#: Second map axis -> column name.
MAP_PARAMETERS = {"coupling": "coupling_per_s2", "normal_force": "normal_force_N"}


MAP_COLUMNS = (
    "cell",
    "delay_s",
    "parameter_value",
    "unstable_roots",
    "unstable_roots_half_coupling",
    "predicted",
    "growth_rate_1_s",
    "max_duration_s",
    "status",
    "amplitude_m",
    "freq_hz",
    "asymmetry",
    "t_bounded_s",
    "t_end_s",
)


@dataclass(frozen=True)
class MapSpec:
    """A propensity map: delays tau_min_s..tau_max_s (s) against ``parameter`` values, and the run settings.

    The fields are the config's ``maps`` keys (see its schema for their meaning and defaults) and the step
    ``dt_s`` of ``simulation``.
    """

    parameter: str
    start: float
    stop: float
    points: int
    spacing: str
    tau_min_s: float
    tau_max_s: float
    tau_points: int
    dt_s: float
    min_duration_s: float
    max_duration_s: float
    bound_factor: float
    window_s: float
    tol: float

    def __post_init__(self) -> None:
        if self.parameter not in MAP_PARAMETERS:
            raise InputError(
                f"parameter must be one of {', '.join(MAP_PARAMETERS)}, got {self.parameter!r}", parameter="parameter"
            )
        if not self.start < self.stop:
            raise InputError(f"need start < stop, got {self.start!r}, {self.stop!r}", parameter="stop")
        if not (0 < self.tau_min_s < self.tau_max_s):
            raise InputError("need 0 < tau_min_s < tau_max_s", parameter="tau_min_s")
        if self.tau_min_s < self.dt_s:
            raise InputError(f"tau_min_s ({self.tau_min_s}) must be at least dt_s ({self.dt_s})", parameter="tau_min_s")


def describing_function(amplitude_m, coupling_per_s2: float, floor_m_s2: float):
    """Effective coupling N(A) (1/s^2) of g(y) = max(k_n y, floor) for y = A sin(theta) (module docstring)."""
    a = np.asarray(amplitude_m, dtype=float)
    c = -floor_m_s2 / coupling_per_s2
    with np.errstate(invalid="ignore", divide="ignore"):
        alpha = np.arcsin(np.clip(c / a, -1.0, 1.0))
    return np.where(a <= c, coupling_per_s2, coupling_per_s2 * (0.5 + (2 * alpha + np.sin(2 * alpha)) / (2 * np.pi)))


def map_axes(spec: MapSpec) -> tuple[np.ndarray, np.ndarray]:
    """(parameter values, delays) of the map."""
    values = spaced_values(spec.start, spec.stop, spec.points, spec.spacing)
    return values, np.linspace(spec.tau_min_s, spec.tau_max_s, spec.tau_points)


def cell_count(spec: MapSpec) -> int:
    return spec.points * spec.tau_points


def shard_range(spec: MapSpec, shard: int, shards: int) -> range:
    """Cell numbers of shard ``shard`` (0-based) of ``shards``: contiguous and balanced."""
    if not (shards >= 1 and 0 <= shard < shards):
        raise InputError(f"need 0 <= shard < shards, got shard {shard} of {shards}", parameter="shard")
    n = cell_count(spec)
    return range(shard * n // shards, (shard + 1) * n // shards)


def orbit_shard_cells(spec: MapSpec, shard: int, shards: int) -> np.ndarray:
    """Cell numbers of orbit shard ``shard`` (0-based) of ``shards``: every ``shards``-th row of the map, whole.

    A row is solved as one sweep along the delay (:func:`map_orbit_cells`), so rows are dealt, not cells; their
    cost varies smoothly over the parameter axis (it follows the unstable region and the band), so dealing them
    in turn balances the shards whatever that cost is, where contiguous halves differ by a quarter."""
    if not (shards >= 1 and 0 <= shard < shards):
        raise InputError(f"need 0 <= shard < shards, got shard {shard} of {shards}", parameter="shard")
    rows = np.arange(shard, spec.points, shards, dtype=np.int64)
    return (rows[:, None] * spec.tau_points + np.arange(spec.tau_points, dtype=np.int64)[None, :]).ravel()


def _map_rows(spec: MapSpec, base: ModeParameters, contact: ContactSeparation, values):
    """The map's rows: their modes and preloads (N) for the parameter values."""
    rows = len(values)
    base_rates = ModeArrays.of(base)
    if spec.parameter == "coupling":
        modes = ModeArrays(base_rates.omega_n_sq, base_rates.damping_rate_1_s, np.asarray(values, dtype=float))
        force = np.full(rows, contact.normal_force_N)
    else:
        modes = ModeArrays(base_rates.omega_n_sq, base_rates.damping_rate_1_s, np.full(rows, base.coupling_per_s2))
        force = np.asarray(values, dtype=float)
    return modes, force


def rightmost_growth_rates(modes: ModeArrays, delays, counts=None) -> np.ndarray:
    """Re of the rightmost root on the grid (modes x delays), where the exact count says it is unstable; else NaN.

    Roots are followed along the delay by Newton's method from each destabilizing crossing (i omega_+ at
    tau_l) and, where k_n > omega_n^2, from the positive real root of the delay-free polynomial; vectorized
    over the modes (1-D). Every unstable root entered the right half-plane one of these ways, so none is missed.
    ``counts`` (the exact unstable-root counts on the grid) is computed unless given.
    """
    wn2, n, kn = modes.omega_n_sq, modes.damping_rate_1_s, modes.coupling_per_s2
    rows, cols = len(wn2), len(delays)
    if counts is None:
        counts = unstable_count_grid(delays, modes)
    _, w_plus, _ = squared_crossing_frequencies(wn2, n, kn)
    omega = np.sqrt(w_plus)
    with np.errstate(invalid="ignore"):
        phase = 2.0 * np.arctan(omega * rekasius_T(omega, wn2, n, kn))
    real_root = np.where(kn > wn2, -n + np.sqrt(np.maximum(n * n - wn2 + kn, 0.0)), np.nan) + 0j
    # the tracks, one row each (NaN where a row has no such track), Newton-stepped together
    tracks = real_root[None, :] if np.any(np.isfinite(real_root)) else np.empty((0, rows), dtype=complex)
    sigma = np.full((rows, cols), np.nan)
    started = np.zeros(rows, dtype=np.int64)  # crossings of omega_+ started so far per row
    for j, tau in enumerate(delays):
        # start a track at each omega_+ crossing below this delay that has not been started yet
        with np.errstate(invalid="ignore"):
            due = np.where(np.isfinite(omega), np.ceil((omega * tau - phase) / (2 * np.pi)), 0)
        due = np.maximum(due - np.where(phase < 0, 1, 0), 0).astype(np.int64)
        while np.any(due > started):
            new = np.where(due > started, 1j * omega, np.nan).astype(complex)
            tracks = np.concatenate([tracks, new[None, :]])
            started = started + (due > started)
        best = np.full(rows, -np.inf)
        if len(tracks):
            ok = np.isfinite(tracks)
            s = tracks
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                for _ in range(8):  # Newton on F(s) = s^2 + 2 n s + wn2 - kn exp(-tau s)
                    e = np.exp(-tau * s)
                    f = s * s + 2 * n * s + wn2 - kn * e
                    df = 2 * s + 2 * n + kn * tau * e
                    s = np.where(ok, s - f / df, s)
            tracks = s
            best = np.max(np.where(ok & ~np.isnan(s.real), s.real, -np.inf), axis=0)
        sigma[:, j] = np.where(counts[:, j] > 0, best, np.nan)
    return sigma


PLAN_COLUMNS = (
    "cell",
    "delay_s",
    "parameter_value",
    "unstable_roots",
    "unstable_roots_half_coupling",
    "predicted",
    "growth_rate_1_s",
    "max_duration_s",
    "shard",
)


def deal_by_cost(cost, shards: int) -> np.ndarray:
    """The shard (0-based) of each item: the costliest first, each to the shard with the least cost so far
    (fewest items, then lowest number, on ties): the longest-processing-time rule, so that no shard's total
    exceeds the mean by more than its largest item. Items of no cost are dealt round-robin."""
    import heapq

    if shards < 1:
        raise InputError(f"need shards >= 1, got {shards}", parameter="shards")
    cost = np.asarray(cost, dtype=float)
    dealt = np.empty(len(cost), dtype=np.int64)
    heap = [(0.0, 0, s) for s in range(shards)]
    order = np.argsort(-cost, kind="stable")
    costly = order[cost[order] > 0]
    for k in costly:
        load, items, shard = heapq.heappop(heap)
        dealt[k] = shard
        heapq.heappush(heap, (load + float(cost[k]), items + 1, shard))
    free = np.sort(order[len(costly) :])  # items of no cost, in order, round-robin
    dealt[free] = np.arange(len(free)) % shards
    return dealt


def map_plan(
    spec: MapSpec, base: ModeParameters, contact: ContactSeparation, excitation: Excitation, shards: int = 1, cells=None
) -> dict[str, np.ndarray]:
    """The map's cells before simulation (:data:`PLAN_COLUMNS`): the exact unstable-root counts at k_n and k_n / 2,
    the prediction, the growth rate, the run length each unstable cell is given (module docstring), and its
    shard, dealt by that run length (:func:`deal_by_cost`). ``cells`` defaults to all of them."""
    values, delays = map_axes(spec)
    modes, force = _map_rows(spec, base, contact, values)
    idx = np.arange(cell_count(spec), dtype=np.int64) if cells is None else np.asarray(cells, dtype=np.int64)
    i, j = idx // spec.tau_points, idx % spec.tau_points
    rows = np.unique(i)
    counts = unstable_count_grid(delays, modes[rows])
    half = unstable_count_grid(delays, modes[rows].with_coupling(modes.coupling_per_s2[rows] / 2))
    sig = rightmost_growth_rates(modes[rows], delays, counts)
    r = np.searchsorted(rows, i)
    count, count_half, sigma = counts[r, j], half[r, j], sig[r, j]
    predicted = np.where(count == 0, "stable", np.where(count_half == 0, "bounded", "unbounded"))
    x_bound, x_pulse = _run_bounds(spec, contact, excitation, modes, force, i)
    with np.errstate(divide="ignore", invalid="ignore"):
        # three times the linear e-folding count to the bound: the growth slows once the contact opens
        wanted = excitation.start_s + excitation.width_s + 3.0 * (np.log(x_bound / x_pulse) + 5.0) / sigma
    duration = np.where(
        count > 0,
        np.clip(np.nan_to_num(wanted, nan=spec.max_duration_s), spec.min_duration_s, spec.max_duration_s),
        0.0,
    )
    return {
        "cell": idx,
        "delay_s": delays[j],
        "parameter_value": values[i],
        "unstable_roots": count,
        "unstable_roots_half_coupling": count_half,
        "predicted": predicted,
        "growth_rate_1_s": sigma,
        "max_duration_s": duration,
        "shard": deal_by_cost(duration, shards),
    }


def _run_bounds(spec, contact, excitation, modes, force, i):
    """The bound past which a run of row i is unbounded, and the pulse's displacement scale (m)."""
    kn = modes.coupling_per_s2[i]
    kappa = kn * contact.modal_mass_kg / contact.friction_coefficient
    x_sep = force[i] / np.abs(kappa)  # amplitude at which the contact opens
    x_pulse = abs(excitation.amplitude_m_s2) * excitation.width_s / np.sqrt(modes.omega_n_sq[i])
    return spec.bound_factor * x_sep, x_pulse


def simulate_plan(
    spec: MapSpec,
    base: ModeParameters,
    contact: ContactSeparation,
    excitation: Excitation,
    plan: dict,
    kernel: str = "batched",
) -> dict[str, np.ndarray]:
    """Simulate the cells of ``plan`` (rows of :func:`map_plan`, a shard's say) and return the map's columns
    (:data:`MAP_COLUMNS`) for them, in the plan's order. ``kernel`` as for
    :func:`squeal_delay.simulation.simulate.simulate_summaries`."""
    values, delays = map_axes(spec)
    modes, force = _map_rows(spec, base, contact, values)
    idx = np.asarray(plan["cell"], dtype=np.int64)
    i = idx // spec.tau_points
    cell_modes = modes[i]
    floors = -contact.friction_coefficient * force[i] / contact.modal_mass_kg
    x_bound, _ = _run_bounds(spec, contact, excitation, modes, force, i)
    duration = np.asarray(plan["max_duration_s"], dtype=float)
    result = simulate_summaries(
        cell_modes,
        floors,
        np.asarray(plan["delay_s"]),
        duration,
        spec.dt_s,
        excitation,
        x_bound,
        spec.window_s,
        spec.tol,
    )
    columns = {name: np.asarray(plan[name]) for name in PLAN_COLUMNS if name != "shard"}
    columns.update(
        status=np.array([STATUS[int(s)] for s in result["status"]]),
        **{name: result[name] for name in ("amplitude_m", "freq_hz", "asymmetry", "t_bounded_s", "t_end_s")},
    )
    return columns


def propensity_map(
    spec: MapSpec,
    base: ModeParameters,
    contact: ContactSeparation,
    excitation: Excitation,
    progress=None,
    chunks: int = 32,
) -> dict[str, np.ndarray]:
    """The whole map in one process (:data:`MAP_COLUMNS`, ordered by cell): the same table as the pipeline's
    shards gathered (the cells are independent runs, so how they are split changes no bit).

    The cells are simulated in ``chunks`` pieces of about equal run time; after each ``progress``, if given, is
    called with a :class:`squeal_delay.progress.Step` counting the seconds of simulated time done."""

    plan = map_plan(spec, base, contact, excitation, 1)
    cost = np.asarray(plan["max_duration_s"], dtype=float)
    total = float(cost.sum())
    cuts = np.searchsorted(np.cumsum(cost), np.linspace(0.0, total, max(chunks, 1) + 1)[1:-1], side="right")
    bounds = np.unique(np.concatenate([[0], cuts, [len(cost)]]))
    parts, done = [], 0.0
    for a, b in zip(bounds[:-1], bounds[1:]):
        parts.append(simulate_plan(spec, base, contact, excitation, {k: v[a:b] for k, v in plan.items()}))
        done += float(cost[a:b].sum())
        if progress is not None:
            progress(Step(f"{done:.4g} of {total:.4g} s of runs", done, total))
    return {k: np.concatenate([part[k] for part in parts]) for k in parts[0]}


def map_cells(
    spec: MapSpec, base: ModeParameters, contact: ContactSeparation, excitation: Excitation, cells
) -> dict[str, np.ndarray]:
    """Plan and simulate the given cells and return the map's columns (:data:`MAP_COLUMNS`) for them."""
    return simulate_plan(spec, base, contact, excitation, map_plan(spec, base, contact, excitation, 1, cells))


def map_crossing_curves(spec: MapSpec, base: ModeParameters) -> list[tuple[float, int, int, np.ndarray]]:
    """Crossing curves to draw over a coupling map: ``(factor, root_tendency, l, delays)`` over the map's k_n
    values, at k_n (factor 1) and at k_n / 2 (factor 0.5, the describing function's edge of the bounded band).
    Empty for a preload map, whose stability does not depend on the preload."""
    if spec.parameter != "coupling":
        return []
    values, _ = map_axes(spec)
    modes = ModeArrays.of(base)
    out = []
    for factor in (1.0, 0.5):
        rows = ModeArrays(
            np.full(len(values), modes.omega_n_sq[0]), np.full(len(values), modes.damping_rate_1_s[0]), values * factor
        )
        out += [(factor, rt, l, d) for rt, l, d in crossing_delay_curves(rows, spec.tau_max_s)]
    return out


def gather_shards(paths) -> dict[str, np.ndarray]:
    """Join shard tables into one, ordered by cell; every cell must appear exactly once."""

    parts = [read_columns(p) for p in paths]
    columns = {k: np.concatenate([part[k] for part in parts]) for k in parts[0]}
    order = np.argsort(columns["cell"], kind="stable")
    columns = {k: v[order] for k, v in columns.items()}
    if not np.array_equal(columns["cell"], np.arange(len(columns["cell"]))):
        raise ValueError("the shards do not cover the map's cells exactly once")
    return columns


def map_summary(columns: dict) -> dict:
    """Counts per status, and how the describing-function prediction fares against the simulations."""
    status, predicted = columns["status"], columns["predicted"]
    simulated = status != "not simulated"
    decided = simulated & np.isin(status, ["bounded", "unbounded"])
    agree = decided & (predicted == status)
    out = {
        "cells": int(len(status)),
        "status": {str(k): int(v) for k, v in zip(*np.unique(status, return_counts=True))},
        "predicted": {str(k): int(v) for k, v in zip(*np.unique(predicted, return_counts=True))},
        "describing_function_agreement": {
            "cells_bounded_or_unbounded": int(decided.sum()),
            "agree": int(agree.sum()),
            "fraction": float(agree.sum() / decided.sum()) if decided.any() else None,
            "predicted_bounded_simulated_bounded": int(
                (decided & (predicted == "bounded") & (status == "bounded")).sum()
            ),
            "predicted_bounded_simulated_unbounded": int(
                (decided & (predicted == "bounded") & (status == "unbounded")).sum()
            ),
            "predicted_unbounded_simulated_bounded": int(
                (decided & (predicted == "unbounded") & (status == "bounded")).sum()
            ),
        },
        "simulated_time_s": float(np.nansum(columns["t_end_s"])),
    }
    return out
