"""The bounded bands of delay: their exact edges, the describing function's edge beside them, the branch tables,
the checks against simulation, and the edges over the coupling axis of a map.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from squeal_delay.errors import OrbitSolveError
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.orbits.collocation import _one_blas_thread, _solve
from squeal_delay.orbits.continuation import Branch, _birth_state, _continue, _fixed_parameter_solve
from squeal_delay.orbits.orbit import _df_x_max, periodic_orbit
from squeal_delay.orbits.points import OrbitPoint, _Scale, _summary, check_delay_periods
from squeal_delay.progress import Step
from squeal_delay.simulation.simulate import STATUS, simulate_summaries
from squeal_delay.stability.direct import analyse

#: Columns of :func:`band_edge_rows`.
BAND_COLUMNS = (
    "parameter",
    "birth",
    "birth_freq_hz",
    "stable_at_birth",
    "band_start_kind",
    "band_start",
    "end",
    "end_value",
    "end_freq_hz",
    "df_edge",
    "df_edge_error",
    "df_edge_error_rel",
)


def describing_function_edge(branch: Branch, mode, delay_s: float | None = None) -> float | None:
    """Where the describing function puts the end of ``branch``: amplitude -> infinity where N(A) -> k_n / 2,
    i.e. where the model with coupling k_n / 2 crosses, on the branch's side of its birth.

    In delay: the nearest crossing of the k_n / 2 model beyond the birth, in the direction the branch runs. In
    coupling (fixed delay): the critical frequency does not depend on the coupling, so the edge is at twice the
    birth's coupling."""

    if branch.parameter == "coupling":
        return 2.0 * branch.birth
    if not branch.points:
        return None
    rightward = branch.points[-1].delay_s > branch.birth
    half = ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, mode.coupling_per_s2 / 2)
    reach = 2.0 * max(p.delay_s for p in branch.points) + 1e-3
    crossings = analyse(half, reach).crossings
    if rightward:
        later = [c.delay_s for c in crossings if c.delay_s > branch.birth and c.unstable_after > c.unstable_before]
        return min(later) if later else None
    earlier = [c.delay_s for c in crossings if c.delay_s < branch.birth and c.unstable_after < c.unstable_before]
    return max(earlier) if earlier else None


def stable_band(branch: Branch):
    """The first stretch of a branch where its orbits are stable, the bounded squeal: ``(start_kind, start,
    end_kind, end)`` with the kinds ``birth``, a bifurcation's kind (``torus``, ``fold``, ``period_doubling``),
    ``edge`` or the continuation's end, and the OrbitPoints there; None if no orbit of the branch is stable.

    A branch born unstable (its equilibrium has other unstable roots) may become stable at a bifurcation: its
    band starts there."""
    pts = branch.points
    value = (lambda p: p.delay_s) if branch.parameter == "delay" else (lambda p: p.coupling_per_s2)

    def located(k):  # the bifurcation located between points k - 1 and k
        lo, hi = sorted((value(pts[k - 1]), value(pts[k])))
        pad = 1e-9 * max(abs(lo), abs(hi))
        for f in branch.bifurcations:
            if f.kind != "edge" and lo - pad <= value(f.point) <= hi + pad:
                return f.kind, f.point
        return "stability change", pts[k]

    first = next((k for k, p in enumerate(pts) if p.stable and p.eps > 0), None)
    if first is None:
        return None
    start_kind, start = ("birth", pts[0]) if first == 0 else located(first)
    for k in range(first, len(pts)):
        if pts[k].eps == 0:
            return start_kind, start, "edge", pts[k]
        if not pts[k].stable:
            return (start_kind, start, *located(k))
    return start_kind, start, branch.end, pts[-1]


def band_end(branch: Branch) -> tuple[str, OrbitPoint | None]:
    """Where the bounded, stable squeal of a branch ends (:func:`stable_band`); ``("unstable", first point)`` if
    no orbit of the branch is stable."""
    if not branch.points:
        return "failed", None
    band = stable_band(branch)
    if band is None:
        return "unstable", branch.points[0]
    return band[2], band[3]


def band_edge_rows(branches, mode) -> list[dict]:
    """One row per branch (:data:`BAND_COLUMNS`): the birth, where the stable squeal starts and ends and how
    (:func:`stable_band`), and the describing function's edge with its error (df_edge - end, in the parameter's
    unit, and relative to the band's exact width; for a band that starts at its birth)."""
    rows = []
    for b in branches:
        kind, point = band_end(b)
        band = stable_band(b) if b.points else None
        value = start = None
        if point is not None:
            value = point.delay_s if b.parameter == "delay" else point.coupling_per_s2
        if band is not None:  # a band from the birth starts at the crossing itself
            start = (
                b.birth
                if band[0] == "birth"
                else band[1].delay_s
                if b.parameter == "delay"
                else band[1].coupling_per_s2
            )
        df = describing_function_edge(b, mode)
        born = band is not None and band[0] == "birth"  # the describing function's edge is that of a band from birth
        err = None if (df is None or value is None or not born) else df - value
        width = None if value is None or start is None else value - start
        rows.append(
            {
                "parameter": b.parameter,
                "birth": b.birth,
                "birth_freq_hz": b.birth_freq_hz,
                "stable_at_birth": bool(b.points and b.points[0].stable),
                "band_start_kind": None if band is None else band[0],
                "band_start": start,
                "end": kind,
                "end_value": value,
                "end_freq_hz": None if point is None else point.freq_hz,
                "df_edge": df,
                "df_edge_error": err,
                "df_edge_error_rel": None if err is None or not width else err / abs(width),
            }
        )
    return rows


def branch_rows(branches, scale_mode, contact, points: int | None = None, within=None) -> list[dict]:
    """The rows of :data:`BRANCH_COLUMNS` (plus ``coupling_per_s2`` and ``branch``, 1-based) of every branch,
    with the describing function's x_max at each point. ``points`` resamples every branch at that many evenly
    spaced parameter values over its range, or the part of it ``within`` (lo, hi) in SI units (each orbit solved
    there, multipliers included)."""
    scale = _Scale.of(scale_mode, contact)
    rows = []
    for i, b in enumerate(branches, start=1):
        pts = b.points if points is None else _resampled(b, scale, points, within)
        for p in pts:
            sc = _Scale(scale.omega_n, scale.zeta, p.coupling_per_s2, scale.floor_m_s2)
            rows.append(
                {
                    "delay_s": p.delay_s,
                    "period_s": p.period_s,
                    "freq_hz": p.freq_hz,
                    "x_max_m": p.x_max_m,
                    "x_min_m": p.x_min_m,
                    "open_fraction": p.open_fraction,
                    "floquet_max_abs": p.floquet_max_abs,
                    "stable": p.stable,
                    "df_x_max_m": _df_x_max(sc, p.delay_s, p.freq_hz),
                    "coupling_per_s2": p.coupling_per_s2,
                    "branch": i,
                }
            )
    return rows


@_one_blas_thread
def _resampled(branch: Branch, scale: _Scale, count: int, within=None) -> list[OrbitPoint]:
    """The branch's orbits at ``count`` evenly spaced values of its parameter between its first and last point,
    or the part of that span within (lo, hi) (SI); where it folds, the first solution in continuation order."""
    param = branch.parameter
    states = [s for s in branch.states if s.eps > 0]
    if len(states) < 2:
        return list(branch.points)
    values = np.array([getattr(s, param) for s in states])
    lo, hi = values.min(), values.max()
    if within is not None:
        factor = scale.omega_n if param == "delay" else 1.0 / scale.omega_n**2
        lo, hi = max(lo, within[0] * factor), min(hi, within[1] * factor)
        if lo > hi:
            return []
    targets = np.linspace(lo, hi, count)
    out = []
    sc = scale if param == "delay" else scale.with_coupling(branch.birth)
    for v in targets:
        idx = next((i for i in range(len(values) - 1) if (values[i] - v) * (values[i + 1] - v) <= 0), None)
        if idx is None:
            continue
        a = states[idx] if abs(values[idx] - v) <= abs(values[idx + 1] - v) else states[idx + 1]
        try:
            out.append(_summary(_fixed_parameter_solve(a, scale.zeta, param, float(v)), sc))
        except OrbitSolveError:
            continue
    return out


#: Columns of :func:`band_checks`.
CHECK_COLUMNS = (
    "branch",
    "parameter_value",
    "status",
    "amplitude_m",
    "freq_hz",
    "t_end_s",
    "orbit_amplitude_m",
    "orbit_freq_hz",
    "orbit_floquet_max_abs",
)


#: Columns of the band-edge table (keys of :func:`branch_meta`).
EDGE_TABLE_COLUMNS = (
    "parameter",
    "branch",
    "birth",
    "birth_freq_hz",
    "stable_at_birth",
    "band_start_kind",
    "band_start",
    "band_end",
    "band_end_value",
    "band_end_freq_hz",
    "df_edge",
    "df_edge_error",
    "df_edge_error_rel",
    "largest_trivial_multiplier_error",
)


def branch_meta(branches, mode) -> list[dict]:
    """What the pipeline records of each branch beside its rows: birth, bifurcations, end, the band's end and the
    describing function's edge (JSON-ready)."""
    out = []
    for (i, b), row in zip(enumerate(branches, start=1), band_edge_rows(branches, mode)):
        value = (lambda p: p.delay_s) if b.parameter == "delay" else (lambda p: p.coupling_per_s2)
        out.append(
            {
                "branch": i,
                "parameter": b.parameter,
                "birth": b.birth,
                "birth_freq_hz": b.birth_freq_hz,
                "end": b.end,
                "orbits": len(b.points),
                "stable_at_birth": row["stable_at_birth"],
                "band_start_kind": row["band_start_kind"],
                "band_start": row["band_start"],
                "band_end": row["end"],
                "band_end_value": row["end_value"],
                "band_end_freq_hz": row["end_freq_hz"],
                "df_edge": row["df_edge"],
                "df_edge_error": row["df_edge_error"],
                "df_edge_error_rel": row["df_edge_error_rel"],
                "largest_trivial_multiplier_error": max((p.trivial_multiplier_error for p in b.points), default=None),
                "bifurcations": [
                    {
                        "kind": f.kind,
                        "value": value(f.point),
                        "freq_hz": f.point.freq_hz,
                        "multiplier": None if f.multiplier is None else [f.multiplier.real, f.multiplier.imag],
                    }
                    for f in b.bifurcations
                ],
            }
        )
    return out


def band_checks(mode, contact, meta, count: int, dt_s: float, duration_s: float, excitation, delay_s=None):
    """Long simulations (the map's engine, :func:`squeal_delay.simulation.simulate.simulate_summaries`) at
    ``count`` evenly
    spaced parameter values inside the stable band of every branch of ``meta`` (:func:`branch_meta`) that has
    one, beside the orbit there (:func:`periodic_orbit`). A coupling branch is at the fixed ``delay_s``.

    The run settles when four 5 ms windows agree to 1e-5 (which needs a step well below the pipeline's 1e-5 s:
    the kink of max() makes the engine's settled peaks jitter by about 1e-4 there, 1e-6 at 1e-6 s); the bound is
    1e6 times the opening amplitude (so that the large orbits near the band's edge are not taken for unbounded
    growth)."""

    rows = []
    floor = contact.friction_coefficient * contact.normal_force_N / contact.modal_mass_kg
    for b in meta:
        if b["band_start"] is None or b["band_end"] in ("unstable", "failed") or count == 0:
            continue
        values = b["band_start"] + (b["band_end_value"] - b["band_start"]) * (np.arange(count) + 0.5) / count
        if b["parameter"] == "delay":
            delays = values
            modes = [mode] * count
        else:
            delays = np.full(count, delay_s)
            modes = [ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(v)) for v in values]
        arrays = ModeArrays.of(*modes)
        res = simulate_summaries(
            arrays,
            np.full(count, -floor),
            delays,
            np.full(count, duration_s),
            dt_s,
            excitation,
            1e6 * floor / np.abs(arrays.coupling_per_s2),
            0.005,
            1e-5,
        )
        for k, v in enumerate(values):
            p = periodic_orbit(modes[k], float(delays[k]), contact).point
            rows.append(
                {
                    "branch": b["branch"],
                    "parameter_value": float(v),
                    "status": STATUS[int(res["status"][k])],
                    "amplitude_m": float(res["amplitude_m"][k]),
                    "freq_hz": float(res["freq_hz"][k]),
                    "t_end_s": float(res["t_end_s"][k]),
                    "orbit_amplitude_m": None if p is None else max(p.x_max_m, -p.x_min_m),
                    "orbit_freq_hz": None if p is None else p.freq_hz,
                    "orbit_floquet_max_abs": None if p is None else p.floquet_max_abs,
                }
            )
    return rows


#: Columns of :func:`band_edges_over_coupling`.
AXIS_EDGE_COLUMNS = (
    "coupling_per_s2",
    "birth_delay_s",
    "birth_freq_hz",
    "direction",
    "stable_at_birth",
    "end",
    "edge_delay_s",
    "edge_freq_hz",
    "df_edge_delay_s",
)


@_one_blas_thread
def band_edges_over_coupling(mode, contact, couplings, tau_min_s: float, tau_max_s: float, progress=None) -> list[dict]:
    """For every k_n of ``couplings`` (1/s^2, in order), every branch born at a crossing in [tau_min_s, tau_max_s]
    and where it ends with infinite amplitude (eps = 0, solved directly), beside the describing function's edge.

    The edge of a branch is continued from one k_n to the next (one Newton solve from the previous edge); a
    branch seen for the first time is traced from its birth. The edge is the band's end unless the orbit loses
    stability before it (a fold, period doubling or torus: ``orbit-branch`` lists those). ``direction`` says on
    which side of its birth the branch lies (``up``: larger delays); ``stable_at_birth`` whether the equilibrium
    has no other unstable root there (else the orbit is born unstable); ``end`` is ``edge``, or where a branch that
    does not reach eps = 0 ends (``birth``: at another crossing, the whole lobe between them bounded). Couplings
    with |k_n| >= omega_n^2 are skipped (:func:`check_orbit_coupling`)."""

    check_delay_periods(tau_max_s, mode.natural_frequency_hz)
    rows = []
    previous: dict = {}
    for n, kn in enumerate(couplings):
        m = ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(kn))
        if abs(kn) >= m.natural_frequency_rad_s**2:  # outside the solver's domain (check_orbit_coupling)
            previous = {}
            continue
        scale = _Scale.of(m, contact)
        crossings = [c for c in analyse(m, tau_max_s).crossings if c.delay_s >= tau_min_s]
        half = {
            c.delay_s: c
            for c in analyse(
                ModeParameters(mode.natural_frequency_hz, mode.damping_ratio, float(kn) / 2), 2 * tau_max_s + 1e-3
            ).crossings
        }
        current = {}
        families = sorted({round(c.omega_rad_s, 6) for c in crossings}, reverse=True)
        for c in crossings:
            key = (families.index(round(c.omega_rad_s, 6)), c.root_tendency, c.sequence_index)
            edge, end = None, "failed"
            if key in previous:
                try:
                    edge = _solve(replace(previous[key], coupling=scale.k), scale.zeta, ("period", "delay"))
                    end = "edge"
                except OrbitSolveError:
                    edge = None
            if edge is None:
                try:
                    start = _birth_state(scale, "delay", c.delay_s, c.omega_rad_s, 0.0)
                    states, _, _, end = _continue(
                        start,
                        scale,
                        "delay",
                        0.0,
                        2 * tau_max_s * scale.omega_n,
                        max_step=0.4,
                        first_step=0.05,
                        summaries=False,
                    )
                    edge = states[-1] if end == "edge" else None
                except OrbitSolveError:
                    edge, end = None, "failed"
            rightward = c.unstable_after > c.unstable_before
            if rightward:
                df = min(
                    (t for t, h in half.items() if t > c.delay_s and h.unstable_after > h.unstable_before), default=None
                )
            else:
                df = max(
                    (t for t, h in half.items() if t < c.delay_s and h.unstable_after < h.unstable_before), default=None
                )
            if edge is not None:
                current[key] = edge
            rows.append(
                {
                    "coupling_per_s2": float(kn),
                    "birth_delay_s": c.delay_s,
                    "birth_freq_hz": c.freq_hz,
                    "direction": "up" if rightward else "down",
                    # born from an equilibrium with no other unstable root: the orbit is stable at its birth
                    "stable_at_birth": (c.unstable_after if rightward else c.unstable_before) == 2,
                    "end": end,
                    "edge_delay_s": None if edge is None else edge.delay / scale.omega_n,
                    "edge_freq_hz": None if edge is None else scale.omega_n / edge.period,
                    "df_edge_delay_s": df,
                }
            )
        previous = current
        if progress is not None and (n + 1) % 20 == 0:
            progress(Step(f"{n + 1}/{len(couplings)} couplings", n + 1, len(couplings)))
    return rows


def read_axis_edges(path) -> list[dict]:
    """The rows of a :data:`AXIS_EDGE_COLUMNS` CSV as :func:`band_edges_over_coupling` returned them."""
    import csv

    text = {"direction", "end"}
    with open(path, newline="", encoding="utf-8") as handle:
        return [
            {
                k: None if v == "" else v if k in text else (v == "true") if k == "stable_at_birth" else float(v)
                for k, v in row.items()
            }
            for row in csv.DictReader(handle)
        ]
