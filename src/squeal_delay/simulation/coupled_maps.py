"""Coupled propensity maps (beyond the paper): where in (mu, tau), or in (tau, N0), a brake model of n degrees of
freedom squeals, and how loudly, from runs with contact separation at its contacts.

The one-mode maps (:mod:`squeal_delay.simulation.maps`) for a model of the models sheet: cell (i, j) is the i-th
parameter value and the j-th delay, numbered row-major. Two maps:

- ``friction``: the friction coefficient mu from the sheet's ``friction_from`` to ``friction_to`` (the model at each
  mu, :meth:`squeal_delay.model.coupled.FrictionModel.at`, its contacts' mu with it);
- ``preload``: the contacts' preload, as the first contact's N0 (N; every contact's preload scaled by the same
  factor) at the model's own mu. The linearization does not hold N0, so the exact chart is one row repeated, and
  a bounded cycle scales with N0 (the contact opens at u = -N0 / kappa): the map's amplitude over N0 is a check.

Each cell's exact unstable-root count is the direct method's (:func:`squeal_delay.stability.coupled.analyse_coupled`
per mu); each unstable cell gets the growth rate sigma of its rightmost root (collocation and Newton,
:func:`squeal_delay.stability.coupled_spectrum.coupled_rightmost_roots`) and a run of
``t_pulse + 3 (ln(x_bound / x_pulse) + 5) / sigma`` seconds clipped to [min_duration_s, max_duration_s], as one
mode's. The bound: ``bound_factor`` times the smallest opening displacement N0 / kappa of the contacts; the pulse's
scale: its impulse over M times the root's frequency. The runs are stepped by the batched kernel
(:mod:`squeal_delay.simulation.coupled_batched`; RK4, Hermite history, a rectangular pulse on the sheet's pulse
degree of freedom), and stop once settled, unbounded or decayed.

Stable cells are not run, but a sample of them is (``check_cells``, spread over the stable cells whose rightmost
root decays by at least e^5 over max_duration_s): the check that every cell the exact chart calls stable decays
(its last window's peak below a tenth of its run's peak). The exact chart speaks of small disturbances, so a check's
pulse is scaled down to move the model by about a tenth of the displacement that opens a contact: a larger one can
open the contact and find a cycle that coexists with the stable rest (the cells of small N0 of a preload map).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.simulation.coupled import check_run_step, contact_rows
from squeal_delay.simulation.maps import deal_by_cost
from squeal_delay.simulation.simulate import STATUS

__all__ = [
    "COUPLED_MAP_KINDS",
    "CROSSING_COLUMNS",
    "CoupledMapSpec",
    "coupled_map_axes",
    "coupled_map_plan",
    "coupled_map_summary",
    "simulate_coupled_plan",
]

#: The maps: their second axis, and its column's unit.
COUPLED_MAP_KINDS = {"friction": "friction_coefficient", "preload": "preload_N"}

#: A sampled stable cell decays when its last window's peak is at most this share of its run's peak.
DECAYED_SHARE = 0.1

#: Roles of a cell: run (unstable), run as a check (a sample of the stable cells), or not run.
ROLES = ("unstable", "stable_check", "stable")


@dataclass(frozen=True)
class CoupledMapSpec:
    """A coupled map's settings (config ``coupled.maps``): cells per axis, the preload range as factors of the
    model's own, the step (s), run lengths (s), the bound factor, the statistics window (s; it should hold several
    cycles), the settling tolerance, the force pulse (N, s), the stable cells sampled for the decay check, and the
    jobs (shards) per map in the pipeline."""

    friction_points: int = 24
    delay_points: int = 24
    preload_points: int = 12
    preload_factor_from: float = 0.25
    preload_factor_to: float = 4.0
    dt_s: float = 5e-6
    min_duration_s: float = 2.0
    max_duration_s: float = 3.0
    bound_factor: float = 100.0
    window_s: float = 0.02
    tol: float = 1e-3
    pulse_N: float = 100.0
    pulse_start_s: float = 0.01
    pulse_width_s: float = 1e-4
    check_cells: int = 8
    shards: int = 2

    def __post_init__(self) -> None:
        for name in ("friction_points", "delay_points", "preload_points"):
            if not 2 <= getattr(self, name) <= 1000:
                raise InputError(f"{name} must lie in 2 .. 1000, got {getattr(self, name)!r}", parameter=name)
        if not 0 < self.preload_factor_from < self.preload_factor_to:
            raise InputError("need 0 < preload_factor_from < preload_factor_to", parameter="preload_factor_from")
        if not 0 < self.min_duration_s <= self.max_duration_s:
            raise InputError("need 0 < min_duration_s <= max_duration_s", parameter="min_duration_s")
        if not self.window_s * 5 <= self.min_duration_s:
            raise InputError(
                f"min_duration_s must hold five windows of window_s ({self.window_s:g} s)", parameter="min_duration_s"
            )
        if not self.pulse_start_s + self.pulse_width_s < self.min_duration_s:
            raise InputError("the pulse must end within min_duration_s", parameter="pulse_start_s")
        if not self.shards >= 1:
            raise InputError(f"shards must be at least 1, got {self.shards!r}", parameter="shards")
        if not (self.bound_factor > 1 and self.tol > 0 and self.check_cells >= 0):
            raise InputError("need bound_factor > 1, tol > 0 and check_cells >= 0", parameter="bound_factor")


def _check_kind(kind: str) -> None:
    if kind not in COUPLED_MAP_KINDS:
        raise InputError(f"kind must be one of {', '.join(COUPLED_MAP_KINDS)}, got {kind!r}", parameter="kind")


def coupled_map_axes(item, spec: CoupledMapSpec, kind: str) -> tuple[np.ndarray, np.ndarray]:
    """(parameter values, delays (s)) of sheet model ``item``'s ``kind`` map: mu over the sheet's friction range,
    or the first contact's N0 (N) over the factors, log spaced; delays over (0, tau_max_s], evenly spaced."""
    _check_kind(kind)
    if not item.file.contacts or item.file.friction is None:
        raise InputError(f"{item.file.path} names no contacts and friction: it has no coupled map", parameter="kind")
    delays = np.linspace(0.0, item.tau_max_s, spec.delay_points + 1)[1:]
    if kind == "friction":
        return np.linspace(item.friction_from, item.friction_to, spec.friction_points), delays
    n0 = item.file.contacts[0].preload_N
    return np.geomspace(spec.preload_factor_from * n0, spec.preload_factor_to * n0, spec.preload_points), delays


def _row_model(item, kind: str, value: float):
    """The model and its contacts in a row of the map."""
    file = item.file
    if kind == "friction":
        contacts = tuple(dataclasses.replace(c, friction_coefficient=float(value)) for c in file.contacts)
        return file.friction.at(float(value)), contacts
    factor = float(value) / file.contacts[0].preload_N
    contacts = tuple(dataclasses.replace(c, preload_N=c.preload_N * factor) for c in file.contacts)
    return file.model, contacts


#: The columns of a map's crossing points: the exact crossings of each row, as :func:`coupled_map_plan` gives them.
CROSSING_COLUMNS = ("parameter_value", "delay_s", "omega_rad_s", "root_tendency")

PLAN_COLUMNS = ("cell", "delay_s", "parameter_value", "unstable_roots", "role", "growth_rate_1_s", "freq_root_hz",
                "max_duration_s", "shard")  # fmt: skip


def coupled_map_plan(item, spec: CoupledMapSpec, kind: str, shards: int = 1, progress=None) -> tuple[dict, list]:
    """The map's cells before their runs (:data:`PLAN_COLUMNS`) and the exact crossing points over it, as
    (parameter value, delay (s), omega (rad/s), root tendency). ``progress`` is called with the rows done."""
    from squeal_delay.stability.coupled import analyse_coupled
    from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots

    values, delays = coupled_map_axes(item, spec, kind)
    rows, cols = len(values), len(delays)
    counts = np.zeros((rows, cols), dtype=np.int64)
    curves: list[tuple[float, float, float, int]] = []
    for i, value in enumerate(values):
        if kind == "friction" or i == 0:
            model, _ = _row_model(item, kind, value)
            result = analyse_coupled(model, item.tau_max_s)
        counts[i] = [result.unstable_count(float(tau)) for tau in delays]
        curves += [(float(value), c.delay_s, c.omega_rad_s, c.root_tendency) for c in result.crossings if c.delay_s > 0]
        if progress:
            progress(i + 1)
    cell = np.arange(rows * cols, dtype=np.int64)
    count = counts.ravel()
    role = np.where(count > 0, "unstable", "stable").astype(object)
    sigma = np.full(rows * cols, np.nan)
    freq = np.full(rows * cols, np.nan)
    root_cache: dict = {}

    def rightmost(k):
        i, j = divmod(int(k), cols)
        key = (i if kind == "friction" else 0, j)  # a preload map's rows share their roots
        if key not in root_cache:
            model, _ = _row_model(item, kind, values[i])
            # an unstable cell's rightmost root lies right of the axis, which a collocation of half the reach
            # resolves (the exact count says it is unstable)
            tau = float(delays[j])
            found = coupled_rightmost_roots(model, tau, 1, unstable_only=bool(count[k] > 0))
            root_cache[key] = complex((found or coupled_rightmost_roots(model, tau, 1))[0].value)
        return root_cache[key]

    for k in np.flatnonzero(count > 0):
        s = rightmost(k)
        sigma[k], freq[k] = s.real, abs(s.imag) / (2 * math.pi)
    # the stable sample: spread over the stable cells whose rightmost root decays by e^5 in the longest run
    stable = np.flatnonzero(count == 0)
    if spec.check_cells and len(stable):
        picks = stable[np.unique(np.linspace(0, len(stable) - 1, 4 * spec.check_cells).round().astype(int))]
        chosen = []
        for k in picks:
            s = rightmost(k)
            if s.real * spec.max_duration_s <= -5.0:
                chosen.append(k)
                sigma[k], freq[k] = s.real, abs(s.imag) / (2 * math.pi)
        for k in np.asarray(chosen, dtype=np.int64)[np.unique(np.linspace(0, len(chosen) - 1, spec.check_cells)
                                                              .round().astype(int))] if chosen else []:  # fmt: skip
            role[k] = "stable_check"
    x_bound, x_pulse = _run_scales(item, spec, kind, values, cell // cols, freq)
    pulse_end = spec.pulse_start_s + spec.pulse_width_s
    with np.errstate(divide="ignore", invalid="ignore"):
        wanted = pulse_end + 3.0 * (np.log(x_bound / x_pulse) + 5.0) / sigma
    duration = np.where(
        role == "unstable",
        np.clip(
            np.nan_to_num(wanted, nan=spec.max_duration_s, posinf=spec.max_duration_s),
            spec.min_duration_s,
            spec.max_duration_s,
        ),  # fmt: skip
        np.where(role == "stable_check", spec.max_duration_s, 0.0),
    )
    plan = {
        "cell": cell,
        "delay_s": delays[cell % cols],
        "parameter_value": values[cell // cols],
        "unstable_roots": count,
        "role": role.astype(str),
        "growth_rate_1_s": sigma,
        "freq_root_hz": freq,
        "max_duration_s": duration,
        "shard": deal_by_cost(duration, shards),
    }
    return plan, curves


def _run_scales(item, spec: CoupledMapSpec, kind: str, values, row, freq_hz):
    """Per cell: the bound on |x| (m), and the pulse's displacement scale (m)."""
    contacts = item.file.contacts
    opening = min(c.preload_N / c.stiffness_N_per_m for c in contacts)
    factor = values[row] / contacts[0].preload_N if kind == "preload" else np.ones(len(row))
    inv = np.linalg.inv(item.file.model.mass_kg)
    reach = float(np.max(np.abs(inv[:, item.run_pulse_dof])))
    omega = np.where(np.isfinite(freq_hz) & (freq_hz > 0), 2 * math.pi * np.nan_to_num(freq_hz), 1.0)
    omega = np.where(omega > 1.0, omega, item.file.model.frequency_scale_rad_s())
    return spec.bound_factor * opening * factor, abs(spec.pulse_N) * spec.pulse_width_s * reach / omega


def simulate_coupled_plan(item, spec: CoupledMapSpec, kind: str, plan: dict, threads: int | None = None) -> dict:
    """Run the cells of ``plan`` (rows of :func:`coupled_map_plan`, a shard's say) with a run length and return the
    map's columns for them, in the plan's order: the plan's, then ``status`` (:data:`STATUS` words),
    ``amplitude_<dof>_m`` (each degree of freedom's peak |x| over the last window; for an unbounded run, over the
    run), ``freq_hz`` (the pitch of the largest), ``t_bounded_s``, ``t_end_s``, ``peak_m`` (the run's largest |x|)
    and ``open_<contact>`` (the share of the last window that contact spends open)."""
    from squeal_delay.simulation.coupled_batched import coupled_summaries_batched

    _check_kind(kind)
    values, delays = coupled_map_axes(item, spec, kind)
    file = item.file
    n, cells = file.model.dof, len(plan["cell"])
    contact_count = len(file.contacts)
    runs = {k: np.zeros((cells, n, n)) for k in ("cm", "km", "dm")}
    runs["bvec"] = np.zeros((cells, n))
    for k in ("normals", "delayed_dir", "instant_dir", "spring_dir"):
        runs[k] = np.zeros((cells, contact_count, n))
    runs["u_floor"] = np.zeros((cells, contact_count))
    row = np.asarray(plan["cell"], dtype=np.int64) // len(delays)
    cached: dict = {}
    for c, i in enumerate(row):
        if int(i) not in cached:
            model, contacts = _row_model(item, kind, values[i])
            check_run_step(model, float(np.min(delays)), spec.dt_s)
            rows, u_floor = contact_rows(model, contacts)
            cached[int(i)] = (model._per_mass, np.linalg.inv(model.mass_kg)[:, item.run_pulse_dof], rows, u_floor)
        (cm, km, dm), bvec, rows, u_floor = cached[int(i)]
        runs["cm"][c], runs["km"][c], runs["dm"][c], runs["bvec"][c] = cm, km, dm, bvec
        runs["normals"][c], runs["delayed_dir"][c] = rows["normal"], rows["delayed"]
        runs["instant_dir"][c], runs["spring_dir"][c] = rows["instant"], rows["spring"]
        runs["u_floor"][c] = u_floor
    x_bound, x_pulse = _run_scales(item, spec, kind, values, row, np.asarray(plan["freq_root_hz"], dtype=float))
    # a stable check tests small disturbances (what the exact chart speaks of): its pulse moves the model by at most
    # a tenth of the displacement that opens a contact
    opening = x_bound / spec.bound_factor
    check = np.asarray(plan["role"]) == "stable_check"
    amp = np.where(check, spec.pulse_N * np.minimum(1.0, 0.1 * opening / x_pulse), spec.pulse_N)
    runs["max_steps"] = np.round(np.asarray(plan["max_duration_s"], dtype=float) / spec.dt_s).astype(np.int64)
    runs["delay_s"] = np.asarray(plan["delay_s"], dtype=float)
    runs["amp"] = amp
    runs["bound_m"] = x_bound
    window = max(int(round(spec.window_s / spec.dt_s)), 1)
    out, amplitude, open_share = coupled_summaries_batched(
        runs, spec.dt_s, spec.pulse_start_s, spec.pulse_width_s, window, spec.tol, threads
    )
    columns = {name: np.asarray(plan[name]) for name in PLAN_COLUMNS if name != "shard"}
    columns["status"] = np.array([STATUS[int(s)] for s in out[:, 0]])
    for k, name in enumerate(file.model.dof_names):
        columns[f"amplitude_{name}_m"] = amplitude[:, k]
    columns["freq_hz"], columns["t_bounded_s"], columns["t_end_s"] = out[:, 1], out[:, 2], out[:, 3]
    columns["peak_m"] = out[:, 4]
    for k, contact in enumerate(file.contacts):
        columns[f"open_{contact.name or k + 1}"] = open_share[:, k]
    return columns


def coupled_map_summary(item, spec: CoupledMapSpec, kind: str, columns: dict) -> dict:
    """What the map shows: counts per status of the unstable cells, the decay check of the sampled stable cells, the
    loudest cell, the delay-free flutter boundary mu* over a friction map's range (None if none there), and for a
    preload map how the bounded amplitude scales with N0."""
    from squeal_delay.stability.coupled_charts import flutter_coefficient

    flutter = None
    if kind == "friction":
        flutter = flutter_coefficient(item.file.friction, item.friction_from, item.friction_to)
    status, role = np.asarray(columns["status"]), np.asarray(columns["role"])
    names = item.file.model.dof_names
    amp = np.stack([np.asarray(columns[f"amplitude_{n}_m"], dtype=float) for n in names], axis=1)
    largest = np.max(amp, axis=1)
    unstable = role == "unstable"
    checks = np.flatnonzero(role == "stable_check")
    decay = []
    for k in checks:
        decayed = status[k] == "decayed" or largest[k] <= DECAYED_SHARE * float(columns["peak_m"][k])
        decay.append({
            "cell": int(columns["cell"][k]),
            "delay_s": float(columns["delay_s"][k]),
            "parameter_value": float(columns["parameter_value"][k]),
            "growth_rate_1_s": float(columns["growth_rate_1_s"][k]),
            "status": str(status[k]),
            "last_window_over_peak": float(largest[k] / columns["peak_m"][k]) if columns["peak_m"][k] > 0 else None,
            "decays": bool(decayed),
        })  # fmt: skip
    bounded = unstable & (status == "bounded")
    out = {
        "model": item.name,
        "kind": kind,
        "parameter": COUPLED_MAP_KINDS[kind],
        "cells": int(len(status)),
        "unstable_cells": int(unstable.sum()),
        "status_of_unstable": {str(k): int(v) for k, v in zip(*np.unique(status[unstable], return_counts=True))},
        "flutter_coefficient": flutter,
        "stable_checks": decay,
        "stable_checks_all_decay": bool(all(d["decays"] for d in decay)),
        "simulated_time_s": float(np.nansum(np.asarray(columns["t_end_s"], dtype=float))),
    }
    if bounded.any():
        k = int(np.flatnonzero(bounded)[np.argmax(largest[bounded])])
        out["loudest_bounded"] = {
            "delay_s": float(columns["delay_s"][k]),
            "parameter_value": float(columns["parameter_value"][k]),
            "amplitude_m": {n: float(amp[k, d]) for d, n in enumerate(names)},
            "freq_hz": float(columns["freq_hz"][k]),
        }
    if kind == "preload" and bounded.any():  # at each delay the bounded cycle scales with N0: amplitude / N0 even
        ratio = largest / np.asarray(columns["parameter_value"], dtype=float)
        delays = np.asarray(columns["delay_s"], dtype=float)
        spreads = []
        for tau in np.unique(delays[bounded]):
            r = ratio[bounded & (delays == tau)]
            if len(r) >= 2:
                spreads.append(float((r.max() - r.min()) / r.mean()))
        out["amplitude_per_preload_spread_rel"] = max(spreads) if spreads else None
    return out
