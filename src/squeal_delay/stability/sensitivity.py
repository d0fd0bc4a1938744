"""Sensitivity of the minimum destabilizing delay to the mode parameters (paper Sec. 3.2-3.4, Figs 7-10).

One parameter is swept while the others keep a base mode's values; tau* and the onset frequency come
from the closed form :func:`squeal_delay.stability.direct.minimum_delay`, vectorized over the whole sweep.

Analytic boundaries (derived here, tested in tests/stability/test_sensitivity.py)
---------------------------------------------------------------------------------
Crossings need a positive root omega^2 of ``omega^4 + (4 n^2 - 2 omega_n^2) omega^2 + omega_n^4 - k_n^2 = 0``.

* Instability at tau = 0: the delay-free polynomial ``s^2 + 2 n s + omega_n^2 - k_n`` has a root in
  Re s > 0 exactly when ``k_n > omega_n^2`` (its constant term is negative). At ``k_n = omega_n^2`` the root
  is s = 0 (marginal) for every delay.
* No crossing (stability independent of the delay), for |k_n| < omega_n^2: the product of the two
  omega^2 roots, ``omega_n^4 - k_n^2``, is positive, so they are both positive or both not. Both positive
  needs a real discriminant, ``k_n^2 >= 4 n^2 (omega_n^2 - n^2)``, and a positive sum, ``omega_n^2 > 2 n^2``.
  Hence for zeta = n / omega_n <= 1/sqrt(2) no delay destabilizes the mode when
  ``|k_n| < 2 n sqrt(omega_n^2 - n^2) = 2 zeta sqrt(1 - zeta^2) omega_n^2``, and for zeta > 1/sqrt(2) when
  ``|k_n| < omega_n^2``. At equality the double root touches the axis without crossing.

In each swept parameter these give:

* coupling: no crossing for |k_n| below ``2 zeta sqrt(1 - zeta^2) omega_n^2``, unstable at 0 above ``omega_n^2``;
* damping ratio: no crossing above ``zeta_c``, the root of ``2 zeta sqrt(1 - zeta^2) = |k_n| / omega_n^2``
  on (0, 1/sqrt(2)], i.e. ``zeta_c^2 = (1 - sqrt(1 - (k_n / omega_n^2)^2)) / 2`` (none if |k_n| >= omega_n^2);
* natural frequency: unstable at 0 below ``f_0 = sqrt(k_n) / (2 pi)`` (k_n > 0); no crossing above
  ``f_c = sqrt(|k_n| / (2 zeta sqrt(1 - zeta^2))) / (2 pi)`` (zeta <= 1/sqrt(2)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import InputError
from squeal_delay.io import atomic_path, write_columns, write_csv, write_json
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.stability.direct import crossing_delay_curves, minimum_delay, unstable_count_grid
from squeal_delay.stability.tables import rows_from_columns

__all__ = [
    "write_sweep",
    "SWEEP_PARAMETERS",
    "SWEEP_COLUMNS",
    "SweepSpec",
    "spaced_values",
    "sweep_values",
    "modes_along",
    "sweep",
    "no_crossing_coupling_per_s2",
    "boundaries",
    "trend_report",
    "EXPECTED_TRENDS",
    "sweep_summary",
    "rightmost_root_along_delay",
    "linear_fit",
    "chart_axes",
    "stability_chart",
    "StabilityChart",
    "stability_chart_of",
    "chart_from_spec",
    "mode_chart_axis",
    "chart_for_mode",
    "write_chart",
]

#: Swept parameter name -> (ModeParameters field, unit, CSV column of the swept values)
SWEEP_PARAMETERS = {
    "natural_frequency": ("natural_frequency_hz", "Hz", "natural_frequency_hz"),
    "damping_ratio": ("damping_ratio", "", "damping_ratio"),
    "coupling": ("coupling_per_s2", "1/s^2", "coupling"),
}

#: Columns of a sweep file after the swept parameter's own column.
SWEEP_COLUMNS = ("min_delay_s", "onset_freq_hz")


@dataclass(frozen=True)
class SweepSpec:
    """Values of one swept parameter: ``points`` values from ``start`` to ``stop``, linear or log spaced."""

    parameter: str
    start: float
    stop: float
    points: int
    spacing: str = "linear"

    def __post_init__(self) -> None:
        if self.parameter not in SWEEP_PARAMETERS:
            raise InputError(
                f"parameter must be one of {', '.join(SWEEP_PARAMETERS)}, got {self.parameter!r}", parameter="parameter"
            )
        if self.spacing not in ("linear", "log"):
            raise InputError(f"spacing must be 'linear' or 'log', got {self.spacing!r}", parameter="spacing")
        if self.points < 2:
            raise InputError(f"points must be >= 2, got {self.points}", parameter="points")
        if not (math.isfinite(self.start) and math.isfinite(self.stop) and self.start < self.stop):
            raise InputError(f"need finite start < stop, got {self.start!r}, {self.stop!r}", parameter="stop")
        if self.spacing == "log" and self.start <= 0:
            raise InputError(f"log spacing needs start > 0, got {self.start!r}", parameter="start")


def spaced_values(start: float, stop: float, points: int, spacing: str) -> np.ndarray:
    """``points`` values from ``start`` to ``stop``, ``spacing`` "linear" or "log"."""
    if spacing == "log":
        return np.geomspace(start, stop, points)
    return np.linspace(start, stop, points)


def sweep_values(spec: SweepSpec) -> np.ndarray:
    """The swept values of ``spec``."""
    return spaced_values(spec.start, spec.stop, spec.points, spec.spacing)


def modes_along(parameter: str, values, base: ModeParameters) -> ModeArrays:
    """The modes of a sweep: ``parameter`` takes ``values``, the other parameters keep ``base``'s."""
    field = SWEEP_PARAMETERS[parameter][0]
    args = {
        "natural_frequency_hz": base.natural_frequency_hz,
        "damping_ratio": base.damping_ratio,
        "coupling_per_s2": base.coupling_per_s2,
    }
    args[field] = np.asarray(values, dtype=float)
    return ModeArrays.from_parameters(**args)


def sweep(parameter: str, values, base: ModeParameters) -> dict[str, np.ndarray]:
    """tau* (s) and onset frequency (Hz) over ``values`` of ``parameter``, the rest from ``base``.

    Returns arrays keyed by the swept parameter's CSV column and :data:`SWEEP_COLUMNS`.
    """
    column = SWEEP_PARAMETERS[parameter][2]
    values = np.asarray(values, dtype=float)
    tau, onset = minimum_delay(modes_along(parameter, values, base))
    return {column: values, "min_delay_s": tau, "onset_freq_hz": onset}


def no_crossing_coupling_per_s2(natural_frequency_hz: float, damping_ratio: float) -> float:
    """|k_n| below which no delay destabilizes the mode (1/s^2): see the module docstring."""
    wn2 = (2.0 * math.pi * natural_frequency_hz) ** 2
    z = damping_ratio
    if z > 1.0 / math.sqrt(2.0):
        return wn2
    return 2.0 * z * math.sqrt(1.0 - z * z) * wn2


def boundaries(parameter: str, base: ModeParameters) -> list[dict]:
    """The analytic boundaries located in the swept ``parameter`` (others from ``base``).

    Each is ``{"kind": "no_crossing" | "unstable_at_zero_delay", "value": ..., "side": "below" | "above",
    "meaning": ...}``: the behaviour holds on that side of the value.
    """
    f, z, kn = base.natural_frequency_hz, base.damping_ratio, base.coupling_per_s2
    wn2 = (2.0 * math.pi * f) ** 2
    out = []
    if parameter == "coupling":
        b = no_crossing_coupling_per_s2(f, z)
        out.append(
            {
                "kind": "no_crossing",
                "value": b,
                "side": "below",
                "meaning": "|k_n| < 2 n sqrt(omega_n^2 - n^2): no delay destabilizes the mode",
            }
        )
        out.append(
            {
                "kind": "unstable_at_zero_delay",
                "value": wn2,
                "side": "above",
                "meaning": "k_n > omega_n^2: unstable already at tau = 0",
            }
        )
    elif parameter == "damping_ratio":
        c = abs(kn) / wn2
        if c < 1.0:
            zc = math.sqrt((1.0 - math.sqrt(1.0 - c * c)) / 2.0)
            out.append(
                {
                    "kind": "no_crossing",
                    "value": zc,
                    "side": "above",
                    "meaning": "2 zeta sqrt(1 - zeta^2) omega_n^2 > |k_n|: no delay destabilizes the mode",
                }
            )
    elif parameter == "natural_frequency":
        if kn > 0:
            out.append(
                {
                    "kind": "unstable_at_zero_delay",
                    "value": math.sqrt(kn) / (2.0 * math.pi),
                    "side": "below",
                    "meaning": "omega_n^2 < k_n: unstable already at tau = 0",
                }
            )
        if 0.0 < z <= 1.0 / math.sqrt(2.0) and kn != 0.0:
            fc = math.sqrt(abs(kn) / (2.0 * z * math.sqrt(1.0 - z * z))) / (2.0 * math.pi)
            out.append(
                {
                    "kind": "no_crossing",
                    "value": fc,
                    "side": "above",
                    "meaning": "2 zeta sqrt(1 - zeta^2) omega_n^2 > |k_n|: no delay destabilizes the mode",
                }
            )
    else:
        raise InputError(
            f"parameter must be one of {', '.join(SWEEP_PARAMETERS)}, got {parameter!r}", parameter="parameter"
        )
    return out


def _kind(value: float) -> str:
    if value == 0.0:
        return "zero"
    if math.isinf(value):
        return "inf"
    return "finite"


def trend_report(x, tau, expected: str) -> dict:
    """Where tau*(x) follows the ``expected`` trend ('increasing' or 'decreasing' with x) and where not.

    The sweep is split into segments of one kind (tau* = 0, finite, inf). Within finite segments every
    step is checked; a step against the trend is a ``violation``. A step between segments of different
    kinds is a ``break`` at an analytic boundary (entering or leaving instability at tau = 0, or
    delay-independent stability), with the reason. Returns a JSON-ready mapping.
    """
    if expected not in ("increasing", "decreasing"):
        raise InputError(f"expected must be 'increasing' or 'decreasing', got {expected!r}", parameter="expected")
    x = np.asarray(x, dtype=float)
    tau = np.asarray(tau, dtype=float)
    sign = 1.0 if expected == "increasing" else -1.0
    kinds = [_kind(float(t)) for t in tau]
    segments, violations, breaks = [], [], []
    start = 0
    for i in range(1, len(x) + 1):
        if i == len(x) or kinds[i] != kinds[start]:
            segments.append({"kind": kinds[start], "from": float(x[start]), "to": float(x[i - 1])})
            if i < len(x):
                reason = {
                    "zero": "tau* = 0 on one side: the model is unstable already at tau = 0 (k_n > omega_n^2)",
                    "inf": "tau* = inf on one side: no delay destabilizes the mode (no crossing frequency)",
                }
                side = kinds[i] if kinds[i] != "finite" else kinds[i - 1]
                t0, t1 = float(tau[i - 1]), float(tau[i])
                follows = (t1 - t0) * sign > 0
                breaks.append(
                    {
                        "between": [float(x[i - 1]), float(x[i])],
                        "from": t0,
                        "to": t1,
                        "follows_trend": bool(follows),
                        "reason": reason[side],
                    }
                )
            start = i
    finite = np.array([k == "finite" for k in kinds])
    with np.errstate(invalid="ignore"):  # inf - inf between two delay-independent points
        steps = np.diff(tau) * sign
    inside = finite[:-1] & finite[1:]
    for i in np.nonzero(inside & ~(steps > 0))[0]:
        violations.append({"between": [float(x[i]), float(x[i + 1])], "from": float(tau[i]), "to": float(tau[i + 1])})
    return {
        "expected": expected,
        "holds_within_segments": not violations,
        "segments": segments,
        "breaks": breaks,
        "violations": violations,
    }


#: The trend of tau* the paper reports for each swept parameter, with where it says so.
EXPECTED_TRENDS = {
    "natural_frequency": ("decreasing", "Sec. 3.2, Fig. 7, conclusion 2"),
    "damping_ratio": ("increasing", "Sec. 3.3, Fig. 9"),
    "coupling": ("decreasing", "Sec. 3.4, Fig. 10, conclusion 3"),
}


def write_sweep(spec: SweepSpec, base: ModeParameters, csv_path, json_path) -> dict:
    """Sweep ``spec`` around ``base`` (:func:`sweep`) and write the table (CSV: the swept column, then
    :data:`SWEEP_COLUMNS`) and its summary (JSON, :func:`sweep_summary`); returns the summary. What the
    pipeline's sweep rule and ``squeal-delay sweep`` write (Sec. 3.2-3.4, Figs 7-10)."""

    data = sweep(spec.parameter, sweep_values(spec), base)
    write_csv(csv_path, (SWEEP_PARAMETERS[spec.parameter][2], *SWEEP_COLUMNS), rows_from_columns(data))
    summary = sweep_summary(spec, base, data)
    write_json(json_path, summary)
    return summary


def sweep_summary(spec: SweepSpec, base: ModeParameters, data: dict[str, np.ndarray]) -> dict:
    """JSON-ready account of a sweep: its spec, the base mode, the boundaries in range, the trend report."""
    column = SWEEP_PARAMETERS[spec.parameter][2]
    expected, where = EXPECTED_TRENDS[spec.parameter]
    lo, hi = spec.start, spec.stop
    bounds = [dict(b, in_range=bool(lo <= b["value"] <= hi)) for b in boundaries(spec.parameter, base)]
    return {
        "parameter": spec.parameter,
        "column": column,
        "spec": {"start": spec.start, "stop": spec.stop, "points": spec.points, "spacing": spec.spacing},
        "base_mode": {
            "natural_frequency_hz": base.natural_frequency_hz,
            "damping_ratio": base.damping_ratio,
            "coupling_per_s2": base.coupling_per_s2,
        },
        "boundaries": bounds,
        "onset_minus_natural_hz": _onset_offset(spec.parameter, base, data),
        "paper_trend": {"expected": expected, "where": where},
        "trend": trend_report(data[column], data["min_delay_s"], expected),
    }


def _onset_offset(parameter: str, base: ModeParameters, data: dict[str, np.ndarray]) -> dict:
    """Onset frequency minus natural frequency (Hz) where defined: first, last, and whether its size
    shrinks along the sweep (Sec. 3.2 says it does as f_n rises)."""
    fn = (
        data["natural_frequency_hz"]
        if parameter == "natural_frequency"
        else np.full_like(data["min_delay_s"], base.natural_frequency_hz)
    )
    offset = data["onset_freq_hz"] - fn
    ok = np.isfinite(offset)
    if not ok.any():
        return {"first": None, "last": None, "size_shrinks": None}
    vals = offset[ok]
    with np.errstate(invalid="ignore"):
        shrinks = bool(np.all(np.diff(np.abs(vals)) < 0))
    return {"first": float(vals[0]), "last": float(vals[-1]), "size_shrinks": shrinks}


def rightmost_root_along_delay(mode: ModeParameters, start_s: float, stop_s: float, points: int) -> dict:
    """Frequency (Hz) and growth rate (1/s) of the rightmost root over delays (s), paper Sec. 4.1, Fig. 14.

    The rightmost root at ``start_s`` (collocation + Newton) is followed by continuation
    (:func:`squeal_delay.stability.spectrum.continue_root`) on ``points`` evenly spaced delays up to ``stop_s``.
    """
    from squeal_delay.stability.spectrum import continue_root, rightmost_roots

    delays = np.linspace(start_s, stop_s, points)
    start = rightmost_roots(mode, float(delays[0]), 1)[0].value
    roots = continue_root(mode, complex(start.real, abs(start.imag)), delays)
    return {
        "delay_s": delays,
        "freq_hz": np.array([r.freq_hz for r in roots]),
        "growth_rate_1_s": np.array([r.real for r in roots]),
    }


def linear_fit(x, y) -> dict:
    """Least-squares line y = slope x + intercept, its R^2 and largest absolute deviation (Fig. 14's claim)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    slope, intercept = np.polyfit(x, y, 1)
    resid = y - (slope * x + intercept)
    r2 = 1.0 - float(np.sum(resid**2) / np.sum((y - y.mean()) ** 2))
    return {
        "slope": float(slope),
        "intercept": float(intercept),
        "r_squared": r2,
        "max_abs_deviation": float(np.max(np.abs(resid))),
    }


def chart_axes(
    parameter: str, start: float, stop: float, points: int, spacing: str, tau_max_s: float, tau_points: int
) -> dict:
    """The axes of a stability chart: delays 0..tau_max_s (linear) and the parameter values."""
    values = spaced_values(start, stop, points, spacing)
    return {"delay_s": np.linspace(0.0, tau_max_s, tau_points), "parameter": parameter, "values": values}


def stability_chart(base: ModeParameters, axes: dict) -> np.ndarray:
    """Unstable-root counts over (parameter, delay): rows follow ``axes['values']``, columns ``axes['delay_s']``."""

    return unstable_count_grid(axes["delay_s"], modes_along(axes["parameter"], axes["values"], base))


@dataclass(frozen=True, eq=False)
class StabilityChart:
    """An exact stability chart and the crossing curves to draw over it.

    ``counts[i, j]`` is the number of roots in Re s > 0 at ``axis`` value i and delay j (delays 0..tau_max_s,
    ``tau_points`` of them); ``curves`` are ``(root_tendency, l, delays)`` over the axis values, from
    :func:`squeal_delay.stability.direct.crossing_delay_curves`; ``marked_delays_s`` are drawn on the base mode's line.
    """

    base: ModeParameters
    axis: SweepSpec
    tau_max_s: float
    tau_points: int
    counts: np.ndarray
    curves: list
    marked_delays_s: tuple[float, ...] = ()


def stability_chart_of(
    base: ModeParameters, axis: SweepSpec, tau_max_s: float, tau_points: int, marked_delays_s=()
) -> StabilityChart:
    """The chart of ``base`` over ``axis`` (the swept parameter's values) and delays 0..tau_max_s."""

    modes = modes_along(axis.parameter, sweep_values(axis), base)
    counts = unstable_count_grid(np.linspace(0.0, tau_max_s, tau_points), modes).astype(np.int16)
    curves = crossing_delay_curves(modes, tau_max_s)
    return StabilityChart(base, axis, tau_max_s, tau_points, counts, curves, tuple(marked_delays_s))


def chart_from_spec(base: ModeParameters, spec) -> StabilityChart:
    """The chart of a :class:`squeal_delay.pipeline.specs.ChartSpec` for ``base``."""
    return stability_chart_of(base, spec.axis, spec.tau_max_s, spec.tau_points, spec.marked_delays_s)


def mode_chart_axis(mode: ModeParameters, factor: float, points: int) -> SweepSpec:
    """The k_n axis of a mode's own chart: k_n / factor .. k_n * factor, log spaced (linear, and across
    -omega_n^2 .. omega_n^2 for k_n = 0, where k_n <= 0)."""
    kn = mode.coupling_per_s2
    if kn > 0:
        return SweepSpec("coupling", kn / factor, kn * factor, points, "log")
    if kn < 0:
        return SweepSpec("coupling", kn * factor, kn / factor, points, "linear")
    wn2 = mode.natural_frequency_rad_s**2
    return SweepSpec("coupling", -wn2, wn2, points, "linear")


def chart_for_mode(mode: ModeParameters, sheet_spec) -> StabilityChart:
    """A mode's own chart over (tau, k_n) around its k_n, delays up to ``tau_max_periods`` natural periods
    (settings from a :class:`squeal_delay.pipeline.specs.ModeSheetSpec`)."""
    axis = mode_chart_axis(mode, sheet_spec.chart_coupling_factor, sheet_spec.chart_coupling_points)
    tau_max = sheet_spec.tau_max_periods / mode.natural_frequency_hz
    return stability_chart_of(mode, axis, tau_max, sheet_spec.chart_tau_points)


def write_chart(chart: StabilityChart, counts_npy, axes_json, curves_parquet) -> None:
    """Write a chart: counts as .npy (int16), axes and summary as JSON, crossing curves as Parquet (long form:
    one row per curve and axis value, with the curve's root tendency and index l)."""

    with atomic_path(counts_npy, suffix=".npy") as tmp:
        np.save(tmp, chart.counts, allow_pickle=False)
    a = chart.axis
    base = chart.base
    write_json(
        axes_json,
        {
            "parameter": a.parameter,
            "rows": "parameter values (index 0 = first value)",
            "columns": "delays in s",
            "delay_s": {"start": 0.0, "stop": chart.tau_max_s, "points": chart.tau_points, "spacing": "linear"},
            "values": {"start": a.start, "stop": a.stop, "points": a.points, "spacing": a.spacing},
            "base_mode": {
                "natural_frequency_hz": base.natural_frequency_hz,
                "damping_ratio": base.damping_ratio,
                "coupling_per_s2": base.coupling_per_s2,
            },
            "marked_delays_s": list(chart.marked_delays_s),
            "dtype": "int16",
            "max_count": int(chart.counts.max()),
            "stable_fraction": float((chart.counts == 0).mean()),
        },
    )
    values = sweep_values(a)
    curve, rt, l, parameter_value, delay = [], [], [], [], []
    for k, (tendency, index, delays) in enumerate(chart.curves):
        curve.append(np.full(len(values), k))
        rt.append(np.full(len(values), tendency))
        l.append(np.full(len(values), index))
        parameter_value.append(values)
        delay.append(delays)
    empty = np.zeros(0)
    write_columns(
        curves_parquet,
        {
            "curve": np.concatenate(curve).astype(np.int64) if curve else empty.astype(np.int64),
            "root_tendency": np.concatenate(rt).astype(np.int64) if rt else empty.astype(np.int64),
            "l": np.concatenate(l).astype(np.int64) if l else empty.astype(np.int64),
            "parameter_value": np.concatenate(parameter_value) if curve else empty,
            "delay_s": np.concatenate(delay) if curve else empty,
        },
    )
