"""The propensity map's cells as periodic orbits: every cell's orbit beside its simulation, the summary of the
orbit map, and the exact band edges over the map's coupling axis.
"""

from __future__ import annotations

import math

import numpy as np

from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.orbits.points import MAX_DELAY_PERIODS
from squeal_delay.orbits.rows import orbits_along_delays
from squeal_delay.simulation.inputs import ContactSeparation
from squeal_delay.simulation.maps import MapSpec, _map_rows, map_axes
from squeal_delay.stability.direct import (
    unstable_count_grid,
)

__all__ = ["ORBIT_MAP_COLUMNS", "map_orbit_cells", "orbit_map_summary", "band_edges_vs_map"]


#: Columns of :func:`map_orbit_cells`: each cell's periodic orbit (squeal_delay.orbits) beside its simulation.
ORBIT_MAP_COLUMNS = (
    "cell",
    "orbit_status",
    "orbit_amplitude_m",
    "orbit_freq_hz",
    "orbit_floquet_max_abs",
    "orbit_settle_s",
)


def map_orbit_cells(spec: MapSpec, base: ModeParameters, contact: ContactSeparation, cells: range) -> dict:
    """The periodic orbit of every given cell, computed directly (:func:`~squeal_delay.orbits.rows.orbits_along_delays`,
    row by row): ``orbit_status`` is ``equilibrium stable``, ``stable orbit``, ``unstable orbit``, ``no orbit`` or
    ``not computed`` (an unstable cell whose delay is past :data:`~squeal_delay.orbits.points.MAX_DELAY_PERIODS`, or
    whose |k_n| >= omega_n^2, outside the orbit solver's domain);
    the amplitude is max(x_max, -x_min) as the simulations' ``amplitude_m``; ``orbit_settle_s`` the time a
    simulation needs to come within the map's ``tol`` of a stable orbit from a unit distance (periods times
    ln(tol) / ln(floquet_max_abs)).

    A preload map's rows differ only in N0, which scales the orbit (positive homogeneity): its orbits are
    computed once, on the first row, and scaled."""
    values, delays = map_axes(spec)
    modes, force = _map_rows(spec, base, contact, values)
    idx = np.asarray(cells, dtype=np.int64)
    i, j = idx // spec.tau_points, idx % spec.tau_points
    n = len(idx)
    status = np.full(n, "equilibrium stable", dtype=object)
    amplitude, freq, fma, settle = (np.full(n, np.nan) for _ in range(4))
    cache = {}
    for row in np.unique(i):
        sel = np.nonzero(i == row)[0]
        kn = float(modes.coupling_per_s2[row])
        mode = ModeParameters(base.natural_frequency_hz, base.damping_ratio, kn)
        row_contact = ContactSeparation(float(force[row]), contact.friction_coefficient, contact.modal_mass_kg)
        counts = unstable_count_grid(delays[j[sel]], ModeArrays.of(mode))[0]
        beyond = delays[j[sel]] * base.natural_frequency_hz > MAX_DELAY_PERIODS  # past the orbit solver's reach
        beyond |= abs(kn) >= mode.natural_frequency_rad_s**2  # outside its domain (orbits.check_orbit_coupling)
        status[sel[beyond & (counts > 0)]] = "not computed"
        counts = np.where(beyond, 0, counts)
        key = (kn, tuple(j[sel]))
        if spec.parameter == "normal_force" and key in cache:
            ref_force, points = cache[key]
        else:
            points = orbits_along_delays(mode, row_contact, delays[j[sel]], counts)
            ref_force = float(force[row])
            cache[key] = (ref_force, points)
        scale = float(force[row]) / ref_force
        for k, count, p in zip(sel, counts, points):
            if count == 0:
                continue
            if p is None:
                status[k] = "no orbit"
                continue
            status[k] = "stable orbit" if p.stable else "unstable orbit"
            amplitude[k] = scale * max(p.x_max_m, -p.x_min_m)
            freq[k] = p.freq_hz
            fma[k] = p.floquet_max_abs
            if p.stable:
                settle[k] = p.period_s * math.log(spec.tol) / math.log(p.floquet_max_abs)
    return {
        "cell": idx,
        "orbit_status": status.astype(str),
        "orbit_amplitude_m": amplitude,
        "orbit_freq_hz": freq,
        "orbit_floquet_max_abs": fma,
        "orbit_settle_s": settle,
    }


def orbit_map_summary(columns: dict, orbit_columns: dict) -> dict:
    """The orbit computation against the simulations, cell by cell: a cross-table of the two verdicts, the
    amplitude and frequency agreement where both are bounded, and what the "not settled" cells are: a slowly
    attracting stable orbit (its settling time beyond the cell's run), no stable orbit, or something else; and
    the simulated "unbounded" cells that have a stable orbit all the same."""
    if not np.array_equal(columns["cell"], orbit_columns["cell"]):
        raise ValueError("the map and its orbit table do not hold the same cells")
    sim, orb = columns["status"], orbit_columns["orbit_status"]
    cross = {}
    for a in np.unique(sim):
        for b in np.unique(orb):
            count = int(np.sum((sim == a) & (orb == b)))
            if count:
                cross[f"{a} / {b}"] = count
    both = (sim == "bounded") & (orb == "stable orbit")
    amp_err = np.abs(columns["amplitude_m"][both] / orbit_columns["orbit_amplitude_m"][both] - 1)
    freq_err = np.abs(columns["freq_hz"][both] / orbit_columns["orbit_freq_hz"][both] - 1)
    not_settled = sim == "not settled"
    slow = not_settled & (orb == "stable orbit")
    settle = orbit_columns["orbit_settle_s"]
    beyond = slow & (settle > columns["max_duration_s"])
    none = not_settled & np.isin(orb, ["no orbit", "unstable orbit"])
    above_bound = (sim == "unbounded") & (orb == "stable orbit")

    def stats(err):
        return {
            "cells": int(len(err)),
            "median": float(np.median(err)) if len(err) else None,
            "p95": float(np.percentile(err, 95)) if len(err) else None,
            "max": float(np.max(err)) if len(err) else None,
        }

    mult = orbit_columns["orbit_floquet_max_abs"][both]
    by_multiplier = {}
    for lo, hi in ((0.0, 0.9), (0.9, 0.98), (0.98, 1.0)):
        sel = (mult > lo) & (mult <= hi)
        by_multiplier[f"{lo:g}-{hi:g}"] = stats(amp_err[sel])
    return {
        "cells": int(len(sim)),
        "simulation_vs_orbit": cross,
        "bounded_amplitude_rel_error": stats(amp_err),
        "bounded_amplitude_rel_error_by_largest_multiplier": by_multiplier,
        "bounded_frequency_rel_error": stats(freq_err),
        "not_settled": {
            "cells": int(not_settled.sum()),
            "slowly_attracting_stable_orbit": int(slow.sum()),
            "of_which_settling_time_beyond_the_run": int(beyond.sum()),
            "no_stable_orbit": int(none.sum()),
            "other": int(not_settled.sum() - slow.sum() - none.sum()),
        },
        "simulated_unbounded_with_stable_orbit": int(above_bound.sum()),
        "simulated_bounded_without_stable_orbit": int(((sim == "bounded") & (orb != "stable orbit")).sum()),
    }


def band_edges_vs_map(edge_rows, columns: dict) -> dict:
    """Where the simulations stop settling against the exact band edges
    (:func:`squeal_delay.orbits.bands.band_edges_over_coupling` over the map's k_n values): for every branch stable at
    its birth with an edge, the cells of its row between birth and edge (inside the band) and the cells past the
    edge up to where the equilibrium is stable again (outside; cells between the birth and edge of another branch
    excepted), by simulated status; and the cells whose verdict contradicts the edge (bounded past it)."""
    values = np.unique(columns["parameter_value"])
    delays = np.unique(columns["delay_s"])
    status = np.asarray(columns["status"]).reshape(len(values), len(delays))
    counts = np.asarray(columns["unstable_roots"]).reshape(len(values), len(delays))
    inside: dict[str, int] = {}
    outside: dict[str, int] = {}
    contradictions = []
    row_of = {r["coupling_per_s2"]: int(np.argmin(np.abs(values - r["coupling_per_s2"]))) for r in edge_rows}
    in_any = np.zeros(status.shape, dtype=bool)  # between the birth and the edge of some branch of the row
    for r in edge_rows:
        far = r["edge_delay_s"] if r["end"] == "edge" else None
        if far is None:
            continue
        lo, hi = sorted((r["birth_delay_s"], far))
        in_any[row_of[r["coupling_per_s2"]]] |= (delays > lo) & (delays < hi)
    for r in edge_rows:
        if r["end"] != "edge" or r["edge_delay_s"] is None or not r["stable_at_birth"]:
            continue
        i = row_of[r["coupling_per_s2"]]
        lo, hi = sorted((r["birth_delay_s"], r["edge_delay_s"]))
        band = (delays > lo) & (delays < hi)
        # past the edge: the unstable cells beyond it, up to where the equilibrium is stable again
        past = np.zeros(len(delays), dtype=bool)
        order = np.nonzero(delays > hi)[0] if r["direction"] == "up" else np.nonzero(delays < lo)[0][::-1]
        for j in order:
            if counts[i, j] == 0:
                break
            past[j] = not in_any[i, j]
        for mask, tally in ((band, inside), (past, outside)):
            for st in status[i][mask]:
                tally[str(st)] = tally.get(str(st), 0) + 1
        for j in np.nonzero(past & (status[i] == "bounded"))[0]:
            contradictions.append(
                {"coupling_per_s2": float(values[i]), "delay_s": float(delays[j]), "edge_delay_s": r["edge_delay_s"]}
            )
    edges = [r for r in edge_rows if r["end"] == "edge" and r["stable_at_birth"]]
    df_err = [abs(r["edge_delay_s"] - r["df_edge_delay_s"]) for r in edges if r["df_edge_delay_s"] is not None]
    return {
        "branches": len(edge_rows),
        "branches_stable_at_birth_with_an_edge": len(edges),
        "cells_inside_bands": inside,
        "cells_past_edges": outside,
        "bounded_cells_past_an_edge": contradictions,
        "describing_function_edge_error_s": {
            "median": float(np.median(df_err)) if df_err else None,
            "max": float(np.max(df_err)) if df_err else None,
        },
    }
