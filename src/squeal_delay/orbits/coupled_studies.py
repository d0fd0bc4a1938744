"""The pipeline's limit cycles of a coupled model (beyond the paper): for each model of the models sheet whose file
names contacts, the branches of orbits over the delay at the file's friction coefficient (those born at the exact
chart's crossings, and the one through the orbit a run settles on at the sheet's run delay), their band edges and
changes of stability, and that orbit checked against the pipeline's own run with contact separation.
"""

from __future__ import annotations

import math

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.orbits.coupled_collocation import coupled_problem
from squeal_delay.orbits.coupled_continuation import COUPLED_BRANCH_COLUMNS, coupled_branch_rows, delay_branches
from squeal_delay.orbits.coupled_guesses import run_orbit_state
from squeal_delay.orbits.coupled_orbit import coupled_periodic_orbit
from squeal_delay.orbits.coupled_spec import CoupledOrbitSpec

__all__ = ["CoupledOrbitSpec", "branch_columns", "change_kind", "orbit_branch_study", "run_check"]


def branch_columns(dof_names, contact_names) -> list[str]:
    """The columns of the branch table: :data:`COUPLED_BRANCH_COLUMNS`, then the
    per-DOF amplitudes and the per-contact open shares."""
    return (
        list(COUPLED_BRANCH_COLUMNS)
        + [f"amplitude_{n}_m" for n in dof_names]
        + [f"open_fraction_{c}" for c in contact_names]
    )


def change_kind(point) -> str:
    """fold, period_doubling or torus: by the multiplier of modulus ``floquet_max_abs`` (the critical one). At a
    fold it meets the trivial multiplier at 1, and the discretization splits the pair into 1 +- i delta (delta
    about 1e-5 at the bundled model's fold): a multiplier within 1e-3 of +1 or -1 is taken as real."""
    mu = np.array(point.multipliers)
    crit = complex(mu[np.argmin(np.abs(np.abs(mu) - point.floquet_max_abs))])
    if abs(crit - 1.0) < 1e-3:
        return "fold"
    if abs(crit + 1.0) < 1e-3:
        return "period_doubling"
    if abs(crit.imag) < 1e-6 * max(1.0, abs(crit)):
        return "fold" if crit.real > 0 else "period_doubling"
    return "torus"


def orbit_branch_study(sheet_model, spec: CoupledOrbitSpec, progress=None):
    """The branches over (first_delay_fraction tau_max, tau_max] of a models sheet's model
    (:class:`squeal_delay.model.sheet.SheetModel`) with contacts: (rows of the branch table, summary, waveform
    columns of the orbit at the run delay; the last empty without a run delay or an orbit there)."""
    read = sheet_model.file
    if not read.contacts:
        raise InputError(f"{read.path} names no contacts: it has no orbits with contact separation", parameter="model")
    pr, mu = coupled_problem(read.model, read.contacts, read.friction)
    start = spec.first_delay_fraction * sheet_model.tau_max_s
    through = sheet_model.run_delay_s
    settled = None if through is None else run_orbit_state(read, through)  # once, for the branch and the orbit
    branches = delay_branches(
        read, start, sheet_model.tau_max_s, through, spec.max_step, progress, through_state=settled
    )
    rows = coupled_branch_rows(branches, pr.dof_names, pr.contact_names)
    summary = {
        "model": sheet_model.name,
        "friction_coefficient": mu,
        "delay_from_s": start,
        "delay_to_s": sheet_model.tau_max_s,
        "dof_names": list(pr.dof_names),
        "contact_names": list(pr.contact_names),
        "branches": [
            {
                "branch": i,
                "born_at_delay_s": b.birth,
                "birth_freq_hz": b.birth_freq_hz,
                "begins": b.begins,
                "ends": b.end,
                "orbits": len(b.points),
                "stable_orbits": sum(p.stable for p in b.points),
                "band_edges_s": [e.delay_s for e in b.edges],
                "stability_changes": [
                    {"delay_s": c.delay_s, "freq_hz": c.freq_hz, "kind": change_kind(c)} for c in b.changes
                ],
            }
            for i, b in enumerate(branches, start=1)
        ],
    }
    stable = [p.delay_s for b in branches for p in b.points if p.stable]
    summary["stable_delays_s"] = [min(stable), max(stable)] if stable else None
    summary["band_edges_s"] = sorted(e.delay_s for b in branches for e in b.edges)
    summary["bounded_band_edges_s"] = sorted(e.delay_s for b in branches for e in _stable_edges(b))
    waveform = {}
    if through is not None:
        orbit = coupled_periodic_orbit(read, through, spec.waveform_points, settled=settled)
        summary["orbit"] = orbit.as_dict()
        if orbit.point is not None:
            waveform = {"t_s": orbit.t_s} | {f"x_{n}_m": orbit.x_m[:, k] for k, n in enumerate(orbit.dof_names)}
    return rows, summary, waveform


def _stable_edges(branch):
    """The edges of ``branch`` that its stable orbits reach: where the bounded squeal ends (the orbit next to the
    edge is stable), not where an unstable branch's amplitude grows without bound."""
    out = []
    if len(branch.points) > 1:
        if branch.end == "edge" and branch.points[-2].stable:
            out.append(branch.points[-1])
        if branch.begins == "edge" and branch.points[1].stable:
            out.append(branch.points[0])
    return out


def run_check(orbit: dict, runs: dict) -> dict | None:
    """The orbit at the run delay beside the pipeline's run with contact separation there (``runs``: the run
    summary, :func:`squeal_delay.simulation.coupled_studies.run_summary`): per DOF the largest |x| of each, and the
    pitch, with their relative differences; None where either is missing."""
    contact = runs.get("contact")
    if orbit.get("status") != "orbit" or contact is None:
        return None
    peaks = {n: max(abs(orbit["x_max_m"][n]), abs(orbit["x_min_m"][n])) for n in orbit["x_max_m"]}
    if not all(math.isfinite(v) for v in peaks.values()):
        return None
    run_peaks = contact["amplitude_m"]
    out = {
        "orbit_peak_abs_x_m": peaks,
        "run_peak_abs_x_m": run_peaks,
        "peak_rel_error": max(abs(peaks[n] - run_peaks[n]) / run_peaks[n] for n in peaks),
        "run_settled": contact["settled"],
        "run_amplitude_change_rel": contact["amplitude_change_rel"],
    }
    if contact.get("pitch_hz"):
        out["pitch_rel_error"] = abs(orbit["freq_hz"] - contact["pitch_hz"]) / orbit["freq_hz"]
    return out
